#pragma once
// [SECTION] Shields-number helpers: Soulsby & Whitehouse 1997 critical Shields curve
// (docs/references.md §8; https://cirpwiki.info/wiki/CMS-Flow:Incipient_Motion):
//   D* = d [(s - 1) g / nu^2]^{1/3},  s = rho_s / rho
//   theta_cr = 0.3 / (1 + 1.2 D*) + 0.055 [1 - exp(-0.02 D*)]
//   tau_cr = theta_cr (rho_s - rho) g d,   u*_c = sqrt(tau_cr / rho)
// A 3D, turbulent, natural-sediment fit: for 2D laminar DEM-LBM use it as an order of
// magnitude (docs/references.md §8). theta = tau / ((rho_s - rho) g d) puts a measured bed shear
// on the same scale. Header-only, constexpr-free (cbrt/exp), a few flops.
#include <cmath>

#include "sim/core/core.hpp"

namespace je::probe {

inline constexpr double kGravity = 9.81;  // m/s^2, as in the docs/references.md §8 table

inline double dimensionless_grain_size(double d, double rho_s, double rho, double nu,
                                       double g = kGravity) {
  if (!(d > 0 && rho > 0 && rho_s > rho && nu > 0 && g > 0))
    throw InputError("probe", "shields", "need d, nu, g > 0 and rho_s > rho > 0");
  return d * std::cbrt((rho_s / rho - 1.0) * g / (nu * nu));
}

inline double critical_shields_soulsby(double d_star) {
  return 0.3 / (1.0 + 1.2 * d_star) + 0.055 * (1.0 - std::exp(-0.02 * d_star));
}

inline double shields_number(double tau, double d, double rho_s, double rho,
                             double g = kGravity) {
  return tau / ((rho_s - rho) * g * d);
}

inline double critical_shear_stress(double d, double rho_s, double rho, double nu,
                                    double g = kGravity) {
  const double theta = critical_shields_soulsby(dimensionless_grain_size(d, rho_s, rho, nu, g));
  return theta * (rho_s - rho) * g * d;
}

inline double critical_shear_velocity(double d, double rho_s, double rho, double nu,
                                      double g = kGravity) {
  return std::sqrt(critical_shear_stress(d, rho_s, rho, nu, g) / rho);
}

}  // namespace je::probe
