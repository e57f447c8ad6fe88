#pragma once
// [SECTION] Units table and preflight: SI scene -> lattice parameters, stability checks.
// Decides once, before anything is allocated or written, whether a run can be stable and
// meaningful. Refusals are InputError (exit 2) naming the parameter to change and to what.
//
// Conversion (sim/core/scale.hpp): dt = dx / lattice_speed, nu_lu = nu dt / dx^2,
// tau = 3 nu_lu + 1/2, u_lu = u dt/dx, Ma = u_lu / c_s with c_s = 1/sqrt(3).
// DEM (2D per unit depth, m = rho_s pi R^2): Kelvin-Voigt contact duration
// t_c = pi / (omega0 sqrt(1 - zeta^2)), omega0 = sqrt(kn/m*), for the lightest pair
// (m* = m_min/2); DEM step dt_dem = t_c / dt_safety (default 50 steps per contact);
// sub-cycles n = floor(dt_lbm / dt_dem) + 1 (Feng, Han & Owen 2007), capped by
// coupling.max_subcycles. Table 1 of the paper gives tau = 0.565 and n = 2.
#include <string>
#include <vector>

#include "sim/core/scale.hpp"
#include "sim/scene/spec.hpp"

namespace je::units {

struct Row {
  std::string key;    // machine name (summary.json)
  std::string label;  // human label
  double value;
  std::string unit;
};

struct Preflight {
  LatticeScale scale;
  int nx = 0, ny = 0;
  double tau = 0, nu_lu = 0;
  double s_e = 0, s_eps = 0, s_q = 0, s_nu = 0;  // MRT rates (if MRT)
  double u_max = 0, u_max_lu = 0, mach = 0;      // fastest inlet over the run
  double re_jet = 0, re_grid = 0;                // U b / nu; u_lu / nu_lu
  double cells_per_diameter = 0, cells_per_hydraulic_diameter = 0;
  double dem_contact_time = 0, dem_stability_dt = 0, dem_dt = 0;
  int subcycles = 0;
  double lbm_steps = 0, dem_steps = 0;
  std::vector<Row> rows;
  std::vector<std::string> warnings;
};

struct GrainRange {  // radii actually present (from the bed file when it is loaded)
  double rmin = 0, rmax = 0, rmean = 0;
};

// Largest grid Reynolds number u_lu/nu_lu each collision model is allowed (refused above).
// BGK's shear and ghost modes are damped only by (tau - 1/2); MRT/TRT damp the non-hydrodynamic
// modes with their own rates and tolerate an under-resolved shear layer far longer
// (Lallemand & Luo 2000 §IV; Dellar 2001). Values from our own runs, see README "Stability".
double max_grid_reynolds(scene::Collision c);

GrainRange grain_range(const scene::SceneSpec& s);

// Throws InputError for what cannot be stable or meaningful; fills warnings otherwise.
Preflight preflight(const scene::SceneSpec& s, GrainRange radii);
inline Preflight preflight(const scene::SceneSpec& s) { return preflight(s, grain_range(s)); }

std::string format_table(const Preflight& p);

}  // namespace je::units
