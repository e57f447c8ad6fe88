// Bookkeeping of the accuracy ladder: reference length, snapped cell sizes, errors, Richardson
// extrapolation with the observed order, the recommendation rule (see tradeoff_ladder.hpp).
#include "app/tradeoff_ladder.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/core.hpp"
#include "sim/scene/spec.hpp"

namespace je::app::tradeoff {

namespace {
double mean_diameter(const std::vector<double>& r) {
  double d = 0;
  for (double x : r) d += 2 * x;
  return r.empty() ? 0.0 : d / double(r.size());
}
}  // namespace

ReferenceLength reference_length(const scene::SceneSpec& s, const std::vector<double>& grain_r,
                                 const std::vector<double>& obstacle_r) {
  using scene::Effect;
  if (s.has(Effect::Grains)) {
    if (!grain_r.empty()) return {"mean grain diameter", mean_diameter(grain_r)};
    if (s.grains.mean_diameter > 0) return {"mean grain diameter", s.grains.mean_diameter};
    std::vector<double> r;
    for (auto& g : s.grains.list) r.push_back(g.radius);
    if (!r.empty()) return {"mean grain diameter", mean_diameter(r)};
  }
  if (s.has(Effect::Obstacles)) {
    if (!obstacle_r.empty()) return {"mean obstacle diameter", mean_diameter(obstacle_r)};
    std::vector<double> r;
    for (auto& o : s.obstacles) r.push_back(o.radius);
    if (!r.empty()) return {"mean obstacle diameter", mean_diameter(r)};
    if (s.grains.mean_diameter > 0) return {"mean obstacle diameter", s.grains.mean_diameter};
  }
  if (!s.inlets.empty() && s.inlets[0].width > 0) return {"nozzle width", s.inlets[0].width};
  return {"domain height", s.ly};
}

double snapped_dx(double lx, double ly, double target) {
  if (!(lx > 0 && ly > 0 && target > 0)) return target;
  const double ratio = lx / ly;
  for (int b = 1; b <= 2000; ++b) {
    const double a = std::round(ratio * b);
    if (a < 1 || a > 2000) continue;
    if (std::abs(a / b - ratio) <= 1e-9 * ratio) {
      const double unit = lx / a;  // the largest cell that fits both sides a whole number of times
      const double k = std::max(1.0, std::round(unit / target));
      // exact only where it stays close to the target (with few units per side the whole-cell
      // sizes are far apart: 2.2 x 0.41 m allows 10, 5, 3.33 mm, not 7.07 mm)
      return std::abs(unit / k - target) <= 0.02 * target ? unit / k : target;
    }
  }
  return target;
}

std::vector<double> default_ladder(double base, int levels) {
  std::vector<double> v;
  for (int k = 0; k < levels; ++k) v.push_back(base * std::pow(std::sqrt(2.0), k));
  return v;
}

const std::vector<MetricDef>& all_metrics() {
  static const std::vector<MetricDef> m = {
      {"onset.grain_id", "onset_first_mover_id", "first mover (id)", ErrorKind::Categorical},
      {"onset.time_s", "onset_time_s", "onset time (s)", ErrorKind::Relative},
      {"onset.x_over_H", "onset_x_over_H", "onset position x/H (-)", ErrorKind::Absolute},
      {"onset.inlet_velocity_m_per_s", "onset_inlet_velocity_m_per_s", "inlet velocity at onset (m/s)",
       ErrorKind::Relative},
      {"onset.runner_up_id", "onset_runner_up_id", "runner-up candidate (id)", ErrorKind::Info},
      {"onset.runner_up_progress", "onset_runner_up_progress", "runner-up progress to threshold (-)", ErrorKind::Info},
      {"onset.candidate_count", "onset_candidate_count", "first-motion candidates (surface grains)", ErrorKind::Info},
      {"onset.time_margin_s", "onset_time_margin_s", "second mover's delay (s)", ErrorKind::Info},
      {"bed.peak_wall_shear_Pa", "bed_peak_wall_shear_Pa", "peak wall shear (Pa)", ErrorKind::Relative},
      {"bed.peak_wall_shear_x_over_H", "bed_peak_wall_shear_x_over_H", "peak wall shear at x/H (-)",
       ErrorKind::Absolute},
      {"bed.peak_pressure_Pa", "bed_peak_pressure_Pa", "pressure peak (Pa)", ErrorKind::Relative},
      {"bed.top3_grain_force_N_per_m", "bed_top3_grain_force_N_per_m", "force on the 3 most loaded grains (N/m)",
       ErrorKind::Relative},
      {"free_jet.exponent", "free_jet_decay_exponent", "decay exponent (-)", ErrorKind::Relative},
      {"free_jet.lambda_over_b", "free_jet_virtual_origin_over_b", "virtual origin lambda/b (-)", ErrorKind::Absolute},
      {"obstacles.drag_coefficient", "obstacles_drag_coefficient", "drag coefficient c_D (-)", ErrorKind::Relative},
      {"obstacles.lift_coefficient", "obstacles_lift_coefficient", "lift coefficient c_L (-)", ErrorKind::Absolute},
      {"steady.value", "steady_quantity_SI", "steady quantity (drag N/m or axis speed m/s)", ErrorKind::Relative},
  };
  return m;
}

std::vector<MetricDef> metrics_for(const std::vector<std::string>& keys) {
  std::vector<MetricDef> v;
  for (auto& m : all_metrics())
    if (std::find(keys.begin(), keys.end(), m.key) != keys.end()) v.push_back(m);
  return v;
}

double error_pct(ErrorKind k, double v, double ref) {
  if (!std::isfinite(v) || !std::isfinite(ref)) return kNaN;
  if (k == ErrorKind::Relative) return ref == 0 ? kNaN : 100 * std::abs(v - ref) / std::abs(ref);
  if (k == ErrorKind::Absolute) return 100 * std::abs(v - ref);
  return kNaN;
}

Richardson richardson(const double h[3], const double f[3]) {
  Richardson r;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(h[i]) || !std::isfinite(f[i])) {
      r.note = "a level has no value";
      return r;
    }
  if (!(h[0] > 0 && h[0] < h[1] && h[1] < h[2])) {
    r.note = "levels not ordered fine to coarse";
    return r;
  }
  const double d21 = f[1] - f[0], d32 = f[2] - f[1];
  if (d21 == 0 && d32 == 0) {
    r.ok = true;
    r.order = kNaN;
    r.extrapolated = f[0];
    r.note = "identical on the three finest levels";
    return r;
  }
  if (d21 * d32 <= 0) {
    r.note = "oscillating (differences change sign)";
    return r;
  }
  if (std::abs(d21) >= std::abs(d32)) {
    r.note = "not converging (differences do not shrink)";
    return r;
  }
  const double R = d32 / d21;  // > 1
  auto g = [&](double p) { return (std::pow(h[2], p) - std::pow(h[1], p)) / (std::pow(h[1], p) - std::pow(h[0], p)) - R; };
  double lo = 0.05, hi = 12;
  if (g(lo) > 0 || g(hi) < 0) {  // g grows with p
    r.note = "observed order outside [0.05, 12]";
    return r;
  }
  for (int it = 0; it < 200; ++it) {
    double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  r.ok = true;
  r.order = 0.5 * (lo + hi);
  r.extrapolated = f[0] + (f[0] - f[1]) / (std::pow(h[1] / h[0], r.order) - 1);
  return r;
}

Analysis analyse(const std::vector<Variant>& v, const std::vector<MetricDef>& m) {
  Analysis a;
  // reference: the finest finished resolution level
  double best = -1;
  std::vector<std::size_t> levels;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].knob == "resolution" && v[i].exit_code == 0) {
      levels.push_back(i);
      if (v[i].cells_per_length > best) {
        best = v[i].cells_per_length;
        a.reference = i;
      }
    }
  std::sort(levels.begin(), levels.end(),
            [&](std::size_t x, std::size_t y) { return v[x].cells_per_length > v[y].cells_per_length; });
  for (auto& md : m) {
    if (md.kind != ErrorKind::Relative && md.kind != ErrorKind::Absolute) continue;
    if (levels.size() >= 3) {
      double h[3], f[3];
      for (int k = 0; k < 3; ++k) {
        h[k] = 1.0 / v[levels[k]].cells_per_length;
        f[k] = v[levels[k]].metric(md.key);
      }
      a.rich[md.key] = richardson(h, f);
    } else {
      Richardson r;
      r.note = "fewer than 3 finished levels";
      a.rich[md.key] = r;
    }
  }
  a.err.resize(v.size());
  a.err_rich.resize(v.size());
  a.agrees.resize(v.size());
  if (best < 0) return a;
  const Variant& ref = v[a.reference];
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].exit_code != 0) continue;
    for (auto& md : m) {
      if (md.kind == ErrorKind::Categorical) {
        double x = v[i].metric(md.key), y = ref.metric(md.key);
        if (std::isfinite(x) && std::isfinite(y)) a.agrees[i][md.key] = x == y ? 1 : 0;
        continue;
      }
      if (md.kind == ErrorKind::Info) continue;
      a.err[i][md.key] = error_pct(md.kind, v[i].metric(md.key), ref.metric(md.key));
      auto& r = a.rich[md.key];
      a.err_rich[i][md.key] = r.ok ? error_pct(md.kind, v[i].metric(md.key), r.extrapolated) : kNaN;
    }
  }
  return a;
}

std::vector<Recommendation> recommend(const std::vector<Variant>& v, const std::vector<MetricDef>& m,
                                      const Analysis& a, const std::vector<double>& tols) {
  std::vector<Recommendation> out;
  for (auto& md : m) {
    if (md.kind == ErrorKind::Info) continue;
    for (double tol : tols) {
      Recommendation r;
      r.metric = md.key;
      r.tolerance_pct = tol;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].exit_code != 0 || !std::isfinite(v[i].wall_s)) continue;
        double e = kNaN;
        bool ok = false;
        if (md.kind == ErrorKind::Categorical) {
          auto it = a.agrees[i].find(md.key);
          ok = it != a.agrees[i].end() && it->second == 1;
          e = ok ? 0.0 : kNaN;
        } else {
          auto it = a.err[i].find(md.key);
          e = it == a.err[i].end() ? kNaN : it->second;
          ok = std::isfinite(e) && e <= tol;
        }
        if (ok && (r.variant < 0 || v[i].wall_s < r.wall_s)) {
          r.variant = int(i);
          r.wall_s = v[i].wall_s;
          r.error_pct = e;
        }
      }
      out.push_back(r);
    }
  }
  return out;
}

Vary parse_vary(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= arg.size())
    throw InputError("--vary " + arg, "--vary", "expected KEY=V1,V2,... (e.g. fluid.collision=bgk,trt,mrt)");
  Vary v;
  v.key = arg.substr(0, eq);
  std::string cur;
  int depth = 0;
  bool quote = false;
  for (char c : arg.substr(eq + 1)) {
    if (c == '"') quote = !quote;
    if (!quote && c == '[') ++depth;
    if (!quote && c == ']') --depth;
    if (c == ',' && depth == 0 && !quote) {
      v.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  v.values.push_back(cur);
  for (auto& x : v.values)
    if (x.empty()) throw InputError("--vary " + arg, "--vary", "empty value in '" + arg + "'");
  return v;
}

std::string sanitise(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum((unsigned char)c) || c == '.' || c == '-' || c == '_' || c == '=') ? c : '_';
  return o;
}

}  // namespace je::app::tradeoff
