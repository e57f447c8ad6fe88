#pragma once
// [SECTION] Grid: the index arithmetic of the Lattice<T> contract (sim/lbm/lattice.hpp) plus
// the periodicity of the domain, which the coupling needs to wrap disks across a periodic edge.
// Cell (x, y) has its centre at lattice coordinate (x + 0.5, y + 0.5); SI position p maps to
// the lattice coordinate p / dx. Storage index idx(x, y) includes the one-cell halo.
#include <cmath>
#include <cstddef>

#include "sim/lbm/lattice.hpp"

namespace je::coupling {

struct Grid {
  int nx = 0, ny = 0;
  bool periodic_x = false, periodic_y = false;

  int stride() const { return nx + 2; }
  std::size_t cells_with_halo() const { return std::size_t(nx + 2) * std::size_t(ny + 2); }
  std::size_t idx(int x, int y) const {
    return std::size_t(y + 1) * std::size_t(nx + 2) + std::size_t(x + 1);
  }
  int cell_x(std::size_t i) const { return int(i % std::size_t(nx + 2)) - 1; }
  int cell_y(std::size_t i) const { return int(i / std::size_t(nx + 2)) - 1; }
  // Index offset of the neighbour along c_q (may land in the halo).
  long offset(int q) const { return lbm::kCx[q] + long(lbm::kCy[q]) * stride(); }

  // Maps an unwrapped cell into [0,nx)x[0,ny) along periodic axes; false when it lies outside
  // along a closed axis (halo or beyond: the domain boundary owns it).
  bool wrap(int& x, int& y) const {
    if (periodic_x) x = ((x % nx) + nx) % nx;
    if (periodic_y) y = ((y % ny) + ny) % ny;
    return x >= 0 && x < nx && y >= 0 && y < ny;
  }
  // Minimum-image separation along periodic axes (lattice lengths).
  double image_dx(double d) const {
    return periodic_x ? d - nx * std::round(d / nx) : d;
  }
  double image_dy(double d) const {
    return periodic_y ? d - ny * std::round(d / ny) : d;
  }
};

template <class T>
Grid grid_of(const lbm::Lattice<T>& lat, bool periodic_x = false, bool periodic_y = false) {
  return Grid{lat.nx(), lat.ny(), periodic_x, periodic_y};
}

}  // namespace je::coupling
