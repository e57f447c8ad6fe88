#include "sim/dem/cell_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace je::dem {

void CellList::build(std::span<const double> x, std::span<const double> y,
                     std::span<const double> r, double skin) {
  const std::size_t n = x.size();
  pairs_.clear();
  if (n < 2) return;
  double x0 = x[0], x1 = x[0], y0 = y[0], y1 = y[0], rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x0 = std::min(x0, x[i]);
    x1 = std::max(x1, x[i]);
    y0 = std::min(y0, y[i]);
    y1 = std::max(y1, y[i]);
    rmax = std::max(rmax, r[i]);
  }
  double h = 2.0 * rmax + skin;
  auto dims = [&](double hh, long& nx, long& ny) {
    nx = static_cast<long>((x1 - x0) / hh) + 1;
    ny = static_cast<long>((y1 - y0) / hh) + 1;
  };
  long nx, ny;
  dims(h, nx, ny);
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  while (static_cast<double>(nx) * static_cast<double>(ny) > max_cells) {
    h *= 1.5;
    dims(h, nx, ny);
  }
  const std::size_t ncell = static_cast<std::size_t>(nx * ny);
  const double inv_h = 1.0 / h;

  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(nx - 1, static_cast<long>((x[i] - x0) * inv_h));
    const long cy = std::min(ny - 1, static_cast<long>((y[i] - y0) * inv_h));
    cell_of_[i] = static_cast<std::uint32_t>(cy * nx + cx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  const int nth = n > 1024 ? omp_get_max_threads() : 1;  // a region costs more than small n
  if (per_thread_.size() < static_cast<std::size_t>(nth)) per_thread_.resize(nth);
#pragma omp parallel num_threads(nth)
  {
    const int tid = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    auto& out = per_thread_[tid];
    out.clear();
    const long c_begin = static_cast<long>(ncell) * tid / nt;
    const long c_end = static_cast<long>(ncell) * (tid + 1) / nt;
    auto test = [&](std::uint32_t a, std::uint32_t b) {
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      const double reach = r[a] + r[b] + skin;
      if (dx * dx + dy * dy < reach * reach) out.push_back(Pair{a, b});
    };
    for (long c = c_begin; c < c_end; ++c) {
      const long cx = c % nx, cy = c / nx;
      const std::uint32_t s0 = cell_start_[c], s1 = cell_start_[c + 1];
      for (std::uint32_t ka = s0; ka < s1; ++ka) {
        const std::uint32_t a = sorted_[ka];
        for (std::uint32_t kb = ka + 1; kb < s1; ++kb) test(a, sorted_[kb]);
        // Half stencil: E, NW, N, NE.
        static constexpr int kOff[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        for (const auto& o : kOff) {
          const long qx = cx + o[0], qy = cy + o[1];
          if (qx < 0 || qx >= nx || qy >= ny) continue;
          const long q = qy * nx + qx;
          for (std::uint32_t kb = cell_start_[q]; kb < cell_start_[q + 1]; ++kb) test(a, sorted_[kb]);
        }
      }
    }
  }
  std::size_t total = 0;
  for (int t = 0; t < nth; ++t) total += per_thread_[t].size();
  pairs_.reserve(total);
  for (int t = 0; t < nth; ++t) pairs_.insert(pairs_.end(), per_thread_[t].begin(), per_thread_[t].end());
}

std::size_t CellList::bytes_allocated() const {
  std::size_t b = (cell_of_.capacity() + cell_start_.capacity() + sorted_.capacity()) * 4 +
                  pairs_.capacity() * sizeof(Pair);
  for (const auto& v : per_thread_) b += v.capacity() * sizeof(Pair);
  return b;
}

std::vector<Pair> brute_force_pairs(std::span<const double> x, std::span<const double> y,
                                    std::span<const double> r, double skin) {
  std::vector<Pair> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], reach = r[i] + r[j] + skin;
      if (dx * dx + dy * dy < reach * reach)
        out.push_back(Pair{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    }
  return out;
}

}  // namespace je::dem
