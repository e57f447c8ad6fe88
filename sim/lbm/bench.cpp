#include "sim/lbm/bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <vector>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "sim/lbm/fields.hpp"

namespace je::lbm {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

double stream_triad_bandwidth_gbs(int threads, std::size_t elements) {
  const std::size_t n = elements;
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  double* __restrict pa = a.get();
  double* __restrict pb = b.get();
  double* __restrict pc = c.get();
  const long long ln = static_cast<long long>(n);
  // First touch by the same threads that run the triad.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long i = 0; i < ln; ++i) {
    pa[i] = 0;
    pb[i] = 1;
    pc[i] = 2;
  }
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now_s();
#pragma omp parallel for simd schedule(static) num_threads(threads)
    for (long long i = 0; i < ln; ++i) pa[i] = pb[i] + 3.0 * pc[i];
    best = std::min(best, now_s() - t0);
  }
  [[maybe_unused]] volatile double sink = pa[n / 2];  // keeps the timed stores observable
  return 24.0 * double(n) / best * 1e-9;
}

double stream_triad_nt_bandwidth_gbs([[maybe_unused]] int threads, [[maybe_unused]] std::size_t elements) {
#if !defined(__SSE2__)
  return 0;  // no streaming stores on this target
#else
  const std::size_t n = (elements + 7) / 8 * 8;  // whole 64-byte lines
  auto alloc = [&] { return static_cast<double*>(std::aligned_alloc(64, n * sizeof(double))); };
  double* __restrict pa = alloc();
  double* __restrict pb = alloc();
  double* __restrict pc = alloc();
  const long long ln = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long i = 0; i < ln; ++i) {
    pa[i] = 0;
    pb[i] = 1;
    pc[i] = 2;
  }
#if defined(__AVX512F__)
  constexpr long long w = 8;
#elif defined(__AVX__)
  constexpr long long w = 4;
#else
  constexpr long long w = 2;
#endif
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now_s();
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static) nowait
      for (long long i = 0; i < ln; i += w) {
#if defined(__AVX512F__)
        _mm512_stream_pd(pa + i, _mm512_add_pd(_mm512_load_pd(pb + i),
                                               _mm512_mul_pd(_mm512_set1_pd(3.0), _mm512_load_pd(pc + i))));
#elif defined(__AVX__)
        _mm256_stream_pd(pa + i, _mm256_add_pd(_mm256_load_pd(pb + i),
                                               _mm256_mul_pd(_mm256_set1_pd(3.0), _mm256_load_pd(pc + i))));
#else
        _mm_stream_pd(pa + i, _mm_add_pd(_mm_load_pd(pb + i), _mm_mul_pd(_mm_set1_pd(3.0), _mm_load_pd(pc + i))));
#endif
      }
      _mm_sfence();
    }
    best = std::min(best, now_s() - t0);
  }
  [[maybe_unused]] volatile double sink = pa[n / 2];  // keeps the timed stores observable
  std::free(pa);
  std::free(pb);
  std::free(pc);
  return 24.0 * double(n) / best * 1e-9;
#endif
}

namespace {

// ---- the plain reference kernel ----------------------------------------------------------------
// The simplest correct D2Q9 SoA pull BGK on a periodic nx x ny box, written for the bench as the
// yardstick of the product kernels: no flags, no forcing, no boundaries, equilibrium in its
// textbook form f_i^eq = w_i rho (1 + 3 c.u + 4.5 (c.u)^2 - 1.5 u^2), one omp simd loop per row.
// Storage: 9 + 9 arrays of (nx + 2) x ny (one halo column each side, refreshed every step; y
// wraps by row index), placed at different offsets modulo 4 KiB like Lattice (same-offset
// arrays lose ~20 % to 4K aliasing, which would flatter the product kernels).
template <class T>
struct RefBox {
  int nx, ny;
  std::size_t s;  // row stride
  std::vector<T> mem;
  T* a[kQ];
  T* b[kQ];
  RefBox(int nx_, int ny_) : nx(nx_), ny(ny_), s(std::size_t(nx_) + 2) {
    const std::size_t page = 4096 / sizeof(T), n = s * ny;
    const std::size_t per = (n + page - 1) / page * page + page;
    mem.resize(per * 2 * kQ + page);
    T* base = mem.data() + (page - (reinterpret_cast<std::uintptr_t>(mem.data()) % 4096) / sizeof(T)) % page;
    for (int q = 0; q < kQ; ++q) {
      a[q] = base + (2 * q) * per + (64 * (2 * q + 1)) / sizeof(T);
      b[q] = base + (2 * q + 1) * per + (64 * (2 * q + 1) + 2048) / sizeof(T);
    }
    // Rest state, first touch by the threads of the row loop.
#pragma omp parallel for schedule(static)
    for (int y = 0; y < ny; ++y)
      for (int q = 0; q < kQ; ++q)
        for (std::size_t x = 0; x < s; ++x) a[q][y * s + x] = b[q][y * s + x] = T(kW[q]);
  }
  void step(T omega) {
    for (int q = 0; q < kQ; ++q)
      for (int y = 0; y < ny; ++y) {
        a[q][y * s] = a[q][y * s + nx];
        a[q][y * s + nx + 1] = a[q][y * s + 1];
      }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < ny; ++y) {
      const T* p[kQ];
      T* d[kQ];
      for (int q = 0; q < kQ; ++q) {
        const int ys = (y - kCy[q] + ny) % ny;
        p[q] = a[q] + ys * s + 1 - kCx[q];
        d[q] = b[q] + y * s + 1;
      }
#pragma omp simd
      for (int x = 0; x < nx; ++x) {
        T f[kQ];
        T rho = 0, jx = 0, jy = 0;
        for (int q = 0; q < kQ; ++q) {
          f[q] = p[q][x];
          rho += f[q];
          jx += T(kCx[q]) * f[q];
          jy += T(kCy[q]) * f[q];
        }
        const T ux = jx / rho, uy = jy / rho, usq = T(1.5) * (ux * ux + uy * uy);
        for (int q = 0; q < kQ; ++q) {
          const T cu = T(kCx[q]) * ux + T(kCy[q]) * uy;
          const T feq = T(kW[q]) * rho * (T(1) + T(3) * cu + T(4.5) * cu * cu - usq);
          d[q][x] = f[q] + omega * (feq - f[q]);
        }
      }
    }
    for (int q = 0; q < kQ; ++q) std::swap(a[q], b[q]);
  }
};

template <class T>
KernelRates kernels_impl(int nx, int ny, int threads, double seconds) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  KernelRates out;
  {
    RefBox<T> ref(nx, ny);
    Lattice<T> lat(nx, ny);
    // First touch in parallel, in the kernel's row chunks.
    for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel for schedule(static, 4)
      for (int y = -1; y <= ny; ++y)
        for (int q = 0; q < kQ; ++q) {
          T* f = lat.src(q) + lat.idx(-1, y);
          for (int x = 0; x < nx + 2; ++x) f[x] = T(kW[q]);
        }
      lat.swap();
    }
    CollisionParams p;
    p.tau = 0.6;
    StreamCollideFn<T> fn[3], nt[3];
    for (int m = 0; m < 3; ++m) {
      p.model = Collision(m);
      fn[m] = pick_stream_collide<T>(p);
      nt[m] = pick_stream_collide_streaming<T>(p);
    }
    const std::size_t cells = std::size_t(nx) * ny;
    // Steps per block: about seconds / 3 at 100 MLUPS (0.3 s for the default 1.5 s).
    const int steps = std::max(2, int(seconds * 1e8 / 3 / double(cells)));
    auto block = [&](auto&& one_step) {
      one_step();  // re-warm after the other kernel's block
      const double t0 = now_s();
      for (int i = 0; i < steps; ++i) one_step();
      return double(cells) * steps / (now_s() - t0) * 1e-6;
    };
    const T omega = T(1.0 / p.tau);
    double spent = 0;
    const int kinds = 1 + 3 + (nt[0] ? 2 : 0);
    for (int round = 0; round < 3 || spent < seconds * kinds; ++round) {
      const double t0 = now_s();
      out.reference = std::max(out.reference, block([&] { ref.step(omega); }));
      for (int m = 0; m < 3; ++m) {
        p.model = Collision(m);
        out.model[m] = std::max(out.model[m], block([&] { step_periodic(lat, fn[m], p); }));
        if (nt[m] && m != 1)
          out.streaming[m] = std::max(out.streaming[m], block([&] { step_periodic(lat, nt[m], p); }));
      }
      spent += now_s() - t0;
    }
  }
  omp_set_num_threads(saved);
  return out;
}

template <class T>
double mlups_impl(Collision model, int n, int threads, double seconds) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Lattice<T> lat(n, n);
  // First touch in parallel over rows, matching the kernel's static row split.
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel for schedule(static)
    for (int y = -1; y <= n; ++y)
      for (int q = 0; q < kQ; ++q) {
        T* f = lat.src(q) + lat.idx(-1, y);
        for (int x = 0; x < n + 2; ++x) f[x] = T(kW[q]);
      }
    lat.swap();
  }
  CollisionParams p;
  p.model = model;
  p.tau = 0.6;
  auto fn = pick_stream_collide<T>(p);
  const std::size_t cells = std::size_t(n) * n;
  // Steps per block: about 0.1 s at 400 MLUPS.
  const int steps = std::max(2, int(4e7 / double(cells)));
  for (int i = 0; i < 2; ++i) step_periodic(lat, fn, p);  // warm-up
  double best = 1e300, spent = 0;
  int blocks = 0;
  while (blocks < 3 || spent < seconds) {
    const double t0 = now_s();
    for (int i = 0; i < steps; ++i) step_periodic(lat, fn, p);
    const double dt = now_s() - t0;
    best = std::min(best, dt);
    spent += dt;
    ++blocks;
  }
  omp_set_num_threads(saved);
  return double(cells) * steps / best * 1e-6;
}
}  // namespace

double measure_mlups(Collision model, bool float_precision, int n, int threads, double seconds) {
  return float_precision ? mlups_impl<float>(model, n, threads, seconds)
                         : mlups_impl<double>(model, n, threads, seconds);
}

}  // namespace je::lbm

namespace je::lbm {
KernelRates measure_kernels(bool float_precision, int nx, int ny, int threads, double seconds) {
  return float_precision ? kernels_impl<float>(nx, ny, threads, seconds)
                         : kernels_impl<double>(nx, ny, threads, seconds);
}
}  // namespace je::lbm
