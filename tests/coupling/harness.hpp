#pragma once
// Test-only helpers for the coupling tests: fluid momentum, Faxen formula, a tiny rigid-disk
// integrator. The LBM kernels and domain boundaries are the real ones from sim/lbm.
#include <cmath>

#include "sim/lbm/boundary.hpp"
#include "sim/lbm/collision.hpp"
#include "sim/lbm/fields.hpp"

namespace je::coupling::test {

// Fluid momentum (lattice units) over fluid cells of src (post-collision; the kernel without
// body force conserves it through collision).
template <class T>
inline void fluid_momentum(const lbm::Lattice<T>& lat, double& px, double& py) {
  px = py = 0;
  for (int y = 0; y < lat.ny(); ++y)
    for (int x = 0; x < lat.nx(); ++x) {
      const std::size_t c = lat.idx(x, y);
      if (lat.flags()[c] != lbm::kFluid) continue;
      for (int i = 0; i < lbm::kQ; ++i) {
        px += lbm::kCx[i] * double(lat.src(i)[c]);
        py += lbm::kCy[i] * double(lat.src(i)[c]);
      }
    }
}

// Faxen 1946 / Happel & Brenner: drag on a disk of radius a on the centreline between two
// walls at distance L each, F/(mu U) (docs/references.md §4).
inline double faxen_drag_coefficient(double a_over_l) {
  const double k = a_over_l, k2 = k * k;
  return 4 * 3.14159265358979323846 /
         (std::log(1 / k) - 0.9157 + 1.7244 * k2 - 1.7302 * k2 * k2 + 2.4056 * k2 * k2 * k2 -
          4.5913 * k2 * k2 * k2 * k2);
}

}  // namespace je::coupling::test
