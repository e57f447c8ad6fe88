#include "sim/units/preflight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>

#include "sim/dem/contact_params.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/time_step.hpp"
#include "sim/lbm/guard.hpp"

namespace je::units {

using scene::Collision;
using scene::Effect;

double max_grid_reynolds(Collision c) {
  switch (c) {
    case Collision::Bgk: return 20.0;
    // TRT (and MRT with the magic s_q, which has the same slow odd rate): a nozzle jet at
    // tau 0.515 fails at grid Re 12 (the velocity inlet where it meets the wall drifts and
    // diverges when the odd moments relax slowly), runs at 10 (free_jet_ci lattice, 0.4 s;
    // docs/stability.md). BGK and MRT with s_q = 1.9 run that case to grid Re 20.
    // Acceptance rule (docs/stability.md, the map over tau 0.502 - 0.6, Mach to 0.3, free jet,
    // fixed and moving bed): at most 1/1.2 of the smallest grid Re at which a case failed
    // (TRT, magic MRT: 12 -> 10), no higher than the largest measured stable in every kind
    // (BGK and MRT s_q 1.9: stable to 260 on the reduced domains, 20 on the full lattice).
    case Collision::Trt: return 10.0;
    case Collision::Mrt: return 60.0;
  }
  return 20.0;
}

GrainRange grain_range(const scene::SceneSpec& s) {
  GrainRange g;
  double rmin = HUGE_VAL, rmax = 0, sum = 0;
  int n = 0;
  for (auto& e : s.grains.list) {
    rmin = std::min(rmin, e.radius);
    rmax = std::max(rmax, e.radius);
    sum += e.radius;
    ++n;
  }
  if (s.grains.mean_diameter > 0) {
    // Dmin + Dmax = 2 Dmean, Dmax/Dmin = p
    double p = s.grains.polydispersity, dmin = 2 * s.grains.mean_diameter / (1 + p);
    rmin = std::min(rmin, dmin / 2);
    rmax = std::max(rmax, p * dmin / 2);
    sum += s.grains.mean_diameter / 2;
    ++n;
  }
  if (n) g = {rmin, rmax, sum / n};
  return g;
}

namespace {
// Measurement only (scripts/stability_map.sh): with JETEROSION_STABILITY_MAP=1 in the
// environment the Mach, grid-Reynolds, light-grain and fast-grain refusals are lifted (warnings),
// so that the map can measure what happens beyond the acceptance region (the runtime guard still stops a run at local
// Mach 0.35 or at a non-finite population). Off unless that variable is exactly "1".
bool measuring_map() {
  const char* v = std::getenv("JETEROSION_STABILITY_MAP");
  return v && std::string(v) == "1";
}
std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
// A bound for a hint, rounded to 3 significant digits towards the safe side, so that "refine
// dx to at most X" never prints the current dx (X is rounded down) and "raise ... to at least
// Y" never prints the current value (Y is rounded up).
std::string fmt_down(double v) {
  if (!(v > 0)) return fmt(v, 3);
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return fmt(std::floor(v / p * (1 - 1e-12)) * p, 3);
}
std::string fmt_up(double v) {
  if (!(v > 0)) return fmt(v, 3);
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return fmt(std::ceil(v / p * (1 + 1e-12)) * p, 3);
}
}  // namespace

std::string format_bytes(double b) {
  char out[64];
  if (b >= 1e9) std::snprintf(out, sizeof out, "%.3g GB", b * 1e-9);
  else std::snprintf(out, sizeof out, "%.3g MB", b * 1e-6);
  return out;
}

void check_memory(const scene::SceneSpec& s, const Preflight& p, double available) {
  const double need = p.memory.total();
  if (!(available > 0) || need <= available) return;
  std::string fix;
  if (p.memory.lattice + p.memory.fields > 0.5 * need) {
    // lattice and field memory scale as 1/dx^2
    const double dx_fit = s.dx * std::sqrt(need / (0.8 * available));
    fix = "coarsen domain.dx to at least " + fmt_up(dx_fit) + " m (memory falls as 1/dx^2) or shrink domain.size";
  } else {
    fix = "use fewer grains (a smaller bed or larger grains)";
  }
  throw InputError(s.file, "domain.dx",
                   "the run needs about " + format_bytes(need) + " of memory (lattice " + format_bytes(p.memory.lattice) +
                       ", fields " + format_bytes(p.memory.fields) + ", coupling " + format_bytes(p.memory.coupling) +
                       ", DEM " + format_bytes(p.memory.dem) + ") but this machine has " + format_bytes(available) +
                       " available: " + fix);
}

// Memory from the scene alone, before anything is allocated. Per cell (with the one-cell halo):
// two copies of 9 populations (sizeof(T) each) and one flag byte (lbm/lattice.cpp); the derived
// fields at output, 6 float arrays plus 3 float scratch arrays (simulation.cpp FluidPart::fields);
// with moving grains one 4-byte owner per cell (coupling/moving_grains). Per disk: its links,
// about 3 per boundary cell of its hydraulic perimeter pi D_h / dx at 20 bytes each (coupling/link.hpp)
// with as much again for the compiled streams and covered-cell lists; per moving grain about
// 1 kB of DEM state, neighbour and contact lists. Grains of a generated bed are counted from the
// bed area at a packing fraction of 0.85.
void estimate_memory(const scene::SceneSpec& s, const GrainRange& radii, Preflight& p) {
  MemoryEstimate& m = p.memory;
  const bool fluid = s.has(Effect::Fluid);
  double n_moving = double(s.grains.list.size()), n_fixed = double(s.obstacles.size());
  if (s.grains.mean_diameter > 0 && s.grains.bed_file.empty()) {
    const double d = s.grains.mean_diameter, pd = s.grains.polydispersity;
    const double dmin = 2 * d / (1 + pd), dmax = pd * dmin;
    const double area = 0.25 * std::numbers::pi * (d * d + (dmax - dmin) * (dmax - dmin) / 12);
    const double n = 0.85 * s.lx * s.grains.bed_height / area;
    if (s.has(Effect::Grains)) n_moving += n;
    else if (s.has(Effect::Obstacles) && s.obstacle_bed.empty()) n_fixed += n;
  }
  p.grain_count_estimate = n_moving;
  if (fluid) {
    const double cells = (std::round(s.lx / s.dx) + 2) * (std::round(s.ly / s.dx) + 2);
    const double pop = s.fluid.precision == scene::Precision::Float ? 4 : 8;
    m.lattice = cells * (18 * pop + 1);
    m.fields = cells * 9 * 4;
    const double rh = radii.rmean > 0 ? radii.rmean * s.grains.hydraulic_radius_factor : 0;
    const double links_per_disk = 3 * std::max(1.0, 2 * std::numbers::pi * rh / s.dx) * 20 * 2;
    if (s.has(Effect::Coupling)) m.coupling += cells * 4 + n_moving * links_per_disk;
    if (s.has(Effect::Obstacles)) m.coupling += n_fixed * links_per_disk;
  }
  if (s.has(Effect::Grains)) m.dem = n_moving * 1024;
}

namespace {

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
// (the bed's smallest grain). Only where nothing else slows the grain: a coupled grain is
// braked by the fluid and the film it squeezes (measured: 5 m/s from 0.6 mm above a wall, at
// lattice_speed 50, reached 0.085 R, the bound 1.26 R), and is bounded by the Mach limit.
// With gravity the impact speed includes what a fall to the sides adds (an energy bound).
void check_grain_impacts(const scene::SceneSpec& s, const GrainRange& radii, const dem::ContactParams& law) {
  const double guard = dem::DemConfig{}.max_overlap_ratio, lim = guard / 1.2;
  bool walls = false;  // outlets hold grains too (grains.contain_at_outlets) or let them leave
  for (scene::SideKind k : s.sides) walls = walls || k != scene::SideKind::Periodic;
  const auto& L = s.grains.list;
  const double rho = s.grains.density, pi = std::numbers::pi;
  const bool bed = s.grains.mean_diameter > 0 || !s.grains.bed_file.empty();
  const Vec2 g = s.has(Effect::Gravity) ? s.gravity : Vec2{0, 0};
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
                           " would overlap by " + fmt(worst, 3) + " of its radius before the contact stops it "
                           "(Kelvin-Voigt peak overlap, grains.kn = " + fmt(law.kn, 4) + " N/m per m), above " +
                           fmt(lim, 3) + " (1/1.2 of the DEM guard's limit " + fmt(guard, 2) + "). " +
                           (falls ? std::string("Start the grain closer to the side it falls to, or raise")
                                  : "Lower the grain's speed to at most " + fmt_down(v_worst * lim / worst) +
                                        " m/s or raise") +
                           " grains.kn to at least " + fmt_up(law.kn * (worst / lim) * (worst / lim)) + " N/m per m");
  }
}

}  // namespace

Preflight preflight(const scene::SceneSpec& s, GrainRange radii) {
  Preflight p;
  const bool fluid = s.has(Effect::Fluid);
  const bool grains = s.has(Effect::Grains);
  auto add = [&](std::string key, std::string label, double v, std::string unit) {
    p.rows.push_back({std::move(key), std::move(label), v, std::move(unit)});
  };
  const std::string& f = s.file;

  if (fluid) {
    const auto& fl = s.fluid;
    p.scale = LatticeScale{s.dx, s.dx / fl.lattice_speed, fl.density};
    {
      // cell indices are 32-bit (int per axis, uint32 links): a larger lattice cannot be addressed
      const double cx = std::round(s.lx / s.dx), cy = std::round(s.ly / s.dx);
      if (cx > 1e9 || cy > 1e9 || (cx + 2) * (cy + 2) > 4.0e9)
        throw InputError(f, "domain.dx",
                         "domain.dx = " + fmt(s.dx, 4) + " m gives " + fmt(cx, 3) + " x " + fmt(cy, 3) + " = " +
                             fmt(cx * cy, 3) + " cells, more than the 4e9 a lattice can address (and far more than "
                             "any memory holds): coarsen domain.dx to at least " +
                             fmt_up(std::sqrt(s.lx * s.ly / 1e8)) + " m (1e8 cells)");
    }
    p.nx = int(std::lround(s.lx / s.dx));
    p.ny = int(std::lround(s.ly / s.dx));
    p.nu_lu = p.scale.to_lattice_viscosity(fl.viscosity);
    p.tau = 3 * p.nu_lu + 0.5;
    p.s_nu = 1 / p.tau;
    // the fastest prescribed speed, and what prescribes it (for the message)
    auto faster = [&](double u, std::string what) {
      if (u > p.u_max) {
        p.u_max = u;
        p.u_max_source = std::move(what);
      }
    };
    for (std::size_t i = 0; i < s.inlets.size(); ++i)
      faster(s.inlets[i].max_over(s.duration), "the peak of inlet " + std::to_string(i) + " over the run");
    faster(std::abs(fl.initial_velocity), "fluid.initial_velocity");
    if (s.has(Effect::Coupling))  // a grain drags the fluid at its surface speed |v| + |omega| R
      for (std::size_t i = 0; i < s.grains.list.size(); ++i) {
        const auto& g = s.grains.list[i];
        faster(g.velocity.norm() + std::abs(g.angular_velocity) * g.radius,
               "the surface speed |velocity| + |angular_velocity| radius of [[grain]] " + std::to_string(i));
      }
    p.u_max_lu = p.scale.to_lattice_velocity(p.u_max);
    p.mach = p.u_max_lu * std::sqrt(3.0);
    p.re_grid = p.u_max_lu / p.nu_lu;
    double b = 0;
    for (auto& in : s.inlets) b = std::max(b, in.width);
    p.re_jet = b > 0 ? p.u_max * b / fl.viscosity : 0;
    p.lbm_steps = std::ceil(s.duration / p.scale.dt);

    // tau <= 1/2 : negative viscosity, no scheme can be stable.
    if (p.tau <= 0.5 + 1e-12) {
      double c_max = 3 * fl.viscosity / (0.01 * s.dx);  // tau = 0.51
      throw InputError(f, "fluid.lattice_speed",
                       "tau = " + fmt(p.tau, 6) + " <= 0.5: the lattice viscosity is not positive. Lower "
                       "fluid.lattice_speed to at most " + fmt_down(c_max) + " m/s (tau = 0.51) or raise fluid.viscosity");
    }
    const bool map = measuring_map();
    auto refuse = [&](const char* key, const std::string& msg) {
      if (!map) throw InputError(f, key, msg);
      p.warnings.push_back(std::string("JETEROSION_STABILITY_MAP=1, not refused: ") + key + ": " + msg);
    };
    if (p.mach > kMaxMach) {
      double c_min = p.u_max * std::sqrt(3.0) / 0.1;
      refuse("fluid.lattice_speed",
                       "Mach number " + fmt(p.mach, 3) + " of " + p.u_max_source + " (" + fmt(p.u_max, 3) +
                           " m/s at fluid.lattice_speed = " + fmt(fl.lattice_speed, 4) + " m/s) is above the limit " +
                           fmt(kMaxMach, 3) + " (the runtime guard stops a run at local Mach " +
                           fmt(lbm::kGuardMachLimit, 3) + "; compressibility errors grow as Ma^2). Raise "
                           "fluid.lattice_speed to at least " + fmt_up(c_min) + " m/s (Ma = 0.1)");
    }
    const double re_lim = max_grid_reynolds(fl.collision == Collision::Mrt && fl.mrt_magic_sq ? Collision::Trt
                                                                                              : fl.collision);
    if (p.re_grid > re_lim) {
      // u_lu/nu_lu = u dx / nu is independent of lattice_speed: refine dx or change the model.
      double dx_max = re_lim * fl.viscosity / std::max(p.u_max, 1e-30);
      std::string alt = fl.collision != Collision::Mrt ? " or use fluid.collision = \"mrt\" (limit " +
                                                             fmt(max_grid_reynolds(Collision::Mrt), 3) + ")"
                                                       : "";
      refuse("domain.dx",
                       "grid Reynolds number u dx / nu = " + fmt(p.re_grid, 3) + " (tau = " + fmt(p.tau, 5) +
                           ") exceeds the stability limit " + fmt(re_lim, 3) + " of " +
                           scene::name_of(fl.collision) + ": refine domain.dx to at most " + fmt_down(dx_max) + " m" + alt);
    }
    if (p.mach > kNoteMach)
      p.warnings.push_back("Mach " + fmt(p.mach, 3) + " of " + p.u_max_source + " > " + fmt(kNoteMach, 2) +
                           ": compressibility error ~Ma^2 = " + fmt(p.mach * p.mach, 2) +
                           "; raise fluid.lattice_speed for accuracy");
    else if (p.mach > 0.1)
      p.notes.push_back("Mach " + fmt(p.mach, 3) + " of " + p.u_max_source + " (between 0.1 and " + fmt(kNoteMach, 2) +
                        "): compressibility error ~Ma^2 = " + fmt(p.mach * p.mach, 2) +
                        " of the dynamic pressure; raise fluid.lattice_speed to lower it");
    if (fl.collision == Collision::Bgk && p.tau < 0.55)
      p.warnings.push_back("BGK with tau = " + fmt(p.tau, 4) + " < 0.55 is close to its stability limit; "
                           "MRT (fluid.collision = \"mrt\") is more robust");
    for (std::size_t i = 0; i < s.inlets.size(); ++i) {
      double cells = s.inlets[i].width / s.dx;
      if (cells < 3 * (1 - 1e-9))  // 2.9999999 cells is 3 cells up to rounding
        throw InputError(f, "inlet.width",
                         "inlet " + std::to_string(i) + " is " + fmt(cells, 6) + " cells wide (< 3) at domain.dx = " +
                             fmt(s.dx, 6) + " m: refine domain.dx to at most " + fmt_down(s.inlets[i].width / 3) +
                             " m or widen the inlet to at least " + fmt_up(3 * s.dx) + " m");
    }
    if (fl.collision == Collision::Mrt) {
      p.s_e = fl.s_e;
      p.s_eps = fl.s_eps;
      p.s_q = fl.mrt_magic_sq ? 8 * (2 - p.s_nu) / (8 - p.s_nu) : fl.s_q;
    }
    // the solver's own check of its rates (each in (0, 2), TRT's odd rate too): its DomainError
    // names the lbm parameter, which scene::located maps to the scene key and line
    lbm::pick_stream_collide<double>(collision_params(s, p));
    add("dx", "cell size dx", s.dx, "m");
    add("dt", "LBM time step dt = dx / lattice_speed", p.scale.dt, "s");
    add("nx", "cells in x", p.nx, "");
    add("ny", "cells in y", p.ny, "");
    add("tau", "relaxation time tau", p.tau, "");
    add("nu_lu", "lattice viscosity", p.nu_lu, "dx^2/dt");
    if (fl.collision == Collision::Mrt) {
      add("s_e", "MRT rate s_e (energy)", p.s_e, "");
      add("s_eps", "MRT rate s_eps (energy square)", p.s_eps, "");
      add("s_q", "MRT rate s_q (heat flux)", p.s_q, "");
      add("s_nu", "MRT rate s_nu = 1/tau (stress)", p.s_nu, "");
    }
    if (fl.collision == Collision::Trt) add("trt_magic", "TRT magic parameter", fl.trt_magic, "");
    add("u_max", "fastest prescribed speed over the run", p.u_max, "m/s");
    add("u_max_lu", "fastest prescribed speed, lattice", p.u_max_lu, "dx/dt");
    add("mach", "Mach number of the fastest prescribed speed", p.mach, "");
    add("mach_limit", "Mach limit (preflight; guard stops at 0.35)", kMaxMach, "");
    add("re_jet", "jet Reynolds number U b / nu", p.re_jet, "");
    add("re_grid", "grid Reynolds number u dx / nu", p.re_grid, "");
    add("lbm_steps", "LBM steps", p.lbm_steps, "");
  }

  if (grains || s.has(Effect::Obstacles)) {
    if (radii.rmin > 0) {
      p.cells_per_diameter = 2 * radii.rmin / s.dx;
      p.cells_per_hydraulic_diameter = p.cells_per_diameter * s.grains.hydraulic_radius_factor;
      if (fluid) {
        add("cells_per_diameter", "cells per smallest grain diameter", p.cells_per_diameter, "");
        add("cells_per_hydraulic_diameter", "cells per smallest hydraulic diameter", p.cells_per_hydraulic_diameter, "");
        // Refused only where it is meaningless (a grain can cover no lattice node); a coarse but
        // meaningful resolution is the user's choice (the paper ran its 1 mm grains at 2.8 cells per
        // hydraulic diameter) and gets a warning with what is known of its error.
        const double dh_min = 2 * radii.rmin * s.grains.hydraulic_radius_factor;
        if (p.cells_per_hydraulic_diameter < kMinCellsPerHydraulicDiameter)
          throw InputError(f, "domain.dx",
                           "only " + fmt(p.cells_per_hydraulic_diameter, 3) +
                               " cells across the smallest hydraulic diameter (" + fmt(dh_min, 3) +
                               " m): below the cell diagonal (1.41 cells) a grain can lie between lattice nodes and "
                               "cover none, so the fluid does not see it. Refine domain.dx to at most " +
                               fmt_down(dh_min / 4) + " m (4 cells) or raise grains.hydraulic_radius_factor");
        // Between 4 cells (what the refusal's fix above aims for) and 10 this is the shipped scenes'
        // deliberate resolution (8.35 cells is the paper's Table 1 for its 3 mm grains): a note;
        // below 4 cells a warning.
        if (p.cells_per_hydraulic_diameter < 10)
          (p.cells_per_hydraulic_diameter < kWarnCellsPerHydraulicDiameter ? p.warnings : p.notes).push_back(
              "only " + fmt(p.cells_per_hydraulic_diameter, 3) +
              " cells across the smallest hydraulic diameter: grain forces are under-resolved; " +
              measured_error_text(2 * radii.rmean / s.dx, grains && s.has(Effect::Coupling)) +
              ". For accuracy refine domain.dx to at most " + fmt_down(dh_min / 10) + " m (10 cells)");
      }
    }
  }

  if (grains && radii.rmin > 0) {
    const auto& ct = s.grains.contact;
    const double m_min = s.grains.density * std::numbers::pi * radii.rmin * radii.rmin;  // kg/m
    const double m_star = m_min / 2;
    double zeta;  // textbook zeta(e) (< 1 for every e): sets the quoted contact time t_c
    if (ct.eta_n)
      zeta = *ct.eta_n / (2 * std::sqrt(ct.kn * m_star));
    else {
      double le = std::log(ct.restitution);
      zeta = -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
    }
    // the damping ratio the solver runs (sim/simulation: eta_n as given, or the clamped law's
    // zeta for the restitution, dem/contact_params.hpp): sets the explicit stability bound
    dem::ContactParams law;
    law.kn = ct.kn;
    law.damping_ratio = ct.eta_n ? zeta : dem::damping_ratio_for_restitution(ct.restitution);
    if (zeta >= 1)
      throw InputError(f, "grains.eta_n", "normal damping is overcritical (zeta = " + fmt(zeta, 3) +
                                              "): contacts never rebound; lower grains.eta_n below " +
                                              fmt(2 * std::sqrt(ct.kn * m_star), 3));
    if (s.grains.mean_diameter > 0 && s.grains.bed_file.empty() && s.grains.bed_height > 0) {
      // A generated bed is deposited dry under g (dem/bed.cpp): a bottom contact carries the
      // column above it, F ~ rho_s phi H D g per unit depth (phi ~ 0.82), so its overlap is
      // delta/R ~ 2 rho_s phi H g / kn. The falling grains' impacts and the force chains carry
      // several times that: measured on erosion_onset.toml's bed (H = 0.02 m, rho_s = 2230 kg/m^3),
      // kn = 8e3 (mean 0.09 R) reaches the DEM guard's 0.5 R during deposition, kn = 1e4 (0.072 R)
      // deposits. Refused above a mean of 0.075 R; the fix names kn for a mean of 5 % of R.
      const double g = 9.81, phi = 0.82;
      const double ratio = 2 * s.grains.density * phi * s.grains.bed_height * g / ct.kn;
      if (ratio > 0.075)
        throw InputError(f, "grains.kn",
                         "grains.kn = " + fmt(ct.kn, 4) + " N/m per m is too soft for the generated bed: under its own "
                         "weight (bed_height " + fmt(s.grains.bed_height, 3) + " m) the bottom contacts would overlap by about " +
                             fmt(ratio, 2) + " R on average, and the deposition then reaches the DEM's limit of 0.5 R in places (measured: refused above 0.075 R). Raise grains.kn to at least " +
                             fmt_up(2 * s.grains.density * phi * s.grains.bed_height * g / 0.05) +
                             " N/m per m (5 % of R) or lower grains.bed_height");
    }
    if (fluid && s.has(Effect::Coupling)) check_cages(s);
    if (fluid && s.has(Effect::Coupling)) check_light_grains(s, radii, p);
    if (fluid && s.has(Effect::Coupling)) check_fast_coupled_grains(s, p);
    if (!s.has(Effect::Coupling)) check_grain_impacts(s, radii, law);
    const double omega0 = std::sqrt(ct.kn / m_star);
    p.dem_contact_time = std::numbers::pi / (omega0 * std::sqrt(1 - zeta * zeta));
    p.dem_stability_dt = dem::damped_stability_bound(law, m_star);  // damped oscillator, explicit
    double dt_target = dem::product_dt(p.dem_contact_time, law, m_star, s.grains.dt_safety);
    if (fluid && s.has(Effect::Coupling)) {
      // the count in double first: grains.kn has no upper bound, so it can exceed any int (and a
      // double-to-int conversion out of range is undefined behaviour); capped, it is refused below
      const double wanted = std::floor(p.scale.dt / dt_target) + 1;
      p.subcycles = wanted < double(std::numeric_limits<int>::max()) ? int(wanted) : std::numeric_limits<int>::max();
      if (p.subcycles > s.coupling.max_subcycles) {
        double dt_capped = p.scale.dt / s.coupling.max_subcycles;
        if (dt_capped > 0.5 * p.dem_stability_dt)
          throw InputError(f, "coupling.max_subcycles",
                           "the DEM needs " + fmt(wanted, 10) + " sub-cycles per LBM step (contact time " +
                               fmt(p.dem_contact_time, 3) + " s) but coupling.max_subcycles = " +
                               std::to_string(s.coupling.max_subcycles) + " gives a DEM step " + fmt(dt_capped, 3) +
                               " s above half the stability limit " + fmt(p.dem_stability_dt, 3) +
                               " s: raise coupling.max_subcycles to " + fmt(wanted, 10) +
                               " or raise fluid.lattice_speed");
        // a cap the scene sets itself (the paper's 2) is a deliberate choice: a note; the default
        // cap reached silently is a warning
        const std::string msg = "sub-cycles capped at " + std::to_string(s.coupling.max_subcycles) + " (wanted " +
                                std::to_string(p.subcycles) + "): " + fmt(p.dem_contact_time / dt_capped, 3) +
                                " DEM steps per contact";
        if (s.locations.count("coupling.max_subcycles"))
          p.notes.push_back(msg + " (coupling.max_subcycles set by the scene)");
        else
          p.warnings.push_back(msg);
        p.subcycles = s.coupling.max_subcycles;
      }
      p.dem_dt = p.scale.dt / p.subcycles;
    } else {
      p.dem_dt = dt_target;
      p.subcycles = 0;
    }
    p.dem_steps = std::ceil(s.duration / p.dem_dt);
    add("dem_contact_time", "DEM contact duration t_c (lightest pair)", p.dem_contact_time, "s");
    add("dem_critical_dt", "DEM critical step 2/omega0 (damped)", p.dem_stability_dt, "s");
    add("dem_dt", "DEM time step", p.dem_dt, "s");
    if (p.subcycles) add("dem_subcycles", "DEM sub-cycles per LBM step", p.subcycles, "");
    add("dem_steps", "DEM steps", p.dem_steps, "");
  }
  estimate_memory(s, radii, p);
  add("memory_estimate", "memory estimate (lattice, fields, links, DEM)", p.memory.total(), "bytes");
  return p;
}

lbm::CollisionParams collision_params(const scene::SceneSpec& s, const Preflight& p) {
  lbm::CollisionParams cp;
  cp.model = s.fluid.collision == Collision::Bgk   ? lbm::Collision::Bgk
             : s.fluid.collision == Collision::Trt ? lbm::Collision::Trt
                                                   : lbm::Collision::Mrt;
  cp.tau = p.tau;
  cp.trt_lambda = s.fluid.trt_magic;
  cp.s_e = s.fluid.s_e;
  cp.s_eps = s.fluid.s_eps;
  cp.s_q = s.fluid.s_q;
  cp.magic_sq = s.fluid.mrt_magic_sq;
  cp.force_x = p.scale.to_lattice_acceleration(s.fluid.body_force.x);
  cp.force_y = p.scale.to_lattice_acceleration(s.fluid.body_force.y);
  return cp;
}

std::string format_table(const Preflight& p) {
  std::ostringstream os;
  os << "units and stability (SI <-> lattice)\n";
  for (auto& r : p.rows) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-44s %12.6g %s\n", r.label.c_str(), r.value, r.unit.c_str());
    os << b;
  }
  for (auto& n : p.notes) os << "  note: " << n << "\n";
  return os.str();
}

}  // namespace je::units
