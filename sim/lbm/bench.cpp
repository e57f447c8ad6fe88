#include "sim/lbm/bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "sim/lbm/fields.hpp"

namespace je::lbm {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

double stream_triad_bandwidth_gbs(int threads) {
  const std::size_t n = std::size_t(1) << 25;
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
  volatile double sink = pa[n / 2];
  (void)sink;
  return 24.0 * double(n) / best * 1e-9;
}

namespace {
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
