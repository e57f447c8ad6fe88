#pragma once
// [SECTION] Lattice<T>: D2Q9 populations in structure-of-arrays layout, two copies (A/B).
//
// CONTRACT (shared by lbm/, coupling/, probe/):
//  * Cells (x, y), x in [0, nx), y in [0, ny), centre at ((x + 0.5) dx, (y + 0.5) dx) in SI;
//    y points up, the top wall is at y = ny (lattice) = Ly (SI). Domain walls sit half-way
//    between the last cell centre and the halo (half-way bounce-back).
//  * Storage has a one-cell halo: x in [-1, nx], y in [-1, ny]; idx(x, y) below.
//  * Streaming is PULL, fused with collision: step reads src (= post-collision populations of
//    the previous step), f_i(x) = src_i(x - c_i), collides, writes dst_i(x); then swap().
//    So between steps, src() holds POST-COLLISION populations f*_i.
//  * Boundaries are link lists applied BEFORE the fused kernel ("pre-stream fill"): for a
//    fluid cell x_f and a direction i with x_f + c_i solid (halo wall, disk, ...), the
//    population that will stream into x_f along -c_i is read by the kernel from
//    src_{opp(i)}(x_f + c_i). A link therefore writes that ghost slot, e.g. half-way
//    bounce-back: src_{opp i}(x_f + c_i) = src_i(x_f) - 6 w_i rho_w (c_i . u_w).
//    Solid slots are ghost storage; their own contents are never physical.
//  * Bytes: 2 * 9 * sizeof(T) per cell plus 1 flag byte.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/lbm/d2q9.hpp"

namespace je::lbm {

// Cell flags. Fluid cells are collided and checked by the guards; Solid cells are inside a
// disk or wall (their populations are ghost storage).
enum CellFlag : std::uint8_t { kFluid = 0, kSolid = 1 };

template <class T>
class Lattice {
 public:
  Lattice() = default;
  Lattice(int nx, int ny);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int stride() const { return nx_ + 2; }             // row length including halo
  std::size_t cells_with_halo() const { return std::size_t(nx_ + 2) * (ny_ + 2); }
  std::size_t idx(int x, int y) const { return std::size_t(y + 1) * (nx_ + 2) + (x + 1); }

  T* src(int q) { return src_[q]; }                  // post-collision populations, read next
  T* dst(int q) { return dst_[q]; }
  const T* src(int q) const { return src_[q]; }
  void swap();

  std::uint8_t* flags() { return flags_.data(); }
  const std::uint8_t* flags() const { return flags_.data(); }

  std::size_t bytes_allocated() const;

 private:
  int nx_ = 0, ny_ = 0;
  std::vector<T> storage_;             // both copies of all 9 arrays, staggered (see .cpp)
  T* src_[kQ] = {};
  T* dst_[kQ] = {};
  std::vector<std::uint8_t> flags_;
};

extern template class Lattice<float>;
extern template class Lattice<double>;

}  // namespace je::lbm
