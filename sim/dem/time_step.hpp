#pragma once
// [SECTION] DEM time-step helpers (docs/references.md §6, §7).
//   omega0 = sqrt(kn/m*), t_c = pi/(omega0 sqrt(1 - zeta^2)) (textbook Kelvin-Voigt contact
//   duration; for zeta >= 1 we return the undamped pi/omega0, the time scale that still
//   matters), explicit stability bound dt < 2/omega0, recommended dt = t_c/50: 50 steps per
//   contact, the upper end of the t_c/20 - t_c/50 guidance. Strong damping needs more: the
//   damping force uses the velocity of symplectic Euler, which lags half a step, so the error
//   on e grows like zeta^n omega0 dt (measured at t_c/50: 0.2 % at zeta = 0.5, 7 % at 0.73).
//   For zeta > 0.5 we take min(t_c/50, 0.005/(zeta^2 omega0)), which keeps e within 1 %
//   (tests/dem; e = 0.1 needs zeta = 1.24, i.e. ~570 steps per contact).
// Table 1 (D_min 2.4 mm, rho_s 2230, kn 1.1e5): m* = 5.04e-3 kg/m, t_c(zeta=0) = 6.7e-4 s,
// dt = 1.35e-5 s -> 2 sub-cycles per LBM step of 2.3e-5 s.
#include "sim/dem/contact_params.hpp"

namespace je::dem {

// m* of two disks of radius r_min and density rho_s (per unit depth): rho_s pi r^2 / 2.
double smallest_pair_mass(double r_min, double density);
double contact_duration(const ContactParams& p, double m_star);
double stability_bound(const ContactParams& p, double m_star);  // 2/omega0
double recommended_dt(const ContactParams& p, double m_star);   // t_c/50
// Feng, Han & Owen 2007: n = floor(dt_lbm/dt_dem_max) + 1, capped at `cap` (the paper uses 2).
// The DEM step is then dt_lbm/n; when the cap bites it exceeds dt_dem_max (the caller decides
// whether that is acceptable: compare with stability_bound). Throws InputError for bad input.
int subcycles(double dt_lbm, double dt_dem_max, int cap);

// The step the product uses (sim/units/preflight.cpp), one rule for preflight and the tests:
//   dt = min(t_c / steps_per_contact, 0.5 dt_crit),
// t_c the contact duration preflight quotes (pi / (omega0 sqrt(1 - zeta_tb^2)) with the
// textbook zeta_tb(e) < 1), dt_crit = 2 (sqrt(1 + zeta^2) - zeta) / omega0 the explicit bound of
// symplectic Euler with the damping force at the old velocity, for the zeta the solver runs
// (the clamped law's, contact_params.hpp: e = 1e-4 is zeta = 50). The bound: eigenvalues of the
// step matrix, trace 2 - h^2 w0^2 - 2 zeta w0 h, determinant 1 - 2 zeta w0 h; |trace| <= 1 + det
// gives it (~1/(zeta omega0) for zeta >> 1). Why the cap: t_c/50 alone is 0.19/omega0 at
// e = 1e-4, ten times above the bound 0.02/omega0 (measured: overlap 0.8 R, the DEM guard;
// tests/dem/test_dem_stability.cpp), and t_c/5 (dt_safety = 5, the smallest a scene may set) is
// above it from e ~ 0.1 down. For e >= 0.003 at 50 steps per contact the cap is not reached.
double damped_stability_bound(const ContactParams& p, double m_star);
double product_dt(double contact_time, const ContactParams& p, double m_star, double steps_per_contact);

// Largest overlap (m) of a head-on impact at normal speed v (m/s) on the Kelvin-Voigt contact of
// effective mass m_eff (a grain's own mass against a wall; m1 m2 / (m1 + m2) for a pair), from
// delta(0) = 0, delta'(0) = v: delta(t) = (v / w) e^(-zeta w0 t) sin(w t), w = w0 sqrt(1 - zeta^2),
// peaks at (v / w0) exp(-zeta / sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta)); for zeta > 1 the
// same with atan -> atanh and sqrt(zeta^2 - 1), (v / w0) / e at zeta = 1. The clamp at F_n >= 0
// acts only after the peak (the damping force is repulsive while the grains approach). Undamped
// (zeta = 0) it is v sqrt(m_eff / kn). Gravity and fluid drag during the approach are not in it.
double peak_impact_overlap(const ContactParams& p, double m_eff, double v);

}  // namespace je::dem
