#pragma once
// [SECTION] Gravity and buoyancy on grains, without double counting.
//
// Convention of the product: the FLUID CARRIES NO GRAVITY. The hydrostatic background is not
// simulated; lattice pressure is relative to it. So the momentum exchange returns only the
// dynamic part of the hydrodynamic force, and each grain gets, explicitly,
//   F_body = m g - rho_f V g = (rho_s - rho_f) pi R^2 g     (per unit depth, N/m)
// with the CONTACT radius R (the buoyancy is that of the real grain volume; the hydraulic
// radius 0.8 R is a permeability device of the 2D lattice, not a volume). Never add gravity to
// the LBM body force as well, or the weight of the fluid would be counted twice.
#include <span>

#include "sim/core/core.hpp"

namespace je::coupling {

inline constexpr double kPi = 3.14159265358979323846;

// Net gravity + buoyancy on one grain of radius R (m), SI per unit depth.
inline Vec2 gravity_buoyancy(double radius_m, double rho_s, double rho_f, Vec2 g) {
  return g * ((rho_s - rho_f) * kPi * radius_m * radius_m);
}

// Adds gravity_buoyancy to every grain's external load (e.g. dem::Disks fx_ext/fy_ext).
inline void add_gravity_buoyancy(std::span<const double> radius_m, double rho_s, double rho_f,
                                 Vec2 g, std::span<double> fx, std::span<double> fy) {
  for (std::size_t i = 0; i < radius_m.size(); ++i) {
    const Vec2 f = gravity_buoyancy(radius_m[i], rho_s, rho_f, g);
    fx[i] += f.x;
    fy[i] += f.y;
  }
}

}  // namespace je::coupling
