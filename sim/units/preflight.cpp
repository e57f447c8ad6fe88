#include "sim/units/preflight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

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
std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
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
    p.nx = int(std::lround(s.lx / s.dx));
    p.ny = int(std::lround(s.ly / s.dx));
    p.nu_lu = p.scale.to_lattice_viscosity(fl.viscosity);
    p.tau = 3 * p.nu_lu + 0.5;
    p.s_nu = 1 / p.tau;
    for (auto& in : s.inlets) p.u_max = std::max(p.u_max, in.max_over(s.duration));
    p.u_max = std::max(p.u_max, std::abs(fl.initial_velocity));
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
                       "fluid.lattice_speed to at most " + fmt(c_max, 3) + " m/s (tau = 0.51) or raise fluid.viscosity");
    }
    if (p.mach >= 0.3) {
      double c_min = p.u_max * std::sqrt(3.0) / 0.1;
      throw InputError(f, "fluid.lattice_speed",
                       "Mach number " + fmt(p.mach, 3) + " of the fastest inlet (" + fmt(p.u_max, 3) +
                           " m/s) is >= 0.3: compressibility errors dominate and the run is unstable. Raise "
                           "fluid.lattice_speed to at least " + fmt(c_min, 3) + " m/s (Ma = 0.1)");
    }
    const double re_lim = max_grid_reynolds(fl.collision == Collision::Mrt && fl.mrt_magic_sq ? Collision::Trt
                                                                                              : fl.collision);
    if (p.re_grid > re_lim) {
      // u_lu/nu_lu = u dx / nu is independent of lattice_speed: refine dx or change the model.
      double dx_max = re_lim * fl.viscosity / std::max(p.u_max, 1e-30);
      std::string alt = fl.collision != Collision::Mrt ? " or use fluid.collision = \"mrt\" (limit " +
                                                             fmt(max_grid_reynolds(Collision::Mrt), 3) + ")"
                                                       : "";
      throw InputError(f, "domain.dx",
                       "grid Reynolds number u dx / nu = " + fmt(p.re_grid, 3) + " (tau = " + fmt(p.tau, 5) +
                           ") exceeds the stability limit " + fmt(re_lim, 3) + " of " +
                           scene::name_of(fl.collision) + ": refine domain.dx to at most " + fmt(dx_max, 3) + " m" + alt);
    }
    if (p.mach > 0.1)
      p.warnings.push_back("Mach " + fmt(p.mach, 3) + " > 0.1: compressibility error ~Ma^2 = " +
                           fmt(p.mach * p.mach, 2) + "; raise fluid.lattice_speed for accuracy");
    if (fl.collision == Collision::Bgk && p.tau < 0.55)
      p.warnings.push_back("BGK with tau = " + fmt(p.tau, 4) + " < 0.55 is close to its stability limit; "
                           "MRT (fluid.collision = \"mrt\") is more robust");
    for (std::size_t i = 0; i < s.inlets.size(); ++i) {
      double cells = s.inlets[i].width / s.dx;
      if (cells < 3)
        throw InputError(f, "inlet.width",
                         "inlet " + std::to_string(i) + " is " + fmt(cells, 3) + " cells wide (< 3): refine domain.dx to at most " +
                             fmt(s.inlets[i].width / 3, 3) + " m or widen the inlet");
    }
    if (fl.collision == Collision::Mrt) {
      p.s_e = fl.s_e;
      p.s_eps = fl.s_eps;
      p.s_q = fl.mrt_magic_sq ? 8 * (2 - p.s_nu) / (8 - p.s_nu) : fl.s_q;
    }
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
    add("u_max", "fastest inlet velocity over the run", p.u_max, "m/s");
    add("u_max_lu", "fastest inlet velocity, lattice", p.u_max_lu, "dx/dt");
    add("mach", "Mach number of the fastest inlet", p.mach, "");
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
        if (p.cells_per_hydraulic_diameter < 4)
          throw InputError(f, "domain.dx",
                           "only " + fmt(p.cells_per_hydraulic_diameter, 3) +
                               " cells across the smallest hydraulic diameter: refine domain.dx to at most " +
                               fmt(2 * radii.rmin * s.grains.hydraulic_radius_factor / 6, 3) + " m");
        if (p.cells_per_hydraulic_diameter < 8)
          p.warnings.push_back("fewer than 8 cells per hydraulic diameter: forces carry ~10 % error");
      }
    }
  }

  if (grains && radii.rmin > 0) {
    const auto& ct = s.grains.contact;
    const double m_min = s.grains.density * std::numbers::pi * radii.rmin * radii.rmin;  // kg/m
    const double m_star = m_min / 2;
    double zeta;
    if (ct.eta_n)
      zeta = *ct.eta_n / (2 * std::sqrt(ct.kn * m_star));
    else {
      double le = std::log(ct.restitution);
      zeta = -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
    }
    if (zeta >= 1)
      throw InputError(f, "grains.eta_n", "normal damping is overcritical (zeta = " + fmt(zeta, 3) +
                                              "): contacts never rebound; lower grains.eta_n below " +
                                              fmt(2 * std::sqrt(ct.kn * m_star), 3));
    const double omega0 = std::sqrt(ct.kn / m_star);
    p.dem_contact_time = std::numbers::pi / (omega0 * std::sqrt(1 - zeta * zeta));
    p.dem_stability_dt = 2 / omega0 * (std::sqrt(1 + zeta * zeta) - zeta);  // damped oscillator, explicit
    double dt_target = p.dem_contact_time / s.grains.dt_safety;
    if (fluid && s.has(Effect::Coupling)) {
      p.subcycles = int(std::floor(p.scale.dt / dt_target)) + 1;
      if (p.subcycles > s.coupling.max_subcycles) {
        double dt_capped = p.scale.dt / s.coupling.max_subcycles;
        if (dt_capped > 0.5 * p.dem_stability_dt)
          throw InputError(f, "coupling.max_subcycles",
                           "the DEM needs " + std::to_string(p.subcycles) + " sub-cycles per LBM step (contact time " +
                               fmt(p.dem_contact_time, 3) + " s) but coupling.max_subcycles = " +
                               std::to_string(s.coupling.max_subcycles) + " gives a DEM step " + fmt(dt_capped, 3) +
                               " s above half the stability limit " + fmt(p.dem_stability_dt, 3) +
                               " s: raise coupling.max_subcycles to " + std::to_string(p.subcycles) +
                               " or raise fluid.lattice_speed");
        p.warnings.push_back("sub-cycles capped at " + std::to_string(s.coupling.max_subcycles) + " (wanted " +
                             std::to_string(p.subcycles) + "): " +
                             fmt(p.dem_contact_time / dt_capped, 3) + " DEM steps per contact");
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
  return p;
}

std::string format_table(const Preflight& p) {
  std::ostringstream os;
  os << "units and stability (SI <-> lattice)\n";
  for (auto& r : p.rows) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-44s %12.6g %s\n", r.label.c_str(), r.value, r.unit.c_str());
    os << b;
  }
  for (auto& w : p.warnings) os << "  warning: " << w << "\n";
  return os.str();
}

}  // namespace je::units
