#include "sim/coupling/static_fill.hpp"

#include <algorithm>
#include <array>
#include <numeric>

#include "sim/core/core.hpp"

namespace je::coupling {

using lbm::kCx;
using lbm::kCy;
using lbm::kOpp;
using lbm::kQ;
using lbm::kW;

template <class T>
StaticFill<T>::StaticFill(const LinkSet& ls, const BodyMotion& m, WallScheme scheme)
    : n_bodies_(ls.n_bodies()), nx_(ls.grid.nx), ny_(ls.grid.ny) {
  ensure(m.size() == ls.n_bodies(), "static fill: BodyMotion size differs from LinkSet bodies");
  for (std::size_t b = 0; b < m.size(); ++b)
    ensure(m.ux[b] == 0 && m.uy[b] == 0 && m.omega[b] == 0, "static fill: bodies must be at rest");
  for (int q = 0; q < kQ; ++q) off_[q] = ls.grid.offset(q);
  const std::uint32_t stride = std::uint32_t(ls.grid.stride());
  auto kind_of = [&](const Link& l) -> int {
    if (scheme == WallScheme::Simple) return 0;
    if (l.delta < 0.5f) return l.second_fluid ? 2 : 0;
    return 1;
  };
  // order: by q, then kind, then cell (stable, so equal keys keep link order)
  std::vector<std::uint32_t> order(ls.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) {
    const Link &a = ls.links[i], &b = ls.links[j];
    const int ka = kind_of(a), kb = kind_of(b);
    if (a.q != b.q) return a.q < b.q;
    if (ka != kb) return ka < kb;
    return a.cell < b.cell;
  });
  const std::size_t n = order.size();
  cell_.resize(n);
  a_.resize(n);
  b_.resize(n);
  body_.resize(n);
  rx_.resize(n);
  ry_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Link& l = ls.links[order[k]];
    const int kind = kind_of(l);
    const double d = l.delta;
    double a = 1, b = 0;
    if (kind == 2) {
      a = 2.0 * d;
      b = 1.0 - 2.0 * d;
    } else if (kind == 1) {
      a = 1.0 / (2.0 * d);
      b = (2.0 * d - 1.0) / (2.0 * d);
    }
    cell_[k] = l.cell;
    a_[k] = T(a);
    b_[k] = T(b);
    body_[k] = l.body;
    const std::uint32_t row = l.cell / stride;
    rx_[k] = ls.grid.image_dx(double(l.cell - row * stride) - 0.5 + d * kCx[l.q] - m.x[l.body]);
    ry_[k] = ls.grid.image_dy(double(row) - 0.5 + d * kCy[l.q] - m.y[l.body]);
    if (groups_.empty() || groups_.back().q != l.q || groups_.back().kind != kind)
      groups_.push_back({l.q, std::uint8_t(kind), std::uint32_t(k), std::uint32_t(k)});
    groups_.back().end = std::uint32_t(k + 1);
  }
}

template <class T>
void StaticFill<T>::fill(lbm::Lattice<T>& lat) const {
  ensure(lat.nx() == nx_ && lat.ny() == ny_, "static fill: lattice differs from the link set's grid");
  const std::uint32_t* cell = cell_.data();
  const T* A = a_.data();
  const T* B = b_.data();
  const bool par = cell_.size() > 16384;
#pragma omp parallel if (par)
  for (const Group& g : groups_) {
    const int q = g.q;
    const long o = off_[q];
    const T* fq = lat.src(q);
    T* dst = lat.src(kOpp[q]) + o;  // ghost slot f_qbar(x_f + c_q)
    const long gb = long(g.begin), ge = long(g.end);
    if (g.kind == 0) {
#pragma omp for schedule(static) nowait
      for (long k = gb; k < ge; ++k) dst[cell[k]] = fq[cell[k]];
    } else if (g.kind == 1) {
      const T* fo = lat.src(kOpp[q]);
#pragma omp for schedule(static) nowait
      for (long k = gb; k < ge; ++k) dst[cell[k]] = A[k] * fq[cell[k]] + B[k] * fo[cell[k]];
    } else {
      const T* f2 = fq - o;  // f*_q(x_f - c_q)
#pragma omp for schedule(static) nowait
      for (long k = gb; k < ge; ++k) dst[cell[k]] = A[k] * fq[cell[k]] + B[k] * f2[cell[k]];
    }
  }
}

template <class T>
void StaticFill<T>::forces(const lbm::Lattice<T>& lat, BodyForces& out) const {
  ensure(lat.nx() == nx_ && lat.ny() == ny_, "static fill: lattice differs from the link set's grid");
  out.resize(n_bodies_);
  for (const Group& g : groups_) {
    const int q = g.q;
    const long o = off_[q];
    const T* fq = lat.src(q);
    const T* fo = lat.src(kOpp[q]);
    const double ex = kCx[q], ey = kCy[q], w2 = 2.0 * kW[q];
    for (std::uint32_t k = g.begin; k < g.end; ++k) {
      const std::uint32_t c = cell_[k];
      const T fi = fq[c];
      T gv = fi;
      if (g.kind == 1) gv = a_[k] * fi + b_[k] * fo[c];
      if (g.kind == 2) gv = a_[k] * fi + b_[k] * fq[c - o];
      // Wen 2014 with u_w = 0, less the reference-pressure share (wall_fill.hpp)
      const double fsum = double(fi) + double(gv) - w2;
      const double dfx = ex * fsum, dfy = ey * fsum;
      const std::uint32_t b = body_[k];
      out.fx[b] += dfx;
      out.fy[b] += dfy;
      out.tz[b] += rx_[k] * dfy - ry_[k] * dfx;
    }
  }
}

template <class T>
std::size_t StaticFill<T>::bytes_allocated() const {
  return groups_.capacity() * sizeof(Group) + cell_.capacity() * sizeof(std::uint32_t) +
         (a_.capacity() + b_.capacity()) * sizeof(T) + body_.capacity() * sizeof(std::uint32_t) +
         (rx_.capacity() + ry_.capacity()) * sizeof(double);
}

template class StaticFill<float>;
template class StaticFill<double>;

}  // namespace je::coupling
