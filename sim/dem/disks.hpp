#pragma once
// [SECTION] Disks: the moving grains, structure of arrays, SI, per unit depth (2D).
// Mass per unit depth m = rho_s pi R^2 (kg/m), disk inertia I = m R^2 / 2 (kg m^2 / m).
// Fixed obstacles are NOT stored here (they live only in the fluid); walls are in Walls.
// Memory: 12 doubles + 1 int32 per disk = 100 B/disk (bytes_allocated() reports capacity).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/disk_view.hpp"

namespace je::dem {

class Disks {
 public:
  // Appends a disk at rest; returns its index (stable: the store never reorders).
  // Throws InputError for r <= 0 or density <= 0. density_kg_m3 is the grain density rho_s.
  std::size_t add(double x, double y, double r, double density_kg_m3, std::int32_t material = 0);
  void reserve(std::size_t n);
  void clear();
  // Drops the disks whose flag is true, keeping the relative order of the others.
  void remove_if(const std::vector<bool>& drop);

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  double mass(std::size_t i) const { return inv_mass[i] > 0 ? 1.0 / inv_mass[i] : 0.0; }

  // Read-only view for the coupling and the renderer (pointers valid until the next resize).
  DiskView view() const;
  // Where the coupling writes hydrodynamic loads (N/m, N m/m), held over the DEM sub-steps.
  DiskLoads loads();
  void clear_loads();

  std::size_t bytes_allocated() const;

  // Public SoA: kernels take these arrays (or views of them) directly.
  std::vector<double> x, y;            // centre (m)
  std::vector<double> vx, vy;          // velocity (m/s)
  std::vector<double> theta, omega;    // rotation (rad), angular velocity (rad/s, CCW)
  std::vector<double> r;               // contact radius R (m)
  std::vector<double> inv_mass;        // 1/m (m/kg); 0 = immovable
  std::vector<double> inv_inertia;     // 1/I; 0 = rotation locked
  std::vector<std::int32_t> material;  // material id (index into the solver's material table)
  std::vector<double> fx_ext, fy_ext, tz_ext;  // external (hydrodynamic) loads, set by coupling
};

}  // namespace je::dem
