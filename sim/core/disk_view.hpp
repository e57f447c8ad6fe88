#pragma once
// DiskView: the read-only view of a set of disks that the coupling and the renderer see.
// SI units, 2D per unit depth. Storage is owned by dem::Disks (moving grains) or by the
// obstacle list (fixed disks); a view never owns.
#include <cstddef>

namespace je {

struct DiskView {
  std::size_t n = 0;
  const double* x = nullptr;      // centre x (m)
  const double* y = nullptr;      // centre y (m)
  const double* vx = nullptr;     // velocity (m/s); nullptr for fixed disks
  const double* vy = nullptr;
  const double* omega = nullptr;  // angular velocity (rad/s, counter-clockwise); nullptr if fixed
  const double* r = nullptr;      // contact radius R (m); the lattice sees R * hydraulic factor
};

// Where the coupling writes hydrodynamic loads, one entry per disk, SI per unit depth.
struct DiskLoads {
  std::size_t n = 0;
  double* fx = nullptr;  // N/m
  double* fy = nullptr;  // N/m
  double* tz = nullptr;  // N (torque per unit depth, N*m/m)
};

}  // namespace je
