#include "sim/lbm/collision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <string>

#include "sim/core/core.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// [SECTION] index
//  1. rate helpers and validation
//  2. the fused kernel template (one body, `if constexpr` on model and forcing)
//  3. pick_stream_collide, wrap_periodic, step_periodic, explicit instantiations

namespace je::lbm {

// ---- 1. rates --------------------------------------------------------------------------------
double mrt_s_q(const CollisionParams& p) {
  const double snu = 1.0 / p.tau;
  return p.magic_sq ? 8.0 * (2.0 - snu) / (8.0 - snu) : p.s_q;
}

double trt_omega_minus(const CollisionParams& p) {
  // Lambda = (tau - 1/2)(1/w- - 1/2)  ->  1/w- = 1/2 + Lambda/(tau - 1/2)
  return 1.0 / (0.5 + p.trt_lambda / (p.tau - 0.5));
}

bool has_force(const CollisionParams& p) { return p.force_x != 0.0 || p.force_y != 0.0; }

namespace {

void validate(const CollisionParams& p) {
  if (!(p.tau > 0.5) || !std::isfinite(p.tau))
    throw DomainError("lbm", "tau", "tau must be > 1/2 (nu = (tau - 1/2)/3 > 0), got " +
                                          std::to_string(p.tau));
  auto rate = [](double s, const char* param) {
    if (!(s > 0.0 && s < 2.0))
      throw DomainError("lbm", param, std::string("relaxation rate must lie in (0, 2), got ") +
                                    std::to_string(s));
  };
  if (p.model == Collision::Trt) {
    if (!(p.trt_lambda > 0.0)) throw DomainError("lbm", "trt.lambda", "Lambda must be > 0");
    rate(trt_omega_minus(p), "trt.omega_minus");
  }
  if (p.model == Collision::Mrt) {
    rate(p.s_e, "mrt.s_e");
    rate(p.s_eps, "mrt.s_eps");
    rate(mrt_s_q(p), "mrt.s_q");
  }
}

// ---- 2. kernel -------------------------------------------------------------------------------
// Rows per OpenMP chunk. Rows are handed out round-robin in chunks of kRowChunk, so a band of
// rows with solids (a bed) is split evenly between the threads; every cell is still computed by
// exactly one thread, so the bits do not depend on the thread count. Each population array is
// read once per step whatever the row order (pull offsets are constant per direction), so the
// interleaving costs no extra traffic.
constexpr int kRowChunk = 4;

// True when any cell of the row is solid: an OR over nx flag bytes (vectorised, 64 B per zmm
// load; ~1/144 of the row's population traffic in double).
inline bool row_has_solid(const std::uint8_t* __restrict fl, int nx) {
  unsigned acc = 0;
  for (int x = 0; x < nx; ++x) acc |= fl[x];
  return acc != 0;
}

// Rates and prefactors of one kernel call, in the kernel's precision.
template <class T>
struct Consts {
  T w0, w1, w5, op, om, fx, fy, hfx, hfy, gp, gm, se, seps, sq, snu, ge, geps, gq, gnu;
};

template <class T, Collision M>
Consts<T> make_consts(const CollisionParams& p) {
  Consts<T> k;
  k.w0 = T(4.0 / 9), k.w1 = T(1.0 / 9), k.w5 = T(1.0 / 36);
  k.op = T(1.0 / p.tau);  // s_nu = w+
  k.om = (M == Collision::Trt) ? T(trt_omega_minus(p)) : k.op;
  k.fx = T(p.force_x), k.fy = T(p.force_y);
  k.hfx = T(0.5 * p.force_x), k.hfy = T(0.5 * p.force_y);
  // Guo source prefactors (1 - w/2) for the symmetric / antisymmetric parts.
  k.gp = T(1) - k.op / T(2), k.gm = T(1) - k.om / T(2);
  // MRT rates and their (1 - s/2) source factors.
  k.se = T(p.s_e), k.seps = T(p.s_eps), k.sq = T(mrt_s_q(p)), k.snu = k.op;
  k.ge = T(1) - k.se / T(2), k.geps = T(1) - k.seps / T(2), k.gq = T(1) - k.sq / T(2),
  k.gnu = T(1) - k.snu / T(2);
  return k;
}

// The bulk loop over n cells: sp[q] points at the pulled source of the first cell
// (src_q(x0 - c_q)), dp[q] at where its post-collision value goes. One template body; `M` and
// `kForce` are compile-time, so each variant is straight-line code. The loop touches only
// T-typed data (9 loads + 9 stores per cell), so the vectoriser picks the natural factor
// (64 / sizeof(T) cells per zmm vector with AVX-512): a 1-byte flag in this loop would set the
// factor to 64 cells (the narrowest type decides) and make every value take 8 (double) or 4
// (float) registers, which spilled (626 zmm stack accesses in BGK double before, 6 now).
// tests/lbm/check_vf.cmake checks the factor in the vectoriser's report (the marked loop).
// Kept out of line (one call per row or chunk): one vectorised copy per variant, which the
// report check counts.
template <class T, Collision M, bool kForce>
[[gnu::noinline]] void collide_span(const T* const* sp, T* const* dp, int n, const Consts<T>& k) {
  const T* __restrict s0 = sp[0];
  const T* __restrict s1 = sp[1];
  const T* __restrict s2 = sp[2];
  const T* __restrict s3 = sp[3];
  const T* __restrict s4 = sp[4];
  const T* __restrict s5 = sp[5];
  const T* __restrict s6 = sp[6];
  const T* __restrict s7 = sp[7];
  const T* __restrict s8 = sp[8];
  T* __restrict d0 = dp[0];
  T* __restrict d1 = dp[1];
  T* __restrict d2 = dp[2];
  T* __restrict d3 = dp[3];
  T* __restrict d4 = dp[4];
  T* __restrict d5 = dp[5];
  T* __restrict d6 = dp[6];
  T* __restrict d7 = dp[7];
  T* __restrict d8 = dp[8];
  [[maybe_unused]] const T w0 = k.w0, w1 = k.w1, w5 = k.w5, op = k.op, om = k.om, fx = k.fx, fy = k.fy,
          hfx = k.hfx, hfy = k.hfy, gp = k.gp, gm = k.gm, se = k.se, seps = k.seps, sq = k.sq,
          snu = k.snu, ge = k.ge, geps = k.geps, gq = k.gq, gnu = k.gnu;
  // VF-CHECK: the bulk loop (its vectorisation factor is tested).
#pragma omp simd
  for (int x = 0; x < n; ++x) {
    const T f0 = s0[x], f1 = s1[x], f2 = s2[x], f3 = s3[x], f4 = s4[x], f5 = s5[x],
            f6 = s6[x], f7 = s7[x], f8 = s8[x];
    const T rho = ((f0 + f1) + (f2 + f3)) + ((f4 + f5) + (f6 + f7)) + f8;
    T jx = (f1 - f3) + (f5 - f6) + (f8 - f7);
    T jy = (f2 - f4) + (f5 + f6) - (f7 + f8);
    if constexpr (kForce) {
      jx += hfx;
      jy += hfy;
    }
    const T inv = T(1) / rho;
    const T ux = jx * inv, uy = jy * inv;
    T g0, g1, g2, g3, g4, g5, g6, g7, g8;

    if constexpr (M == Collision::Bgk || M == Collision::Trt) {
      const T usq = T(1.5) * (ux * ux + uy * uy);
      const T u5 = ux + uy, u6 = uy - ux;  // c.u for directions 5 and 6
      // Symmetric (even) equilibrium parts w rho (1 + 4.5 (c.u)^2 - 1.5 u^2), odd parts w rho 3 c.u.
      const T r0 = w0 * rho, r1 = w1 * rho, r5 = w5 * rho;
      const T e0 = r0 * (T(1) - usq);
      const T ex = r1 * (T(1) + T(4.5) * ux * ux - usq), ax = r1 * T(3) * ux;
      const T ey = r1 * (T(1) + T(4.5) * uy * uy - usq), ay = r1 * T(3) * uy;
      const T e5 = r5 * (T(1) + T(4.5) * u5 * u5 - usq), a5 = r5 * T(3) * u5;
      const T e6 = r5 * (T(1) + T(4.5) * u6 * u6 - usq), a6 = r5 * T(3) * u6;
      // Symmetric / antisymmetric halves of each pair (i, opp i).
      const T p13 = T(0.5) * (f1 + f3), m13 = T(0.5) * (f1 - f3);
      const T p24 = T(0.5) * (f2 + f4), m24 = T(0.5) * (f2 - f4);
      const T p57 = T(0.5) * (f5 + f7), m57 = T(0.5) * (f5 - f7);
      const T p68 = T(0.5) * (f6 + f8), m68 = T(0.5) * (f6 - f8);
      T dx_s = op * (p13 - ex), dx_a = om * (m13 - ax);
      T dy_s = op * (p24 - ey), dy_a = om * (m24 - ay);
      T d5_s = op * (p57 - e5), d5_a = om * (m57 - a5);
      T d6_s = op * (p68 - e6), d6_a = om * (m68 - a6);
      T d0_s = op * (f0 - e0);
      if constexpr (kForce) {
        // Guo source w_i[3(c - u).F + 9 (c.u)(c.F)]: even part w(-3u.F + 9(c.u)(c.F)),
        // odd part w 3 c.F; minus sign because d* are subtracted.
        const T uf = ux * fx + uy * fy;
        const T f5c = fx + fy, f6c = fy - fx;
        d0_s -= gp * w0 * (T(-3) * uf);
        dx_s -= gp * w1 * (T(-3) * uf + T(9) * ux * fx);
        dy_s -= gp * w1 * (T(-3) * uf + T(9) * uy * fy);
        d5_s -= gp * w5 * (T(-3) * uf + T(9) * u5 * f5c);
        d6_s -= gp * w5 * (T(-3) * uf + T(9) * u6 * f6c);
        dx_a -= gm * w1 * T(3) * fx;
        dy_a -= gm * w1 * T(3) * fy;
        d5_a -= gm * w5 * T(3) * f5c;
        d6_a -= gm * w5 * T(3) * f6c;
      }
      g0 = f0 - d0_s;
      g1 = f1 - dx_s - dx_a;
      g3 = f3 - dx_s + dx_a;
      g2 = f2 - dy_s - dy_a;
      g4 = f4 - dy_s + dy_a;
      g5 = f5 - d5_s - d5_a;
      g7 = f7 - d5_s + d5_a;
      g6 = f6 - d6_s - d6_a;
      g8 = f8 - d6_s + d6_a;
    } else {
      // MRT, Lallemand & Luo 2000: non-conserved moments of the pulled populations.
      const T s14 = (f1 + f2) + (f3 + f4), s58 = (f5 + f6) + (f7 + f8);
      const T e = T(-4) * f0 - s14 + T(2) * s58;
      const T eps = T(4) * f0 - T(2) * s14 + s58;
      const T qx = T(-2) * (f1 - f3) + (f5 - f6) + (f8 - f7);
      const T qy = T(-2) * (f2 - f4) + (f5 + f6) - (f7 + f8);
      const T pxx = (f1 - f2) + (f3 - f4);
      const T pxy = (f5 - f6) + (f7 - f8);
      // Equilibria with j = rho u (half-force corrected when forced).
      const T j2 = (jx * jx + jy * jy) * inv;
      const T e_eq = T(-2) * rho + T(3) * j2;
      const T eps_eq = rho - T(3) * j2;
      const T pxx_eq = (jx * jx - jy * jy) * inv;
      const T pxy_eq = jx * jy * inv;
      // Delta_k = s_k (m_k - m_k^eq) - (1 - s_k/2) m_F,k ; f* = f - M^-1 Delta.
      T de = se * (e - e_eq), deps = seps * (eps - eps_eq);
      T dqx = sq * (qx + jx), dqy = sq * (qy + jy);
      T dxx = snu * (pxx - pxx_eq), dxy = snu * (pxy - pxy_eq);
      T djx = T(0), djy = T(0);
      if constexpr (kForce) {
        const T uf = ux * fx + uy * fy;
        de -= ge * T(6) * uf;
        deps += geps * T(6) * uf;
        dqx += gq * fx;
        dqy += gq * fy;
        dxx -= gnu * T(2) * (ux * fx - uy * fy);
        dxy -= gnu * (ux * fy + uy * fx);
        djx = -fx;
        djy = -fy;
      }
      const T b = de * T(1.0 / 36), c = deps * T(1.0 / 36);
      const T d = djx * T(1.0 / 6), g = dqx * T(1.0 / 12);
      const T h = djy * T(1.0 / 6), k = dqy * T(1.0 / 12);
      const T pp = dxx * T(0.25), r = dxy * T(0.25);
      const T axis = -b - T(2) * c, diag = T(2) * b + c;
      const T xo = d - T(2) * g, yo = h - T(2) * k;   // odd parts on the axes
      const T dd = d + g, hh = h + k;                  // odd parts on the diagonals
      g0 = f0 - (T(-4) * b + T(4) * c);
      g1 = f1 - (axis + xo + pp);
      g3 = f3 - (axis - xo + pp);
      g2 = f2 - (axis + yo - pp);
      g4 = f4 - (axis - yo - pp);
      g5 = f5 - (diag + dd + hh + r);
      g6 = f6 - (diag - dd + hh - r);
      g7 = f7 - (diag - dd - hh + r);
      g8 = f8 - (diag + dd - hh - r);
    }
    d0[x] = g0;
    d1[x] = g1;
    d2[x] = g2;
    d3[x] = g3;
    d4[x] = g4;
    d5[x] = g5;
    d6[x] = g6;
    d7[x] = g7;
    d8[x] = g8;
  }
}

// Solid cells: stream only (ghost storage must stay finite, never physical): out_q = the pulled
// value. Runs after the bulk loop over the same cells, from cache: one loop per direction,
// vectorised with masked loads/stores (AVX-512) or blends, no branch per cell (a scalar loop
// with a branch per cell cost ~6 ns per solid cell, as much as a collision).
template <class T>
inline void fix_solids(const T* const* sp, T* const* out, const std::uint8_t* __restrict fl,
                       int n) {
  for (int q = 0; q < kQ; ++q) {
    const T* __restrict sq = sp[q];
    T* __restrict oq = out[q];
#pragma omp simd
    for (int x = 0; x < n; ++x)
      if (fl[x] != 0) oq[x] = sq[x];
  }
}

#if defined(__AVX512F__) || defined(__AVX__) || defined(__SSE2__)
constexpr bool kHaveStreamingStores = true;
#else
constexpr bool kHaveStreamingStores = false;
#endif

// Copies n values (a multiple of one 64-byte line) to a 64-byte aligned dst with streaming
// (non-temporal) stores: whole lines go to memory without being read first (no write-allocate).
// src is 64-byte aligned.
template <class T>
inline void stream_lines(T* dst, const T* src, int n) {
#if defined(__AVX512F__)
  for (int i = 0; i < n; i += int(64 / sizeof(T))) {
    if constexpr (sizeof(T) == 8)
      _mm512_stream_pd(reinterpret_cast<double*>(dst + i),
                       _mm512_load_pd(reinterpret_cast<const double*>(src + i)));
    else
      _mm512_stream_ps(reinterpret_cast<float*>(dst + i),
                       _mm512_load_ps(reinterpret_cast<const float*>(src + i)));
  }
#elif defined(__AVX__)
  for (int i = 0; i < n; i += int(32 / sizeof(T))) {
    if constexpr (sizeof(T) == 8)
      _mm256_stream_pd(reinterpret_cast<double*>(dst + i),
                       _mm256_load_pd(reinterpret_cast<const double*>(src + i)));
    else
      _mm256_stream_ps(reinterpret_cast<float*>(dst + i),
                       _mm256_load_ps(reinterpret_cast<const float*>(src + i)));
  }
#elif defined(__SSE2__)
  for (int i = 0; i < n; i += int(16 / sizeof(T))) {
    if constexpr (sizeof(T) == 8)
      _mm_stream_pd(reinterpret_cast<double*>(dst + i),
                    _mm_load_pd(reinterpret_cast<const double*>(src + i)));
    else
      _mm_stream_ps(reinterpret_cast<float*>(dst + i),
                    _mm_load_ps(reinterpret_cast<const float*>(src + i)));
  }
#else
  for (int i = 0; i < n; ++i) dst[i] = src[i];
#endif
}

// Cells per chunk of the streaming-store path: 9 x 256 x 8 B = 18 KiB of buffer (L1).
constexpr int kChunk = 256;

// Row driver. kStream = false (the product kernel): the bulk loop writes dst directly, then the
// fix-up pass runs in rows that contain solids. kStream = true (measured by the bench, see
// docs/benchmarks.md): each row is cut at 64-byte line boundaries into chunks of kChunk cells,
// computed into a per-thread L1 buffer, fixed up there, and copied to dst with streaming stores
// for whole lines (regular stores for the partial lines at the row ends). Same bits either way.
template <class T, Collision M, bool kForce, bool kStream>
void stream_collide(Lattice<T>& lat, const CollisionParams& p) {
  const int nx = lat.nx(), ny = lat.ny();
  const std::ptrdiff_t s = lat.stride();
  const Consts<T> k = make_consts<T, M>(p);
  const T* sp[kQ];
  T* dp[kQ];
  for (int q = 0; q < kQ; ++q) {
    sp[q] = lat.src(q);
    dp[q] = lat.dst(q);
  }
  const std::uint8_t* flags = lat.flags();
  // Pull: f_i(x) = src_i(x - c_i), offsets -(cx + cy*stride).
  std::ptrdiff_t off[kQ];
  for (int q = 0; q < kQ; ++q) off[q] = -(kCx[q] + kCy[q] * s);
  constexpr int kLine = int(64 / sizeof(T));

  // Below ~32k cells the fork/join costs more than the work (tests, tiny channels); each cell
  // is computed independently, so the result does not depend on this choice.
  const bool par = std::size_t(nx) * std::size_t(ny) >= 32768;
#pragma omp parallel if (par)
  {
    alignas(64) T buf[kStream ? kQ : 1][kStream ? kChunk : 1];
#pragma omp for schedule(static, kRowChunk) nowait
    for (int y = 0; y < ny; ++y) {
      const std::size_t row = lat.idx(0, y);
      const T* sr[kQ];
      T* dr[kQ];
      for (int q = 0; q < kQ; ++q) {
        sr[q] = sp[q] + row + off[q];
        dr[q] = dp[q] + row;
      }
      const std::uint8_t* fl = flags + row;
      if constexpr (!kStream) {
        collide_span<T, M, kForce>(sr, dr, nx, k);
        if (row_has_solid(fl, nx)) fix_solids(sr, dr, fl, nx);
      } else {
        // All 9 dst arrays share one alignment at a given x (their starts differ by multiples of
        // 64 B, lattice.cpp), so one set of chunk boundaries serves them all.
        const int head = int(((64 - reinterpret_cast<std::uintptr_t>(dr[0]) % 64) % 64) / sizeof(T));
        int x0 = 0;
        while (x0 < nx) {
          const int len = x0 == 0 && head > 0 ? std::min(head, nx) : std::min(kChunk, nx - x0);
          const T* sc[kQ];
          T* bc[kQ];
          for (int q = 0; q < kQ; ++q) {
            sc[q] = sr[q] + x0;
            bc[q] = buf[q];
          }
          collide_span<T, M, kForce>(sc, bc, len, k);
          if (row_has_solid(fl + x0, len)) fix_solids(sc, bc, fl + x0, len);
          // Whole lines only where the chunk starts on a line (every chunk but a head).
          const int lines = (x0 == 0 && head > 0) ? 0 : len / kLine * kLine;
          for (int q = 0; q < kQ; ++q) {
            stream_lines(dr[q] + x0, buf[q], lines);
            for (int i = lines; i < len; ++i) dr[q][x0 + i] = buf[q][i];
          }
          x0 += len;
        }
      }
    }
    if constexpr (kStream) {
#if defined(__SSE2__)
      _mm_sfence();  // streaming stores are weakly ordered: drain them before the barrier
#endif
    }
  }
}

template <class T, Collision M, bool kStream>
StreamCollideFn<T> pick_force(bool forced) {
  return forced ? &stream_collide<T, M, true, kStream> : &stream_collide<T, M, false, kStream>;
}

template <class T, bool kStream>
StreamCollideFn<T> pick(const CollisionParams& p) {
  validate(p);
  const bool forced = has_force(p);
  switch (p.model) {
    case Collision::Bgk: return pick_force<T, Collision::Bgk, kStream>(forced);
    case Collision::Trt: return pick_force<T, Collision::Trt, kStream>(forced);
    case Collision::Mrt: return pick_force<T, Collision::Mrt, kStream>(forced);
  }
  throw DomainError("lbm", "collision", "unknown collision model");
}

}  // namespace

// ---- 3. selection, periodic wrap -------------------------------------------------------------
template <class T>
StreamCollideFn<T> pick_stream_collide(const CollisionParams& p) {
  return pick<T, false>(p);
}

template <class T>
StreamCollideFn<T> pick_stream_collide_streaming(const CollisionParams& p) {
  if (!kHaveStreamingStores) return nullptr;
  return pick<T, true>(p);
}

template <class T>
void wrap_periodic(Lattice<T>& lat, bool periodic_x, bool periodic_y) {
  const int nx = lat.nx(), ny = lat.ny();
  for (int q = 0; q < kQ; ++q) {
    T* f = lat.src(q);
    if (periodic_y)
      for (int x = 0; x < nx; ++x) {
        f[lat.idx(x, -1)] = f[lat.idx(x, ny - 1)];
        f[lat.idx(x, ny)] = f[lat.idx(x, 0)];
      }
    if (periodic_x) {
      // Over the halo rows too when y is periodic, so the corners come out right.
      const int y0 = periodic_y ? -1 : 0, y1 = periodic_y ? ny : ny - 1;
      for (int y = y0; y <= y1; ++y) {
        f[lat.idx(-1, y)] = f[lat.idx(nx - 1, y)];
        f[lat.idx(nx, y)] = f[lat.idx(0, y)];
      }
    }
  }
}

template <class T>
void step_periodic(Lattice<T>& lat, StreamCollideFn<T> fn, const CollisionParams& p) {
  wrap_periodic(lat, true, true);
  fn(lat, p);
  lat.swap();
}

template StreamCollideFn<float> pick_stream_collide<float>(const CollisionParams&);
template StreamCollideFn<double> pick_stream_collide<double>(const CollisionParams&);
template StreamCollideFn<float> pick_stream_collide_streaming<float>(const CollisionParams&);
template StreamCollideFn<double> pick_stream_collide_streaming<double>(const CollisionParams&);
template void wrap_periodic<float>(Lattice<float>&, bool, bool);
template void wrap_periodic<double>(Lattice<double>&, bool, bool);
template void step_periodic<float>(Lattice<float>&, StreamCollideFn<float>, const CollisionParams&);
template void step_periodic<double>(Lattice<double>&, StreamCollideFn<double>,
                                    const CollisionParams&);

}  // namespace je::lbm
