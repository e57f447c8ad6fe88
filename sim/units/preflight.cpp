#include "sim/units/preflight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>

#include "sim/dem/contact_params.hpp"
#include "sim/dem/time_step.hpp"
#include "sim/lbm/guard.hpp"
#include "sim/units/preflight_detail.hpp"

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

namespace detail {
// Measurement only (scripts/stability_map.sh): with JETEROSION_STABILITY_MAP=1 in the
// environment the Mach, grid-Reynolds, light-grain and fast-grain refusals are lifted (warnings),
// so that the map can measure what happens beyond the acceptance region (the runtime guard still stops a run at local
// Mach 0.35 or at a non-finite population). Off unless that variable is exactly "1".
bool measuring_map() {
  const char* v = std::getenv("JETEROSION_STABILITY_MAP");
  return v && std::string(v) == "1";
}
std::string fmt(double v, int prec) {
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
}  // namespace detail
using detail::fmt;
using detail::fmt_down;
using detail::fmt_up;
using detail::measuring_map;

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
    // The one-step viscous caps summed over a grain's contacts (docs/contact_law.md): with its
    // neighbours held, a grain with z contacts has its slip rotation multiplied by (1 - f z 2/3)
    // (shear) and (1 - f z) (rolling) per DEM step, unstable above f = 3/z and 2/z; a packed bed
    // has z up to 6, so above f = 1/3 its grains jitter, bounded by Coulomb. Measured on
    // critical_velocity.toml with the inlet off: 2.3 mm/s of through-flow above the bed at f = 1,
    // none at 0.25. A note (the default keeps earlier results), for beds in a flow only.
    const bool bed = (s.grains.mean_diameter > 0 && s.grains.bed_height > 0) || !s.grains.bed_file.empty();
    if (fluid && s.has(Effect::Coupling) && bed && ct.viscous_cap > 1.0 / 3 && (ct.ks > 0 || ct.rolling_viscosity > 0))
      p.notes.push_back("grains.viscous_cap = " + fmt(ct.viscous_cap, 3) +
                        ": a bed grain with 3 or more contacts gets every contact's one-step viscous cap at once and "
                        "jitters (bounded by Coulomb friction), so the bed creeps and drives a small flow through "
                        "itself (measured with the inlet off: 2.3 mm/s above the bed at 1, none at 0.25); 0.25 "
                        "holds it. The default 1 keeps the results of earlier releases (docs/contact_law.md)");
    if (fluid && s.has(Effect::Coupling)) detail::check_cages(s);
    if (fluid && s.has(Effect::Coupling)) detail::check_light_grains(s, radii, p);
    if (fluid && s.has(Effect::Coupling)) detail::check_fast_coupled_grains(s, p);
    detail::check_grain_impacts(s, radii, law);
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
