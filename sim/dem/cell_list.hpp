#pragma once
// [SECTION] CellList: O(N) broad phase for disks (uniform grid, counting sort).
// Cell size >= 2 R_max + skin, so every pair closer than R_i + R_j + skin lies in the same or
// an adjacent cell. A half stencil (own cell after the disk, then E, NW, N, NE) finds each
// pair exactly once. Counting sort is stable, so inside a cell disks keep index order.
// DETERMINISM: cells are split into contiguous ranges, one per thread, and the per-thread
// pair lists are concatenated in thread order: the pair list is the serial one, bit for bit,
// for any thread count.
// Cost: O(N + cells) memory (8 B/disk + 4 B/cell + 8 B/pair), ~5 cells x ~1.5 disks checked
// per disk. The grid spans the disks' bounding box; if a stray disk would make it larger than
// 4 cells per disk the cell size grows instead (correct, only slower).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace je::dem {

struct Pair {
  std::uint32_t i, j;
};

class CellList {
 public:
  // All pairs (i, j) with |x_i - x_j| < r_i + r_j + skin, each once, in a deterministic order.
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> r,
             double skin);
  std::span<const Pair> pairs() const { return pairs_; }
  std::size_t bytes_allocated() const;

  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp); per_thread_ is scratch
    a(cell_of_, cell_start_, sorted_, pairs_);
  }

 private:
  std::vector<std::uint32_t> cell_of_, cell_start_, sorted_;
  std::vector<std::vector<Pair>> per_thread_;
  std::vector<Pair> pairs_;
};

// O(N^2) reference for tests: same criterion, pairs with i < j, lexicographic order.
std::vector<Pair> brute_force_pairs(std::span<const double> x, std::span<const double> y,
                                    std::span<const double> r, double skin);

}  // namespace je::dem
