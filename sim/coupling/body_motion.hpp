#pragma once
// [SECTION] BodyMotion (rigid-body kinematics seen by the links) and BodyForces (what the
// momentum exchange returns), both in LATTICE units: positions in lattice lengths (cell (i,j)
// centre at (i + 0.5, j + 0.5)), velocities dx/dt, angular velocity 1/dt, hydraulic radius
// r_h = R * hydraulic_factor in lattice lengths (paper Table 1: 0.8; DEM contacts keep R).
// SI in and out through LatticeScale (sim/core/scale.hpp) only.
// Cost: 6 doubles per body (48 B) for the motion, 3 doubles (24 B) for the forces.
#include <cstddef>
#include <vector>

#include "sim/core/disk_view.hpp"
#include "sim/core/scale.hpp"

namespace je::coupling {

struct BodyMotion {
  std::vector<double> x, y, ux, uy, omega, r;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // From SI disks: positions/velocities converted, r = R * hydraulic_factor. Fixed disks
  // (vx == nullptr) get zero velocity.
  void assign(const DiskView& disks, const LatticeScale& s, double hydraulic_factor);
  std::size_t bytes_allocated() const;
};

struct BodyForces {
  std::vector<double> fx, fy, tz;  // lattice units: F_lu, torque T_lu (per unit depth)

  std::size_t size() const { return fx.size(); }
  void resize(std::size_t n);  // and zero
  void zero();
  // SI per unit depth into DiskLoads (overwrites): N/m and N*m/m via LatticeScale.
  void write_si(DiskLoads loads, const LatticeScale& s) const;
  std::size_t bytes_allocated() const;
};

}  // namespace je::coupling
