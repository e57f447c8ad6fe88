// [SECTION] Preflight's refusals for grains that cannot be stable: grains caged by the walls and
// each other, grains lighter than the added-mass limit, coupled grains faster than the solid map
// can follow, dry grains fired at a wall or at each other. Each is measured (docs/stability.md)
// and refused naming the key, its value and the value to use; called by preflight().
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/dem/dem_solver.hpp"
#include "sim/dem/time_step.hpp"
#include "sim/units/preflight.hpp"
#include "sim/units/preflight_detail.hpp"

namespace je::units {

using scene::Effect;

namespace detail {

// A grain caged by the domain and by the other grains: the fluid the lattice sees along its row
// and along its column is thinner than kMinCageClearanceCells cells in both directions, so the
// fluid it displaces can only slip through layers the lattice does not resolve, and its added
// mass exceeds its own. The explicit coupling (the fluid force of one step moves the grain in
// the next) then amplifies round-off into spurious motion. Measured (dx = 4.6e-4 m, MRT,
// tau 0.533, rho_s/rho_f = 2.63, R = 2 dx, R_h = 1.6 dx, closed boxes, 2026-12-16): one grain in a
// 5 x 5-cell box (1.8 cells of fluid across its row and column) grows by ~1e5 per 0.1 s from
// 1e-30 until the guard stops it at 0.6 s; in a 6 x 6-cell box (2.8 cells) it decays. Four grains
// in a 9 x 9-cell box, 1.3 cells apart and 0.7 cells from the walls (2.6 cells across each row),
// reach 4e-3 J/m from a 1.4e-9 J/m kick in 0.065 s (from round-off without a kick) until they jam
// in contact; 1.3 cells apart with 2.4 cells to the walls (6.1 across), 2 apart in an 11-cell box
// (4.6) or nine grains 1.4 apart in a 14-cell box (4.4) decay. Not the DEM step (halving dt grows
// it faster), nor the grain's size in cells, nor two grains being close (the 6.1 case).
// Cost: O(n^2) over the [[grain]] entries (a scene lists few; generated and file beds are not
// checked here: their grains are not known before the bed is built).
void check_cages(const scene::SceneSpec& s) {
  const auto& L = s.grains.list;
  const double f = s.grains.hydraulic_radius_factor;
  for (std::size_t i = 0; i < L.size(); ++i) {
    // fluid along the row (x) and the column (y) through grain i, and the grains on them
    double fluid[2] = {s.lx, s.ly};
    std::vector<std::size_t> on;
    for (std::size_t j = 0; j < L.size(); ++j) {
      const double rh = L[j].radius * f;
      bool hit = false;
      for (int a = 0; a < 2; ++a) {
        const double off = a == 0 ? L[j].center.y - L[i].center.y : L[j].center.x - L[i].center.x;
        if (std::abs(off) < rh) {
          fluid[a] -= 2 * std::sqrt(rh * rh - off * off);
          hit = true;
        }
      }
      if (hit && j != i) on.push_back(j);
    }
    const double cx = fluid[0] / s.dx, cy = fluid[1] / s.dx;
    if (cx >= kMinCageClearanceCells || cy >= kMinCageClearanceCells) continue;
    const double dh = 2 * L[i].radius * f;
    std::string by = "the domain's sides";
    if (!on.empty()) {
      by += " and [[grain]]";
      for (std::size_t k = 0; k < on.size(); ++k) by += (k ? ", " : " ") + std::to_string(on[k]);
    }
    std::string fix = "Enlarge domain.size to at least " +
                      fmt_up(std::min(s.lx - fluid[0], s.ly - fluid[1]) + kMinCageClearanceCells * s.dx) +
                      " m in one direction";
    fix += on.empty() ? " or lower the grain's radius to at most " +
                            fmt_down((std::max(s.lx, s.ly) - kMinCageClearanceCells * s.dx) / (2 * f)) + " m"
                      : " or space the grains further apart";
    throw InputError(s.file, "domain.size",
                     "[[grain]] " + std::to_string(i) + " (hydraulic diameter " + fmt(dh, 3) + " m = " +
                         fmt(dh / s.dx, 3) + " cells) is caged by " + by + " in the " + fmt(s.lx / s.dx, 3) + " x " +
                         fmt(s.ly / s.dx, 3) + "-cell domain: the fluid across its row and its column is at most " +
                         fmt(std::max(cx, cy), 3) + " cells (< " + fmt(kMinCageClearanceCells, 3) +
                         "), too thin for the lattice, and the explicit grain-fluid coupling then gains energy from "
                         "nothing. " + fix);
  }
}

// A coupled grain lighter than the fluid: the added-mass instability of the explicit coupling
// (the momentum-exchange force of one LBM step, which reacts to the grain's velocity of the
// step before, moves the grain in the next; Ladd & Verberg 2001, J. Stat. Phys. 104). The
// force that reacts is carried by the fluid next to the grain's boundary links, so the
// critical density ratio falls with the grain's size in cells: measured (MRT, tau 0.533,
// 2026-12-16; docs/stability.md) unstable at rho_s/rho_f = 0.118 with R_h = 2.61 cells (one grain
// rising in a closed box), 0.177 with R_h = 2.09 (the smallest grain of erosion_onset's bed),
// 0.059 with R_h = 5.22; stable at 0.177 / 2.61, 0.236 / 2.09, 0.083 / 5.22. In
// C = (rho_s / rho_f) R_h: failed up to C = 0.37, stable from 0.43. Refused below
// C = kLightGrainC / R_h (1.2 x the largest failed C, the map's margin rule); between that and
// rho_s = rho_f a warning, and a failure then is diagnosed as the grains' (simulation.cpp).
void check_light_grains(const scene::SceneSpec& s, const GrainRange& radii, Preflight& p) {
  const double ratio = s.grains.density / s.fluid.density;
  if (ratio >= 1) return;
  const double rh = radii.rmin * s.grains.hydraulic_radius_factor, rh_cells = rh / s.dx;
  const double limit = kLightGrainC / rh_cells;
  const std::string what = "grains.density = " + fmt(s.grains.density, 4) + " kg/m^3 is " + fmt(ratio, 3) +
                           " of fluid.density = " + fmt(s.fluid.density, 4) + " kg/m^3";
  if (ratio < limit) {
    const std::string msg =
        what + "; grains this light for their size on the lattice (smallest hydraulic radius " + fmt(rh_cells, 3) +
        " cells) make the explicit grain-fluid coupling unstable (added-mass instability: measured unstable below a "
        "density ratio of about 0.37 / R_h in cells, refused below " + fmt(kLightGrainC, 3) + " / R_h = " +
        fmt(limit, 3) + "). Raise grains.density to at least " + fmt_up(limit * s.fluid.density) +
        " kg/m^3 or refine domain.dx to at most " + fmt_down(rh * ratio / kLightGrainC) + " m (more cells per grain)";
    if (!measuring_map()) throw InputError(s.file, "grains.density", msg);
    p.warnings.push_back("JETEROSION_STABILITY_MAP=1, not refused: grains.density: " + msg);
    return;
  }
  p.warnings.push_back(what + ": the grains are lighter than the fluid (accepted: above the measured limit " +
                       fmt(limit, 3) + " for " + fmt(rh_cells, 3) + " cells of hydraulic radius); the explicit "
                       "coupling can still go unstable for them (added-mass instability): a failure is then "
                       "diagnosed as the grains'");
}

// A coupled [[grain]] given a surface speed |v| + |omega| R: the solid map and the links follow
// a grain only while it moves less than coupling.max_cell_fraction cells per LBM step (the
// coupling guard stops the run there). Refused from 1/1.4 of that, the margin of the Mach limit
// (kMaxMach = 0.25 against the guard's 0.35), so the flow may speed it up a little. With the
// default 0.5 the Mach limit (0.144 cells/step) is the stricter one; a scene that lowers the
// fraction meets this one.
void check_fast_coupled_grains(const scene::SceneSpec& s, const Preflight& p) {
  const double lim = s.coupling.max_cell_fraction / 1.4;
  for (std::size_t i = 0; i < s.grains.list.size(); ++i) {
    const auto& g = s.grains.list[i];
    const double u = g.velocity.norm() + std::abs(g.angular_velocity) * g.radius;
    const double cells = u * p.scale.dt / s.dx;
    if (cells > lim && !measuring_map())
      throw InputError(s.file, "grain[" + std::to_string(i) + "].velocity",
                       "[[grain]] " + std::to_string(i) + " moves " + fmt(u, 3) + " m/s = " + fmt(cells, 3) +
                           " cells per LBM step, above " + fmt(lim, 3) + " (1/1.4 of coupling.max_cell_fraction = " +
                           fmt(s.coupling.max_cell_fraction, 3) + ", where the coupling guard stops a run: the solid "
                           "map cannot follow a faster grain). Raise fluid.lattice_speed to at least " +
                           fmt_up(u / lim) + " m/s or lower the grain's speed to at most " +
                           fmt_down(lim * s.dx / p.scale.dt) + " m/s");
  }
}

// A dry [[grain]] fired at a wall or at another grain: the contact must stop it before the
// overlap reaches the DEM guard's limit (dem::DemConfig::max_overlap_ratio = 0.5 of the smaller
// radius). The largest overlap of the impact is dem::peak_impact_overlap (linear Kelvin-Voigt,
// the damping ratio the solver runs): measured (kn 1.1e5, R 1.5 mm, rho_s 2230, e 0.5, a grain
// 0.6 mm above the bottom wall, 2026-12-16): 1 m/s -> 0.172 R, 2 m/s -> 0.353 R (predicted
// 0.18, 0.36), 3 m/s -> the guard (predicted 0.54). Refused from 1/1.2 of the guard's limit.
// Impacts: against a wall (m_eff = m; any non-periodic side), against another [[grain]] at the
// relative speed |v_i - v_j| (m_eff = m_i m_j / (m_i + m_j)), against a grain of a bed at rest
// (the bed's smallest grain). The bound is free flight: a coupled grain is also braked by the
// fluid and the film it squeezes, by a factor that falls with speed (measured 0.6 mm above a
// wall, viscosity 1e-4 m^2/s, lattice_speed 60: 8 m/s with kn 1.1e5 reached 0.185 R against the
// bound's 1.5 R, but with kn 1.1e4 the DEM guard; 5 m/s at lattice_speed 50 0.085 R against
// 0.94 R), so no lower bound on the braking is known and coupled grains are held to free flight
// too (conservative: the first case above is refused). Gravity acts on a coupled grain with its
// buoyancy, g (1 - rho_f / rho_s) (upwards for a grain lighter than the fluid).
// With gravity the impact speed includes what a fall to the sides adds (an energy bound).
void check_grain_impacts(const scene::SceneSpec& s, const GrainRange& radii, const dem::ContactParams& law) {
  const double guard = dem::DemConfig{}.max_overlap_ratio, lim = guard / 1.2;
  bool walls = false;  // outlets hold grains too (grains.contain_at_outlets) or let them leave
  for (scene::SideKind k : s.sides) walls = walls || k != scene::SideKind::Periodic;
  const auto& L = s.grains.list;
  const double rho = s.grains.density, pi = std::numbers::pi;
  const bool bed = s.grains.mean_diameter > 0 || !s.grains.bed_file.empty();
  const bool coupled = s.has(Effect::Coupling) && s.has(Effect::Fluid);
  const double buoyancy = coupled ? 1 - s.fluid.density / s.grains.density : 1.0;
  const Vec2 g = s.has(Effect::Gravity) ? Vec2{s.gravity.x * buoyancy, s.gravity.y * buoyancy} : Vec2{0, 0};
  for (std::size_t i = 0; i < L.size(); ++i) {
    const double ri = L[i].radius, mi = rho * pi * ri * ri;
    // with gravity, the speed a fall to the sides can add: |v|^2 + 2 (|g_x| dx + |g_y| dy), d the
    // distance to the side g points to along each axis (energy: an upper bound for any path)
    const auto& c = L[i].center;
    const double fall_x = g.x < 0 ? c.x - ri : s.lx - c.x - ri, fall_y = g.y < 0 ? c.y - ri : s.ly - c.y - ri;
    const double vi = std::sqrt(L[i].velocity.norm() * L[i].velocity.norm() +
                                2 * (std::abs(g.x) * std::max(0.0, fall_x) + std::abs(g.y) * std::max(0.0, fall_y)));
    if (!(vi > 0)) continue;
    const bool falls = vi > L[i].velocity.norm();
    double worst = 0, v_worst = 0;
    std::string with;
    auto consider = [&](double v, double m_eff, double r_min, std::string who) {
      const double ratio = dem::peak_impact_overlap(law, m_eff, v) / r_min;
      if (ratio > worst) {
        worst = ratio;
        v_worst = v;
        with = std::move(who);
      }
    };
    if (walls) consider(vi, mi, ri, "a wall");
    for (std::size_t j = 0; j < L.size(); ++j) {
      if (j == i) continue;
      const double rj = L[j].radius, mj = rho * pi * rj * rj;
      consider((L[i].velocity - L[j].velocity).norm(), mi * mj / (mi + mj), std::min(ri, rj),
               "[[grain]] " + std::to_string(j));
    }
    if (bed && radii.rmin > 0) {
      const double mj = rho * pi * radii.rmin * radii.rmin;
      consider(vi, mi * mj / (mi + mj), std::min(ri, radii.rmin), "the bed's smallest grain");
    }
    if (worst > lim && !measuring_map())
      throw InputError(s.file, "grain[" + std::to_string(i) + "].velocity",
                       "[[grain]] " + std::to_string(i) + " hitting " + with + " at " + fmt(v_worst, 3) +
                           " m/s" + (falls ? std::string(" (with what gravity adds on its way)") : "") +
                           (coupled ? " in free flight (the fluid's braking not counted: no bound on it is known)" : "") +
                           " would overlap by " + fmt(worst, 3) + " of its radius before the contact stops it "
                           "(Kelvin-Voigt peak overlap, grains.kn = " + fmt(law.kn, 4) + " N/m per m), above " +
                           fmt(lim, 3) + " (1/1.2 of the DEM guard's limit " + fmt(guard, 2) + "). " +
                           (falls ? std::string("Start the grain closer to the side it falls to, or raise")
                                  : "Lower the grain's speed to at most " + fmt_down(v_worst * lim / worst) +
                                        " m/s or raise") +
                           " grains.kn to at least " + fmt_up(law.kn * (worst / lim) * (worst / lim)) + " N/m per m");
  }
}

}  // namespace detail

}  // namespace je::units
