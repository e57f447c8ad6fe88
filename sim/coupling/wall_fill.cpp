#include "sim/coupling/wall_fill.hpp"

#include <algorithm>
#include <utility>

#include "sim/core/core.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace je::coupling {

using lbm::kCx;
using lbm::kCy;
using lbm::kOpp;
using lbm::kW;

namespace {

// Bounced value of one link; Scheme is a compile-time choice, so each fill is its own loop.
enum class Kind { Bouzidi, Simple };

template <Kind K, class T>
inline double bounce(T* const* src, const Link& l, long off, double cu) {
  const int q = l.q;
  const double fi = src[q][l.cell];
  if constexpr (K == Kind::Simple) {
    return fi - 6.0 * kW[q] * cu;
  } else {
    const double d = l.delta;
    if (d < 0.5) {
      if (!l.second_fluid) return fi - 6.0 * kW[q] * cu;
      return 2.0 * d * fi + (1.0 - 2.0 * d) * double(src[q][l.cell - off]) - 6.0 * kW[q] * cu;
    }
    return fi / (2.0 * d) + (2.0 * d - 1.0) / (2.0 * d) * double(src[kOpp[q]][l.cell]) -
           3.0 / d * kW[q] * cu;
  }
}

// Wen et al. 2014 momentum exchange of one body, summed link by link:
// dF = (c_i - u_w) f*_i - (c_ibar - u_w) f_ibar, less the reference-pressure part 2 w_i rho0 c_i
// (zero summed over a closed surface; see wall_fill.hpp). With local_ref, rho0 becomes the body's
// own mean wall density: sum (f*_i + f_ibar), sum 2 w_i, sum 2 w_i c_i and its moment are kept.
// One definition for the general fill and the compiled grain fill (same operations, same bits).
struct WenExchange {
  double fx = 0, fy = 0, tz = 0;
  double sum_f = 0, sum_w = 0, cwx = 0, cwy = 0, cwt = 0;
  void add(int q, double fi, double fb, double rx, double ry, double uwx, double uwy, bool local_ref) {
    const double ex = kCx[q], ey = kCy[q];
    const double w2 = 2.0 * kW[q];
    const double fsum = fi + fb - w2;
    const double dfx = ex * fsum - uwx * (fi - fb);
    const double dfy = ey * fsum - uwy * (fi - fb);
    fx += dfx;
    fy += dfy;
    tz += rx * dfy - ry * dfx;
    if (local_ref) {
      sum_f += fsum;
      sum_w += w2;
      cwx += w2 * ex;
      cwy += w2 * ey;
      cwt += w2 * (rx * ey - ry * ex);
    }
  }
  void store(BodyForces& out, long b, bool local_ref) {
    if (local_ref && sum_w > 0) {  // reference rho0 -> the body's mean wall density
      const double drho = sum_f / sum_w;
      fx -= drho * cwx;
      fy -= drho * cwy;
      tz -= drho * cwt;
    }
    out.fx[b] = fx;
    out.fy[b] = fy;
    out.tz[b] = tz;
  }
};

template <Kind K, class T>
void fill(lbm::Lattice<T>& lat, const LinkSet& ls, const BodyMotion& m, BodyForces& out) {
  const Grid& g = ls.grid;
  ensure(g.nx == lat.nx() && g.ny == lat.ny(), "wall fill: LinkSet grid differs from lattice");
  ensure(m.size() == ls.n_bodies(), "wall fill: BodyMotion size differs from LinkSet bodies");
  if (out.size() != ls.n_bodies()) out.resize(ls.n_bodies());
  T* src[lbm::kQ];
  for (int q = 0; q < lbm::kQ; ++q) src[q] = lat.src(q);
  long off[lbm::kQ];
  for (int q = 0; q < lbm::kQ; ++q) off[q] = g.offset(q);
  const long nb = long(ls.n_bodies());
  const bool local_ref = ls.local_reference;
  const std::uint32_t stride = std::uint32_t(g.stride());
#pragma omp parallel for schedule(dynamic, 8) if (ls.size() > 4096)
  for (long b = 0; b < nb; ++b) {
    const double X = m.x[b], Y = m.y[b], U = m.ux[b], V = m.uy[b], W = m.omega[b];
    WenExchange ex_b;
    for (std::uint32_t k = ls.body_begin[b]; k < ls.body_begin[b + 1]; ++k) {
      const Link& l = ls.links[k];
      const int q = l.q;
      const double ex = kCx[q], ey = kCy[q];
      const std::uint32_t row = l.cell / stride;  // one division: cell_y + 1
      const double rx = g.image_dx(double(l.cell - row * stride) - 0.5 + l.delta * ex - X);
      const double ry = g.image_dy(double(row) - 0.5 + l.delta * ey - Y);
      const double uwx = U - W * ry, uwy = V + W * rx;
      const double cu = ex * uwx + ey * uwy;
      const double fi = src[q][l.cell];
      const T val = T(bounce<K>(src, l, off[q], cu));
      src[kOpp[q]][l.cell + off[q]] = val;
      ex_b.add(q, fi, double(val), rx, ry, uwx, uwy, local_ref);
    }
    ex_b.store(out, b, local_ref);
  }
}

// Thread t of nt: the grains [b0, b1) whose links start at or after t/nt of n_links and before
// (t+1)/nt of them; consecutive threads' ranges meet, the last one ends at the last grain. O(grains).
std::pair<long, long> grain_range(const std::vector<std::vector<GrainLink>>& gl, std::size_t n_links, int t, int nt) {
  const long nb = long(gl.size());
  const std::size_t lo = n_links * std::size_t(t) / std::size_t(nt), hi = n_links * std::size_t(t + 1) / std::size_t(nt);
  long b0 = nb, b1 = nb;
  std::size_t acc = 0;
  for (long b = 0; b < nb; ++b) {
    if (acc >= lo && b0 == nb) b0 = b;
    if (acc >= hi) {
      b1 = b;
      break;
    }
    acc += gl[std::size_t(b)].size();
  }
  if (t + 1 == nt) b1 = nb;
  return {std::min(b0, b1), b1};
}

// Prefetch distance in grains (wall_fill.hpp: 1, 2 and 4 measured alike, 27 -> 10.5 ns/link).
constexpr long kAhead = 2;
// Over compiled grain links (wall_fill.hpp, pick_grain_fill). Kind::Simple ignores the kind.
template <Kind K, class T>
void fill_grains(lbm::Lattice<T>& lat, const Grid& g, const std::vector<std::vector<GrainLink>>& gl,
                 std::size_t n_links, const BodyMotion& m, BodyForces& out) {
  ensure(g.nx == lat.nx() && g.ny == lat.ny(), "grain fill: grid differs from lattice");
  ensure(m.size() == gl.size(), "grain fill: BodyMotion size differs from the grain count");
  if (out.size() != gl.size()) out.resize(gl.size());
  T* src[lbm::kQ];
  for (int q = 0; q < lbm::kQ; ++q) src[q] = lat.src(q);
  long off[lbm::kQ];
  for (int q = 0; q < lbm::kQ; ++q) off[q] = g.offset(q);
  // Threads: one contiguous range of grains each, cut at equal link counts (grain_range). Measured
  // against schedule(dynamic, 16) (the release before) on the paper bed, 2 threads, `bench --only
  // coupled`, alternated twice: 1.21 / 1.24 vs 1.71 / 1.53 ms a step; round-robin single grains
  // (static, 1) 1.38-1.40. Hypothesis, not separated: dynamic hands out 156 chunks a step through
  // a shared counter, and neighbouring chunks on the two threads write ghost slots in the same
  // lines; contiguous ranges meet at one seam. Each grain is still summed by one thread in link
  // order, so the forces are the same bits for any thread count.
#pragma omp parallel if (n_links > 4096)
  {
#if defined(_OPENMP)
    const auto [b0, b1] = grain_range(gl, n_links, omp_get_thread_num(), omp_get_num_threads());
#else
    const long b0 = 0, b1 = long(gl.size());
#endif
    for (long b = b0; b < b1; ++b) {
      const double X = m.x[b], Y = m.y[b], U = m.ux[b], V = m.uy[b], W = m.omega[b];
      WenExchange ex_b;  // moving grains: always the local reference density (link.hpp)
      const GrainLink* L = gl[b].data();
      const std::size_t n = gl[b].size();
      if (b + kAhead < b1) {  // prefetch (see above)
        for (const GrainLink& l : gl[b + kAhead]) {
          __builtin_prefetch(src[l.q] + l.cell, 0);
          __builtin_prefetch(src[l.q2] + l.cell2, 0);
          __builtin_prefetch(src[kOpp[l.q]] + l.cell + off[l.q], 1);
        }
      }
      for (std::size_t k = 0; k < n; ++k) {
        const GrainLink& l = L[k];
        const int q = l.q;
        const double ex = kCx[q], ey = kCy[q], w6 = 6.0 * kW[q];
        const double d = l.delta;
        const double rx = g.image_dx(double(l.x) + 0.5 + d * ex - X);
        const double ry = g.image_dy(double(l.y) + 0.5 + d * ey - Y);
        const double uwx = U - W * ry, uwy = V + W * rx;
        const double cu = ex * uwx + ey * uwy;
        const double fi = src[q][l.cell];
        double val;
        if constexpr (K == Kind::Simple) {
          val = fi - w6 * cu;
        } else {
          // Bouzidi 2001 (Eqs. 5a/5b) as bounce() above: g = a f*_q + b f2 - c (c_q.u_w)
          const double f2 = src[l.q2][l.cell2];
          const double d2 = 2.0 * d, inv = 1.0 / d2;
          const bool k1 = l.kind == 1, k2 = l.kind == 2;
          const double a = k1 ? inv : (k2 ? d2 : 1.0);
          const double bb = k1 ? (d2 - 1.0) * inv : (k2 ? 1.0 - d2 : 0.0);
          const double c = k1 ? w6 * inv : w6;
          val = a * fi + bb * f2 - c * cu;
        }
        const T tv = T(val);
        src[kOpp[q]][l.cell + off[q]] = tv;
        ex_b.add(q, fi, double(tv), rx, ry, uwx, uwy, true);
      }
      ex_b.store(out, b, true);
    }
  }
}

}  // namespace

template <class T>
GrainFillFn<T> pick_grain_fill(WallScheme s) {
  return s == WallScheme::Bouzidi ? &fill_grains<Kind::Bouzidi, T> : &fill_grains<Kind::Simple, T>;
}

template <class T>
void fill_bouzidi(lbm::Lattice<T>& lat, const LinkSet& ls, const BodyMotion& m, BodyForces& out) {
  fill<Kind::Bouzidi>(lat, ls, m, out);
}

template <class T>
void fill_simple(lbm::Lattice<T>& lat, const LinkSet& ls, const BodyMotion& m, BodyForces& out) {
  fill<Kind::Simple>(lat, ls, m, out);
}

template <class T>
WallFillFn<T> pick_wall_fill(WallScheme s) {
  return s == WallScheme::Bouzidi ? &fill_bouzidi<T> : &fill_simple<T>;
}

template void fill_bouzidi<float>(lbm::Lattice<float>&, const LinkSet&, const BodyMotion&, BodyForces&);
template void fill_bouzidi<double>(lbm::Lattice<double>&, const LinkSet&, const BodyMotion&, BodyForces&);
template void fill_simple<float>(lbm::Lattice<float>&, const LinkSet&, const BodyMotion&, BodyForces&);
template void fill_simple<double>(lbm::Lattice<double>&, const LinkSet&, const BodyMotion&, BodyForces&);
template WallFillFn<float> pick_wall_fill<float>(WallScheme);
template WallFillFn<double> pick_wall_fill<double>(WallScheme);
template GrainFillFn<float> pick_grain_fill<float>(WallScheme);
template GrainFillFn<double> pick_grain_fill<double>(WallScheme);

}  // namespace je::coupling
