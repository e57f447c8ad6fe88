// Study aggregation (summary.csv) and the two study figures (paper Figs. 10 and 11).
// [SECTION] Statistics  [SECTION] summary.csv  [SECTION] Figures
#include "app/study_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <type_traits>

#include "render/plot.hpp"
#include "render/ticks.hpp"
#include "sim/scene/parse.hpp"

namespace je::app {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double to_number(const std::string& s) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  return (end && *end == '\0') ? v : kNaN;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string with_unit(const std::string& name, const std::string& key) {
  std::string u = unit_of(key);
  return u.empty() ? name : name + " (" + u + ")";
}

// Units as a reader writes them: m^2/s -> m²/s (the figures' font has Latin-1: ² ³ ±).
std::string pretty_unit(std::string u) {
  for (auto [a, b] : {std::pair<const char*, const char*>{"^2", "\u00b2"}, {"^3", "\u00b3"}})
    for (auto k = u.find(a); k != std::string::npos; k = u.find(a)) u.replace(k, 2, b);
  return u;
}

// A key in words: "onset.inlet_velocity_m_per_s" -> "inlet velocity at onset".
std::string words_of(const std::string& key) {
  static const std::map<std::string, std::string> known = {
      {"onset.inlet_velocity_m_per_s", "inlet velocity at onset"},
      {"onset.x_over_H", "initial position of the first mover x/H"},
      {"onset.time_s", "onset time"},
      {"onset.x_m", "initial position of the first mover x"},
      {"onset.moved", "a grain moved"},
      {"onset.grain_id", "id of the first mover"},
      {"grains.mean_diameter", "mean grain diameter D"},
      {"grains.bed_height", "bed height"},
      {"grains.density", "grain density"},
      {"grains.friction", "friction coefficient"},
      {"grains.restitution", "restitution coefficient"},
      {"grains.polydispersity", "polydispersity"},
      {"grains.rolling_friction", "rolling friction coefficient"},
      {"grains.kn", "normal stiffness"},
      {"grains.ks", "tangential stiffness"},
      {"fluid.viscosity", "kinematic viscosity"},
      {"fluid.density", "fluid density"},
      {"fluid.lattice_speed", "lattice speed"},
      {"domain.dx", "cell size dx"},
      {"scene.duration", "simulated time"},
      {"scene.seed", "seed"},
      {"inlet.velocity", "inlet velocity"},
      {"inlet.width", "nozzle width"},
      {"inlet.ramp", "inlet velocity ramp"},
      {"free_jet.exponent", "centreline decay exponent"},
      {"wall_time_s", "wall time"},
      {"simulated_time_s", "simulated time"},
      {"steps", "steps"}};
  auto it = known.find(key);
  if (it != known.end()) return it->second;
  std::string w = key;
  for (const char* suf : {"_m_per_s", "_N_per_m", "_Pa", "_s", "_m"}) {
    const std::string x(suf);
    if (w.size() > x.size() && w.compare(w.size() - x.size(), x.size(), x) == 0) {
      w.erase(w.size() - x.size());
      break;
    }
  }
  for (char& c : w)
    if (c == '_' || c == '.') c = ' ';
  return w;
}

// "inlet velocity at onset (m/s)"; no unit for "-" or unknown
std::string label_of(const std::string& key) {
  const std::string u = unit_of(key);
  return words_of(key) + (u.empty() || u == "-" ? "" : " (" + pretty_unit(u) + ")");
}

std::string capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = char(s[0] - 'a' + 'A');
  return s;
}
}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] Statistics
// ---------------------------------------------------------------------------------------
MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd r;
  double sum = 0;
  for (double x : v)
    if (std::isfinite(x)) { sum += x; ++r.n; }
  r.mean = r.n ? sum / r.n : kNaN;
  if (r.n < 2) {
    r.sd = kNaN;
    return r;
  }
  double ss = 0;  // two-pass: no cancellation for velocities ~0.6 m/s with sd ~0.01
  for (double x : v)
    if (std::isfinite(x)) ss += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(ss / (r.n - 1));
  return r;
}

std::string unit_of(const std::string& key) {
  static const std::map<std::string, std::string> known = {
      {"grains.mean_diameter", "m"}, {"grains.bed_height", "m"},     {"grains.density", "kg/m^3"},
      {"grains.kn", "N/m"},          {"grains.ks", "N/m"},           {"grains.friction", "-"},
      {"grains.restitution", "-"},   {"grains.polydispersity", "-"}, {"grains.rolling_friction", "-"},
      {"fluid.viscosity", "m^2/s"},  {"fluid.density", "kg/m^3"},    {"fluid.lattice_speed", "m/s"},
      {"domain.dx", "m"},            {"scene.duration", "s"},        {"scene.seed", "-"},
      {"inlet.velocity", "m/s"},     {"inlet.width", "m"},           {"inlet.ramp", "m/s^2"},
      {"onset.threshold", "-"},      {"onset.moved", "-"},           {"onset.grain_id", "-"},
      {"onset.x_over_H", "-"},       {"free_jet.exponent", "-"},     {"steps", "-"}};
  auto it = known.find(key);
  if (it != known.end()) return it->second;
  auto ends = [&](const char* s) {
    std::string suf(s);
    return key.size() > suf.size() && key.compare(key.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends("_m_per_s")) return "m/s";
  if (ends("_over_H") || ends("_over_D") || ends("_over_b")) return "-";
  if (ends("_Pa")) return "Pa";
  if (ends("_N_per_m")) return "N/m";
  if (ends("_s")) return "s";
  if (ends("_m")) return "m";
  return "";
}

bool resolution_ladder(const std::string& metric, units::Ladder* ladder) {
  units::Ladder l = units::Ladder::OnsetTime;
  if (metric == "onset.inlet_velocity_m_per_s") l = units::Ladder::CriticalVelocity;
  else if (metric != "onset.time_s" && metric != "onset.x_over_H" && metric != "onset.x_m") return false;
  if (ladder) *ladder = l;
  return true;
}

namespace {
// The ladder measured the metric itself (not only the onset time standing for the first mover's
// place): its error can be drawn as +- error % x the metric's mean.
bool ladder_measures(const std::string& metric) {
  return metric == "onset.inlet_velocity_m_per_s" || metric == "onset.time_s";
}
}  // namespace

namespace {
// Cells per mean grain diameter of one case as it ran: its scene (base + [set] + grid values)
// through the scene parser, the mean diameter as preflight takes it (the bed file's grains
// when the scene loads one). NaN when the scene cannot be read now.
double case_cells_per_mean_diameter(const Study& s, const Case& c) {
  try {
    const scene::SceneSpec spec = scene::load_scene(s.base_scene, case_overrides(s, c));
    const double d = 2 * units::grain_range(spec).rmean;
    return d > 0 && spec.dx > 0 ? d / spec.dx : kNaN;
  } catch (const std::exception&) {
    return kNaN;
  }
}
}  // namespace

std::vector<GroupStats> aggregate(const Study& s, const CsvTable& t) {
  std::vector<int> gcol;
  for (auto& k : s.group_by) gcol.push_back(t.index(k));
  const int st = t.index("status"), mc = t.index(s.metric), xc = t.index("onset.x_over_H");
  std::vector<GroupStats> groups;
  std::vector<std::vector<double>> metric, xh;
  std::vector<std::size_t> group_of;  // per row of t, its group (the resolution pass below reuses it)
  for (auto& r : t.cells()) {
    std::vector<std::string> key;
    for (int c : gcol) key.push_back(c >= 0 ? r[std::size_t(c)] : "");
    auto it = std::find_if(groups.begin(), groups.end(), [&](auto& g) { return g.values == key; });
    std::size_t gi = std::size_t(it - groups.begin());
    group_of.push_back(gi);
    if (it == groups.end()) {
      GroupStats g;
      g.values = key;
      groups.push_back(std::move(g));
      metric.emplace_back();
      xh.emplace_back();
    }
    auto& g = groups[gi];
    ++g.cases;
    if (st < 0 || r[std::size_t(st)] != "ok") continue;
    ++g.ok;
    metric[gi].push_back(mc >= 0 ? to_number(r[std::size_t(mc)]) : kNaN);
    xh[gi].push_back(xc >= 0 ? to_number(r[std::size_t(xc)]) : kNaN);
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    groups[i].metric = mean_sd(metric[i]);
    groups[i].x_over_h = mean_sd(xh[i]);
  }
  // resolution per group: every case of it (finished or not) through its scene; one scene
  // parse per case (milliseconds; a study has tens of cases)
  const int idc = t.index("case_id");
  if (idc >= 0 && !s.grid.empty()) {
    std::map<std::string, const Case*> by_id;
    const std::vector<Case> cases = expand_cases(s);
    for (auto& c : cases) by_id[c.id] = &c;
    std::vector<std::vector<double>> cells(groups.size());
    std::size_t row = 0;
    for (auto& r : t.cells()) {
      auto it = by_id.find(r[std::size_t(idc)]);
      cells[group_of[row++]].push_back(it == by_id.end() ? kNaN : case_cells_per_mean_diameter(s, *it->second));
    }
    for (std::size_t i = 0; i < groups.size(); ++i) {
      double v = cells[i].empty() ? kNaN : cells[i][0];
      for (double c : cells[i])
        if (!(std::abs(c - v) <= 1e-9 * std::abs(v))) v = kNaN;  // unknown or mixed
      groups[i].cells_per_mean_diameter = v;
    }
  }
  units::Ladder ladder;
  if (resolution_ladder(s.metric, &ladder))
    for (auto& g : groups) g.resolution = units::quoted_resolution_error(ladder, g.cells_per_mean_diameter);
  return groups;
}

// ---------------------------------------------------------------------------------------
// [SECTION] summary.csv
// ---------------------------------------------------------------------------------------
namespace {
std::string fmt_g(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string fmt3(double v) { return fmt_g(v, 3); }       // a resolution: "13", "4.35"
std::string fmt_level(double v) { return fmt_g(v, 4); }  // a ladder level as measured_errors lists it: "13.04"

const char* ladder_name(units::Ladder l) {
  switch (l) {
    case units::Ladder::OnsetTime: return "onset time";
    case units::Ladder::CriticalVelocity: return "critical inlet velocity";
    case units::Ladder::FixedBed: break;
  }
  return "fixed-bed loads";
}

// What the group's quoted resolution error is, in one word, and where it comes from.
std::string error_kind(const Study& s, const GroupStats& g) {
  if (!resolution_ladder(s.metric, nullptr)) return "no ladder";
  if (!std::isfinite(g.cells_per_mean_diameter)) return "unknown resolution";
  switch (g.resolution.kind) {
    case units::QuotedResolutionError::Measured: return "measured";
    case units::QuotedResolutionError::Bound: return "upper bound";
    case units::QuotedResolutionError::Unmeasured: break;
  }
  return "unmeasured";
}

std::string error_source(const Study& s, const GroupStats& g) {
  units::Ladder l;
  if (!resolution_ladder(s.metric, &l)) return "no accuracy ladder measured this metric";
  if (!std::isfinite(g.cells_per_mean_diameter))
    return "cells per mean diameter unknown (a case scene unreadable or the group's cases differ)";
  const auto& q = g.resolution;
  const std::string ladder = std::string(ladder_name(l)) + " ladder (3 mm beds)";
  // x/H quotes the onset time's error: the onset ladder found the same first mover at every level
  const std::string xh = s.metric == "onset.x_over_H" || s.metric == "onset.x_m"
                             ? "; the first mover's place itself: the same grain at every level"
                             : "";
  switch (q.kind) {
    case units::QuotedResolutionError::Measured:
      return ladder + " at " + fmt_level(q.level) + " cells per mean diameter against " + fmt_level(q.finest) + xh;
    case units::QuotedResolutionError::Bound:
      return ladder + ": at or above its finest level " + fmt_level(q.finest) + "; its error at " + fmt_level(q.level) +
             " cells per mean diameter" + xh;
    case units::QuotedResolutionError::Unmeasured: break;
  }
  return ladder + ": coarser than any measured level (coarsest " + fmt_level(q.level) + " cells per mean diameter)" + xh;
}
}  // namespace

void write_summary_csv(const std::string& path, const Study& s, const std::vector<GroupStats>& groups) {
  std::vector<std::string> head;
  for (auto& k : s.group_by) head.push_back(with_unit(k, k));
  for (const char* h : {"cases", "ok"}) head.push_back(h);
  head.push_back(s.metric + " n");
  head.push_back(with_unit(s.metric + " mean", s.metric));
  head.push_back(with_unit(s.metric + " sd", s.metric));
  // the first mover's location as well, unless it is the metric already (n: cases with a value;
  // ok - n cases did not move within the run)
  const bool xh_too = s.metric != "onset.x_over_H";
  if (xh_too) {
    head.push_back("onset.x_over_H n");
    head.push_back("onset.x_over_H mean (-)");
    head.push_back("onset.x_over_H sd (-)");
  }
  // the resolution of each group and the error the accuracy ladders measured there
  for (const char* h : {"cells per mean diameter (-)", "resolution error (%)", "resolution error kind (-)",
                        "resolution error source (-)"})
    head.push_back(h);
  CsvTable t(head);
  for (auto& g : groups) {
    std::vector<std::string> r = g.values;
    r.push_back(std::to_string(g.cases));
    r.push_back(std::to_string(g.ok));
    r.push_back(std::to_string(g.metric.n));
    r.push_back(fmt(g.metric.mean));
    r.push_back(fmt(g.metric.sd));
    if (xh_too) {
      r.push_back(std::to_string(g.x_over_h.n));
      r.push_back(fmt(g.x_over_h.mean));
      r.push_back(fmt(g.x_over_h.sd));
    }
    r.push_back(fmt(g.cells_per_mean_diameter));
    r.push_back(fmt(g.resolution.pct));
    r.push_back(error_kind(s, g));
    r.push_back(error_source(s, g));
    t.text_row(std::move(r));
  }
  t.save(path);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Figures
// ---------------------------------------------------------------------------------------
namespace {
const std::uint32_t kPalette[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf};
const render::PlotSeries::Marker kMarkers[] = {render::PlotSeries::Square, render::PlotSeries::Triangle,
                                               render::PlotSeries::Circle, render::PlotSeries::Diamond,
                                               render::PlotSeries::Cross};

// The x axis of both figures: grain size when it is a group key (the paper's abscissa),
// else the first group key. Series: the remaining group keys (viscosity in the paper).
struct Axes {
  int x = -1;                 // index into group_by
  double scale = 1;           // m -> mm for grain sizes
  std::string label;
  std::vector<std::string> categories;  // non-numeric x values
  std::string key;            // the group key on x
};

Axes pick_axes(const Study& s, const std::vector<GroupStats>& groups) {
  Axes a;
  if (s.group_by.empty()) return a;
  auto it = std::find(s.group_by.begin(), s.group_by.end(), "grains.mean_diameter");
  a.x = it != s.group_by.end() ? int(it - s.group_by.begin()) : 0;
  const std::string& key = s.group_by[std::size_t(a.x)];
  bool numeric = true;
  for (auto& g : groups) numeric = numeric && std::isfinite(to_number(g.values[std::size_t(a.x)]));
  if (!numeric)
    for (auto& g : groups)
      if (std::find(a.categories.begin(), a.categories.end(), g.values[std::size_t(a.x)]) == a.categories.end())
        a.categories.push_back(g.values[std::size_t(a.x)]);
  if (key == "grains.mean_diameter" && numeric) {
    a.scale = 1e3;
    a.label = "mean grain diameter D (mm)";
  } else {
    a.label = label_of(key);
  }
  a.key = key;
  return a;
}

double x_of(const Axes& a, const std::string& v) {
  if (!a.categories.empty())
    return double(std::find(a.categories.begin(), a.categories.end(), v) - a.categories.begin());
  return to_number(v) * a.scale;
}

std::string series_label(const Study& s, const Axes& a, const std::vector<std::string>& values) {
  std::string l;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (int(k) == a.x) continue;
    const std::string& key = s.group_by[k];
    const std::string u = unit_of(key);
    const double num = to_number(values[k]);
    const std::string v = std::isfinite(num) ? render::format_tick(num) : values[k];
    l += (l.empty() ? "" : ", ") + words_of(key) + " " + v + (u.empty() || u == "-" ? "" : " " + pretty_unit(u));
  }
  return l.empty() ? "all cases" : l;
}

std::vector<std::string> other_values(const Axes& a, const std::vector<std::string>& v) {
  std::vector<std::string> o;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (int(k) != a.x) o.push_back(v[k]);
  return o;
}

// "D = 3 mm" for a grain size on the axis, else the key in words with its value; joined by
// no-break spaces (U+00A0), so a wrapped note never splits a point's name.
std::string point_name(const Axes& a, const std::string& value) {
  const double num = to_number(value);
  const std::string v = std::isfinite(num) ? render::format_tick(num * a.scale) : value;
  const std::string u = unit_of(a.key);
  std::string n = a.key == "grains.mean_diameter" && a.categories.empty()
                      ? "D = " + v + " mm"
                      : words_of(a.key) + " " + v + (u.empty() || u == "-" ? "" : " " + pretty_unit(u));
  for (auto k = n.find(' '); k != std::string::npos; k = n.find(' ', k)) n.replace(k, 1, "\u00a0");
  return n;
}

// One entry per distinct (x value, resolution) of the groups with a known resolution, in group
// order: "D = 3 mm: 13 cells/D, <= 12.7 %" (what(g) gives the text after the cells).
template <class What>
std::string per_point_note(const Axes& a, const std::vector<GroupStats>& groups, What what) {
  std::vector<std::string> seen;
  std::string note;
  for (auto& g : groups) {
    if (!std::isfinite(g.cells_per_mean_diameter)) continue;
    const std::string e = point_name(a, g.values[std::size_t(a.x)]) + ": " + fmt3(g.cells_per_mean_diameter) +
                          " cells/D, " + what(g);
    if (std::find(seen.begin(), seen.end(), e) != seen.end()) continue;
    seen.push_back(e);
    note += (note.empty() ? "" : "; ") + e;
  }
  return note;
}

bool any_resolution(const std::vector<GroupStats>& groups) {
  return std::any_of(groups.begin(), groups.end(), [](auto& g) { return std::isfinite(g.cells_per_mean_diameter); });
}

render::Figure critical_velocity_figure(const Study& s, const Axes& a, const std::vector<GroupStats>& groups) {
  render::Plot p;
  // title and labels from the metric's name and unit; the paper's figure named only when it is
  // the paper's quantity
  units::Ladder ladder = units::Ladder::OnsetTime;
  const bool with_resolution = ladder_measures(s.metric) && resolution_ladder(s.metric, &ladder) && any_resolution(groups);
  p.title = capitalised(words_of(s.metric)) + " vs " + words_of(a.key) + ": mean \u00b1 1 sd over seeds" +
            (with_resolution ? ", \u00b1 resolution error" : "") +
            (s.metric == "onset.inlet_velocity_m_per_s" && a.key == "grains.mean_diameter" ? " (cf. paper Fig. 11)" : "");
  p.xlabel = a.label;
  p.ylabel = label_of(s.metric);
  p.categories = a.categories;
  // groups at the same x side by side, not on top of each other (wider: the outer bars' 18 px caps)
  p.dodge_px = with_resolution ? 20 : 12;
  bool bound = false, unmeasured = false;
  double finest = kNaN;  // the ladder's reference level, for the note
  std::vector<std::vector<std::string>> keys;
  for (auto& g : groups) {
    if (g.metric.n == 0) continue;
    auto key = other_values(a, g.values);
    auto it = std::find(keys.begin(), keys.end(), key);
    std::size_t si = std::size_t(it - keys.begin());
    if (it == keys.end()) {
      keys.push_back(key);
      render::PlotSeries ps;
      ps.name = series_label(s, a, g.values);
      ps.style = render::PlotSeries::LineMarkers;
      ps.rgb = kPalette[si % 8];
      ps.marker = kMarkers[si % 5];
      p.series.push_back(ps);
    }
    auto& ps = p.series[si];
    ps.x.push_back(x_of(a, g.values[std::size_t(a.x)]));
    ps.y.push_back(g.metric.mean);
    ps.yerr.push_back(std::isfinite(g.metric.sd) ? g.metric.sd : 0.0);
    if (with_resolution) {  // +- the quoted error x the mean; a bound dashed, unmeasured open
      const auto& q = g.resolution;
      const bool known = std::isfinite(g.cells_per_mean_diameter);
      ps.yerr_outer.push_back(known && std::isfinite(q.pct) ? q.pct / 100 * std::abs(g.metric.mean) : kNaN);
      ps.outer_dashed.push_back(known && q.kind == units::QuotedResolutionError::Bound);
      ps.hollow.push_back(known && q.kind == units::QuotedResolutionError::Unmeasured);
      bound = bound || ps.outer_dashed.back();
      unmeasured = unmeasured || ps.hollow.back();
      finest = q.finest;
    }
  }
  for (auto& ps : p.series) {  // lines drawn in x order
    std::vector<std::size_t> o(ps.x.size());
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::sort(o.begin(), o.end(), [&](auto i, auto j) { return ps.x[i] < ps.x[j]; });
    auto perm = [&](auto& v) {
      if (v.empty()) return;
      std::remove_reference_t<decltype(v)> w;
      for (auto i : o) w.push_back(v[i]);
      v = w;
    };
    perm(ps.x); perm(ps.y); perm(ps.yerr); perm(ps.yerr_outer); perm(ps.outer_dashed); perm(ps.hollow);
  }
  if (with_resolution) {
    const std::string what = ladder_name(ladder);
    std::string key = "Thin dark bars: \u00b1 1 sd over seeds. Wide light bars: \u00b1 the resolution error of the " +
                      what + " \u00d7 the mean, as the accuracy ladder (3 mm beds) measured it at the nearest level "
                      "at or below the point's cells per mean diameter D";
    if (bound) key += "; dashed: only an upper bound (at or above the ladder's finest level, " + fmt_level(finest) + " cells/D)";
    if (unmeasured) key += "; open marker: unmeasured (coarser than any measured level)";
    p.notes.push_back(key + ".");
    p.notes.push_back(per_point_note(a, groups, [](const GroupStats& g) {
      return units::quoted_error_text(g.resolution);
    }));
  }
  render::Figure f;
  f.panels.push_back(p);
  return f;
}

render::Figure onset_locations_figure(const Study& s, const Axes& a, const CsvTable& t,
                                      const std::vector<GroupStats>& groups) {
  render::Plot p;
  p.title = "Initial position of the first displaced grain, each case" +
            std::string(a.key == "grains.mean_diameter" ? " (cf. paper Fig. 10)" : "");
  p.xlabel = "initial position of the first mover x/H (-)";
  p.ylabel = a.label;
  const int st = t.index("status"), xc = t.index("onset.x_over_H");
  std::vector<int> gcol;
  for (auto& k : s.group_by) gcol.push_back(t.index(k));
  std::vector<std::vector<std::string>> keys;
  double ylo = HUGE_VAL, yhi = -HUGE_VAL;
  for (auto& r : t.cells()) {
    if (st < 0 || xc < 0 || r[std::size_t(st)] != "ok") continue;
    double xh = to_number(r[std::size_t(xc)]);
    if (!std::isfinite(xh)) continue;
    std::vector<std::string> values;
    for (int c : gcol) values.push_back(c >= 0 ? r[std::size_t(c)] : "");
    double y = x_of(a, values[std::size_t(a.x)]);
    if (!std::isfinite(y)) continue;
    auto key = other_values(a, values);
    auto it = std::find(keys.begin(), keys.end(), key);
    std::size_t si = std::size_t(it - keys.begin());
    if (it == keys.end()) {
      keys.push_back(key);
      render::PlotSeries ps;
      ps.name = series_label(s, a, values);
      ps.style = render::PlotSeries::Markers;
      ps.rgb = kPalette[si % 8];
      ps.marker = kMarkers[si % 5];
      p.series.push_back(ps);
    }
    p.series[si].x.push_back(xh);
    p.series[si].y.push_back(y);
    ylo = std::min(ylo, y);
    yhi = std::max(yhi, y);
  }
  if (p.series.empty()) return {};
  const double pad = yhi > ylo ? 0.1 * (yhi - ylo) : std::max(0.1 * std::fabs(yhi), 0.5);
  p.ymin = ylo - pad;
  p.ymax = yhi + pad;
  if (!a.categories.empty()) p.ylabel += " (category index)";
  // Shear-stress maxima of impinging jets as approximate references: the paper's Fig. 10 uses
  // Rajaratnam 1976 and Weidner et al. 2012, whose exact values we could not confirm
  // (docs/references.md §5). Drawn: round turbulent jets, r ~ 0.14 H (Beltaos &
  // Rajaratnam 1974), and plane jets, x ~ 0.1-0.2 H (upper end 0.2 H).
  struct Ref { double x; const char* name; std::uint32_t rgb; };
  const Ref refs[] = {{0.14, "wall shear peak, round jets: |x|/H = 0.14 (Beltaos & Rajaratnam 1974; approx.)", 0x555555},
                      {0.20, "wall shear peak, plane jets: |x|/H = 0.1-0.2 (upper end; approx.)", 0x999999}};
  for (auto& ref : refs)
    for (double sign : {+1.0, -1.0}) {
      render::PlotSeries ps;
      ps.name = sign > 0 ? ref.name : "";
      ps.style = render::PlotSeries::Dashed;
      ps.rgb = ref.rgb;
      ps.x = {sign * ref.x, sign * ref.x};
      ps.y = {p.ymin, p.ymax};
      p.series.push_back(ps);
    }
  p.vlines = {0.0};  // jet axis
  p.dodge_px = 9;    // groups at one grain size side by side (vertically), not on top of each other
  p.dodge_markers = true;
  p.dodge_vertical = true;
  double xmax = 0.3;
  for (auto& ps : p.series)
    for (double x : ps.x) xmax = std::max(xmax, std::fabs(x) * 1.1);
  p.xmin = -xmax;
  p.xmax = xmax;
  if (any_resolution(groups)) {
    // x/H has no resolution error of its own: the onset ladder found the same first mover at
    // every level (measured_errors.cpp); the onset time's error is what was measured
    p.notes.push_back(per_point_note(a, groups, [](const GroupStats& g) {
      return "onset time error " +
             units::quoted_error_text(units::quoted_resolution_error(units::Ladder::OnsetTime, g.cells_per_mean_diameter));
    }));
    const auto ends = units::quoted_resolution_error(units::Ladder::OnsetTime, 0);  // coarsest level, finest
    p.notes.push_back("Onset-time resolution error from the accuracy ladder (3 mm bed) at the nearest level at or "
                      "below the size's cells per mean diameter D (<=: at or above its finest level); that ladder "
                      "found the same first mover at every level from " + fmt_level(ends.level) + " to " +
                      fmt_level(ends.finest) + " cells/D, so x/H has no measured resolution error.");
  }
  render::Figure f;
  f.panels.push_back(p);
  return f;
}
}  // namespace

int write_study_plots(const std::string& dir, const Study& s, const CsvTable& results,
                      const std::vector<GroupStats>& groups, std::vector<std::string>* warnings) {
  auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(w);
  };
  if (s.group_by.empty() || groups.empty()) {
    warn("no groups to plot (study.group_by is empty or no case finished); plots skipped");
    return 0;
  }
  int written = 0;
  auto save = [&](const render::Figure& f, const std::string& name) {
    if (f.panels.empty() || f.panels[0].series.empty()) {
      warn(name + ": no finite values to plot; skipped");
      return;
    }
    try {
      render::save_figure(f, dir + "/" + name);
      ++written;
    } catch (const std::exception& e) {  // no GL context, bad ranges: the study stands without plots
      warn(name + " not drawn: " + e.what());
    }
  };
  for (auto& [name, fig] : study_figures(s, results, groups)) save(fig, name);
  return written;
}

std::vector<std::pair<std::string, render::Figure>> study_figures(const Study& s, const CsvTable& results,
                                                                  const std::vector<GroupStats>& groups) {
  if (s.group_by.empty() || groups.empty()) return {};
  Axes a = pick_axes(s, groups);
  return {{"critical_velocity.png", critical_velocity_figure(s, a, groups)},
          {"onset_locations.png", onset_locations_figure(s, a, results, groups)}};
}

}  // namespace je::app
