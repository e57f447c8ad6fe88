#pragma once
// [SECTION] Guard: cheap health scan of the fluid (call every few hundred steps).
// Scans fluid cells of src for non-finite populations and the largest local Mach number
// |u|/c_s (c_s = 1/sqrt(3); u from the post-collision moments, the half-force correction is
// ignored: O(F/rho), negligible for a guard). Cost: one read of 9 arrays, like one LB step
// without writes. Deterministic: per-row results reduced in row order.
#include <string>

#include "sim/lbm/lattice.hpp"

namespace je::lbm {

struct GuardReport {
  bool ok = true;           // all finite and max Mach below the limit
  bool finite = true;       // false: a NaN/Inf population was found (x, y is the first one)
  int x = -1, y = -1;       // worst cell (first non-finite, else largest Mach)
  double max_mach = 0;      // largest |u|/c_s over fluid cells
  double rho_min = 0, rho_max = 0;
  std::string diagnosis() const;  // what / where / likely cause / fix, for InstabilityError
};

// The local Mach number at which a run is stopped. LBM compressibility error grows as Ma^2 and
// the schemes blow up near Ma 0.4-0.5; preflight (units/preflight.hpp kMaxMach = 0.25) accepts
// prescribed speeds only up to 0.25, so an accepted flow may be locally 1.4 times faster than
// what it prescribes before this guard stops it.
inline constexpr double kGuardMachLimit = 0.35;

template <class T>
GuardReport check(const Lattice<T>& lat, double mach_limit = kGuardMachLimit);

}  // namespace je::lbm
