#include "sim/dem/bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/core/core.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/random.hpp"
#include "sim/dem/time_step.hpp"

namespace je::dem {

double min_diameter(double mean_diameter, double polydispersity) {
  return 2.0 * mean_diameter / (1.0 + polydispersity);
}
double max_diameter(double mean_diameter, double polydispersity) {
  return polydispersity * min_diameter(mean_diameter, polydispersity);
}

namespace {

void check(const BedSpec& s) {
  auto need = [](bool ok, const char* key, const char* msg) {
    if (!ok) throw DomainError("dem", std::string("bed.") + key, msg);
  };
  need(s.mean_diameter > 0, "mean_diameter", "mean diameter must be > 0");
  need(s.polydispersity >= 1, "polydispersity", "polydispersity D_max/D_min must be >= 1");
  need(s.width >= 4 * max_diameter(s.mean_diameter, s.polydispersity), "width",
       "bed width must be at least 4 D_max");
  need(s.height >= max_diameter(s.mean_diameter, s.polydispersity), "height",
       "bed height must be at least D_max");
  need(s.density > 0, "density", "grain density must be > 0");
  need(s.gravity > 0, "gravity", "deposition needs gravity > 0");
  need(s.fill_factor >= 1, "fill_factor", "fill factor must be >= 1");
  need(s.local_damping >= 0 && s.local_damping < 1, "local_damping", "local damping must lie in [0, 1)");
  need(s.settle_speed_fraction > 0 && s.settle_hold_time > 0 && s.max_time > 0, "settle",
       "settling threshold, hold time and max time must be > 0");
  validate(s.contact, "bed.contact");
}

// Runs until max speed < v_stop for hold_time; returns the time used.
double relax(DemSolver& solver, const Disks& d, double dt, double v_stop, double hold_time,
             double max_time, std::size_t& steps, int phase, const BedProgressFn& progress) {
  constexpr int kCheckEvery = 20;
  double t = 0, calm = 0;
  while (calm < hold_time) {
    for (int k = 0; k < kCheckEvery; ++k) solver.step(dt);
    steps += kCheckEvery;
    t += kCheckEvery * dt;
    const double vmax = max_speed(d);
    calm = vmax < v_stop ? calm + kCheckEvery * dt : 0.0;
    if (progress) progress({phase, t, vmax, v_stop, calm, hold_time, d.size(), steps, &d});
    if (t > max_time) {
      const FastestGrain f = fastest_grain(d);
      throw InstabilityError(
          "bed deposition did not settle: max grain speed " + std::to_string(vmax) + " m/s (grain " +
          std::to_string(f.index) + " at x = " + std::to_string(f.x) + " m, " +
          std::to_string(f.depth_d) + " D below the top) still above " + std::to_string(v_stop) +
          " m/s after " + std::to_string(t) + " s (build_bed). Likely cause: the jitter of grains with "
          "several contacts under the one-step viscous caps (deepest, most loaded grains first; fine "
          "beds). Fix: grains.deposition_viscous_cap = 0.25 (stable caps, docs/contact_law.md), or "
          "grains.deposition_damping.");
    }
  }
  return t;
}

}  // namespace

FastestGrain fastest_grain(const Disks& d) {
  FastestGrain f;
  if (d.size() == 0) return f;
  double best = -1, top = 0, dsum = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double v2 = d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i];
    if (v2 > best) best = v2, f.index = i;
    top = std::max(top, d.y[i] + d.r[i]);
    dsum += 2 * d.r[i];
  }
  f.x = d.x[f.index];
  f.depth_d = (top - d.y[f.index]) / (dsum / d.size());
  return f;
}

Bed build_bed(const BedSpec& spec, const BedProgressFn& progress) {
  check(spec);
  const double d_min = min_diameter(spec.mean_diameter, spec.polydispersity);
  const double d_max = max_diameter(spec.mean_diameter, spec.polydispersity);
  // Mean disk area for D uniform in [D_min, D_max]: (pi/4)(D_mean^2 + (D_max-D_min)^2/12).
  const double mean_area =
      0.25 * std::numbers::pi *
      (spec.mean_diameter * spec.mean_diameter + (d_max - d_min) * (d_max - d_min) / 12.0);
  const std::size_t n_target = static_cast<std::size_t>(
      std::ceil(spec.fill_factor * 0.82 * spec.width * spec.height / mean_area));

  Bed bed;
  bed.width = spec.width;
  bed.mean_diameter = spec.mean_diameter;
  bed.polydispersity = spec.polydispersity;
  bed.density = spec.density;
  bed.seed = spec.seed;
  Disks& d = bed.disks;
  d.reserve(n_target);

  // Loose rows, no overlap: horizontal gaps >= 0, row pitch 1.05 D_max, jitter < 0.02 D_max.
  Uniform u(spec.seed);
  const double v_scale = 0.1 * std::sqrt(spec.gravity * spec.mean_diameter);
  double row_y = 0.5 * d_max * 1.05, cursor = 0;
  while (d.size() < n_target) {
    const double diam = u(d_min, d_max);
    const double gap = u(0.0, 0.3 * spec.mean_diameter);
    if (cursor + gap + diam > spec.width) {
      cursor = 0;
      row_y += 1.05 * d_max;
      continue;
    }
    const double x = cursor + gap + 0.5 * diam;
    cursor = x + 0.5 * diam;
    const std::size_t i = d.add(x, row_y + u(-0.01, 0.01) * d_max, 0.5 * diam, spec.density);
    d.vx[i] = u(-v_scale, v_scale);
    d.vy[i] = u(-v_scale, v_scale);
  }

  DemConfig cfg;
  cfg.grain = spec.contact;
  cfg.grain.damping_ratio = std::max(spec.contact.damping_ratio, 0.5);
  if (cfg.grain.kt <= 0) cfg.grain.kt = cfg.grain.kn / 3;  // static friction: see bed.hpp
  cfg.wall = cfg.grain;
  cfg.walls = Walls::box(spec.width, 0, true, true, true, false);
  cfg.gravity = {0, -spec.gravity};
  cfg.local_damping = spec.local_damping;
  const double dt = recommended_dt(cfg.grain, smallest_pair_mass(0.5 * d_min, spec.density));
  const double v_stop = spec.settle_speed_fraction * std::sqrt(spec.gravity * spec.mean_diameter);

  {
    DemSolver solver(d, cfg);
    bed.settle_time = relax(solver, d, dt, v_stop, spec.settle_hold_time, spec.max_time, bed.steps, 1, progress);
  }
  std::vector<bool> drop(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) drop[i] = d.y[i] > spec.height;
  d.remove_if(drop);
  {
    DemSolver solver(d, cfg);
    bed.settle_time +=
        relax(solver, d, dt, v_stop, spec.settle_hold_time, spec.max_time, bed.steps, 2, progress);
  }
  bed.final_max_speed = max_speed(d);
  for (std::size_t i = 0; i < d.size(); ++i) {
    d.vx[i] = d.vy[i] = d.omega[i] = 0;  // the settled state is the initial state
    d.theta[i] = 0;
    bed.surface_height = std::max(bed.surface_height, d.y[i] + d.r[i]);
  }
  return bed;
}

}  // namespace je::dem
