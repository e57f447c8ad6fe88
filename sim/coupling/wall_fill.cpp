#include "sim/coupling/wall_fill.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>

#include "sim/core/core.hpp"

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
struct WenExchange : ExchangeSums {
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

// Rows per step of the fused sweep: the links of these rows, then the kernel over them (the
// rows y-1..y+kSweepRows that both read stay in L2). The links of the next kPrefetchRows rows
// are prefetched while the kernel runs (without it the fill's scattered loads of the rows above,
// which the kernel has not read yet, wait on memory and the sweep gained nothing). Paper bed,
// 1 thread, CPU time of the sweep, best of 10, loaded machine, two runs (docs/benchmarks.md):
// 2/4 rows 9.45-9.54 ms (kept), 1/2 9.62-9.64, 4/8 9.67-9.93, 2/8 10.07-10.20, 1/4 10.43-10.53;
// the kernel alone 4.83, the plain fill + kernel 10.91.
constexpr int kSweepRows = 2, kPrefetchRows = 4;
// Sweep band balance: the cost of one link's fill in kernel cells (wall_fill.hpp).
constexpr double kLinkCost = 1.0;

// Prefetch distance in grains (wall_fill.hpp: 1, 2 and 4 measured alike, 27 -> 10.5 ns/link).
constexpr long kAhead = 2;

// Populations of a grain's links, prefetched (wall_fill.hpp).
template <class T>
inline void prefetch_links(T* const* src, const long* off, const std::vector<GrainLink>& v) {
  for (const GrainLink& l : v) {
    __builtin_prefetch(src[l.q] + l.cell, 0);
    __builtin_prefetch(src[l.q2] + l.cell2, 0);
    __builtin_prefetch(src[kOpp[l.q]] + l.cell + off[l.q], 1);
  }
}

// Fill and momentum exchange of grain b's compiled links [k0, k1), added to ex in link order
// (one definition for the plain fill and the fused sweep: same operations, same bits). Returns
// the index after the last link done: with row_end, it stops at the first link of a row >= it.
// Out of line on purpose: one compiled copy serves every caller, so the compiler's choice of
// which products to fuse into FMAs is the same for all of them (inlined into two callers, the
// torque sum came out fused differently: last-bit differences between the paths).
template <Kind K, class T>
[[gnu::noinline]] std::size_t fill_links(T* const* src, const long* off, const Grid& g, const std::vector<GrainLink>& links,
                              const BodyMotion& m, long b, std::size_t k0, int row_end, WenExchange& sums) {
  const double X = m.x[b], Y = m.y[b], U = m.ux[b], V = m.uy[b], W = m.omega[b];
  // The running sums in a local: through the reference the compiler stored and reloaded all
  // eight after every link (the stores to src may alias them), a memory round trip on each chain.
  WenExchange ex_b = sums;
  const GrainLink* L = links.data();
  const std::size_t n = links.size();
  std::size_t k = k0;
  for (; k < n; ++k) {
    const GrainLink& l = L[k];
    if (int(l.y) >= row_end) break;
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
  sums = ex_b;
  return k;
}

// A whole grain (moving grains: always the local reference density, link.hpp).
template <Kind K, class T>
inline void fill_grain(T* const* src, const long* off, const Grid& g, const std::vector<GrainLink>& links,
                       const BodyMotion& m, long b, BodyForces& out) {
  WenExchange ex_b;
  fill_links<K>(src, off, g, links, m, b, 0, std::numeric_limits<int>::max(), ex_b);
  ex_b.store(out, b, true);
}

template <class T>
void prepare(lbm::Lattice<T>& lat, const Grid& g, std::size_t n_grains, const BodyMotion& m, BodyForces& out,
             T** src, long* off) {
  ensure(g.nx == lat.nx() && g.ny == lat.ny(), "grain fill: grid differs from lattice");
  ensure(m.size() == n_grains, "grain fill: BodyMotion size differs from the grain count");
  if (out.size() != n_grains) out.resize(n_grains);
  for (int q = 0; q < lbm::kQ; ++q) src[q] = lat.src(q);
  for (int q = 0; q < lbm::kQ; ++q) off[q] = g.offset(q);
}

// Over compiled grain links (wall_fill.hpp, pick_grain_fill). Kind::Simple ignores the kind.
template <Kind K, class T>
void fill_grains(lbm::Lattice<T>& lat, const Grid& g, const std::vector<std::vector<GrainLink>>& gl,
                 std::size_t n_links, const BodyMotion& m, BodyForces& out) {
  T* src[lbm::kQ];
  long off[lbm::kQ];
  prepare(lat, g, gl.size(), m, out, src, off);
  const long nb = long(gl.size());
#pragma omp parallel for schedule(dynamic, 16) if (n_links > 4096)
  for (long b = 0; b < nb; ++b) {
    if (b + kAhead < nb) prefetch_links(src, off, gl[b + kAhead]);
    fill_grain<K>(src, off, g, gl[b], m, b, out);
  }
}

// The fused sweep (wall_fill.hpp, pick_grain_sweep): plan, straddling grains, then each
// thread's band of rows in order, a grain filled just before the kernel's first row of its links.
template <Kind K, class T>
void sweep_grains(lbm::Lattice<T>& lat, MovingGrains<T>& grains, const BodyMotion& m, BodyForces& out,
                  lbm::StreamCollideRowsFn<T> kernel_rows, const lbm::CollisionParams& cp, SweepScratch& sc) {
  const Grid& g = grains.grid();
  const std::vector<std::vector<GrainLink>>& gl = grains.grain_links_pending();
  const std::vector<GrainRows>& rows = grains.grain_rows();
  T* src[lbm::kQ];
  long off[lbm::kQ];
  prepare(lat, g, gl.size(), m, out, src, off);
  ensure(rows.size() == gl.size(), "grain sweep: row ranges differ from the grain count");
  const int ny = g.ny;
  const long nb = long(gl.size());
  // Threads as for the bulk kernel (collision.cpp: below ~32k cells one thread).
  const bool par = std::size_t(g.nx) * std::size_t(ny) >= 32768;
#pragma omp parallel if (par)
  {
#pragma omp single
    {
      // Grains bucketed by the first row of their links (counting sort, grain order within a
      // row), rows split into one contiguous band per thread by an estimated cost: nx cells
      // per row plus kLinkCost cells per link of the grains starting in it.
      const int nt = omp_get_num_threads();
      sc.active.resize(std::size_t(nt));
      sc.cursor.resize(std::size_t(nb));
      sc.acc.resize(std::size_t(nb));
      sc.start.assign(std::size_t(ny) + 2, 0);
      for (long b = 0; b < nb; ++b)
        if (!gl[b].empty()) ++sc.start[std::size_t(rows[b].y0) + 1];
      for (int y = 0; y <= ny; ++y) sc.start[std::size_t(y) + 1] += sc.start[std::size_t(y)];
      sc.order.resize(sc.start[std::size_t(ny)]);
      sc.fill_pos.assign(sc.start.begin(), sc.start.end() - 1);
      std::vector<double>& cost = sc.cost;
      cost.assign(std::size_t(ny) + 1, 0.0);
      for (long b = 0; b < nb; ++b) {
        if (gl[b].empty()) {  // no links: no force (as WenExchange::store with no link)
          out.fx[b] = out.fy[b] = out.tz[b] = 0.0;
          continue;
        }
        sc.order[sc.fill_pos[rows[b].y0]++] = std::uint32_t(b);
        cost[std::size_t(rows[b].y0) + 1] += kLinkCost * double(gl[b].size());
      }
      for (int y = 0; y < ny; ++y) cost[std::size_t(y) + 1] += cost[std::size_t(y)] + g.nx;
      sc.bound.assign(std::size_t(nt) + 1, ny);
      sc.bound[0] = 0;
      for (int t = 1, y = 0; t < nt; ++t) {
        const double want = cost[std::size_t(ny)] * t / nt;
        while (y < ny && cost[std::size_t(y)] < want) ++y;
        sc.bound[std::size_t(t)] = y;
      }
      // A grain whose links reach past its band's last row is filled before the sweep.
      sc.straddle.clear();
      sc.band.assign(std::size_t(nb), 0);
      for (int t = 0; t < nt; ++t)
        for (std::uint32_t k = sc.start[std::size_t(sc.bound[t])]; k < sc.start[std::size_t(sc.bound[t + 1])]; ++k) {
          const std::uint32_t b = sc.order[k];
          if (rows[b].y1 >= sc.bound[std::size_t(t) + 1]) {
            sc.straddle.push_back(b);
            sc.band[b] = 1;
          }
        }
    }
    const long ns = long(sc.straddle.size());
#pragma omp for schedule(dynamic, 4)
    for (long k = 0; k < ns; ++k) {
      grains.refraction(sc.straddle[k]);
      fill_grain<K>(src, off, g, gl[sc.straddle[k]], m, sc.straddle[k], out);
    }
    const int t = omp_get_thread_num();
    const int y0 = sc.bound[std::size_t(t)], y1 = sc.bound[std::size_t(t) + 1];
    std::vector<std::uint32_t>& act = sc.active[std::size_t(t)];
    act.clear();
    std::uint32_t k = sc.start[std::size_t(y0)];
    for (int y = y0; y < y1; y += kSweepRows) {
      const int ye = std::min(y + kSweepRows, y1);
      for (; k < sc.start[std::size_t(ye)]; ++k) {  // grains whose links start in these rows
        const std::uint32_t b = sc.order[k];
        if (sc.band[b]) continue;
        grains.refraction(b);
        act.push_back(b);
        sc.cursor[b] = 0;
        sc.acc[b] = ExchangeSums{};
      }
      for (std::size_t i = 0; i < act.size();) {  // their links of rows < ye, in link order
        const std::uint32_t b = act[i];
        WenExchange ex_b;
        static_cast<ExchangeSums&>(ex_b) = sc.acc[b];
        sc.cursor[b] = std::uint32_t(fill_links<K>(src, off, g, gl[b], m, b, sc.cursor[b], ye, ex_b));
        if (sc.cursor[b] == gl[b].size()) {
          ex_b.store(out, b, true);
          act[i] = act.back();
          act.pop_back();
        } else {
          sc.acc[b] = ex_b;
          // its links of the next rows, prefetched while the kernel computes these (wall_fill.hpp)
          const GrainLink* L = gl[b].data();
          for (std::size_t j = sc.cursor[b]; j < gl[b].size() && int(L[j].y) < ye + kPrefetchRows; ++j) {
            __builtin_prefetch(src[L[j].q] + L[j].cell, 0);
            __builtin_prefetch(src[L[j].q2] + L[j].cell2, 0);
            __builtin_prefetch(src[kOpp[L[j].q]] + L[j].cell + off[L[j].q], 1);
          }
          ++i;
        }
      }
      kernel_rows(lat, cp, y, ye);
    }
  }
}

}  // namespace

template <class T>
GrainFillFn<T> pick_grain_fill(WallScheme s) {
  return s == WallScheme::Bouzidi ? &fill_grains<Kind::Bouzidi, T> : &fill_grains<Kind::Simple, T>;
}

template <class T>
GrainSweepFn<T> pick_grain_sweep(WallScheme s) {
  return s == WallScheme::Bouzidi ? &sweep_grains<Kind::Bouzidi, T> : &sweep_grains<Kind::Simple, T>;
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
template GrainSweepFn<float> pick_grain_sweep<float>(WallScheme);
template GrainSweepFn<double> pick_grain_sweep<double>(WallScheme);

}  // namespace je::coupling
