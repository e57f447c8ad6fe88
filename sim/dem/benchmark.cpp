#include "sim/dem/benchmark.hpp"

#include <omp.h>

#include <chrono>
#include <algorithm>
#include <cmath>

#include "sim/dem/bed.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/random.hpp"
#include "sim/dem/time_step.hpp"

namespace je::dem {

PackedBox packed_disks(std::size_t n, std::uint64_t seed, double mean_diameter,
                       double polydispersity, double density) {
  const double d_min = min_diameter(mean_diameter, polydispersity);
  const double d_max = max_diameter(mean_diameter, polydispersity);
  // Pitch D_mean; radii capped at 0.5025 D_mean so that the capped (large) neighbours overlap
  // by <= 0.5 % of D (delta/R <= 1 %) and the smaller ones settle into contact under gravity.
  const double a = mean_diameter;
  const double r_cap = 0.5025 * a;
  const std::size_t rows = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(n / 2.6)));
  const std::size_t cols = (n + rows - 1) / rows;
  PackedBox box;
  box.width = (static_cast<double>(cols) + 0.5) * a;
  box.height = (static_cast<double>(rows) - 1) * a * std::sqrt(3.0) / 2 + a;
  Uniform u(seed);
  box.disks.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = k / cols, c = k % cols;
    const double x = (static_cast<double>(c) + 0.5 + 0.5 * static_cast<double>(r % 2)) * a;
    const double y = 0.5 * a + static_cast<double>(r) * a * std::sqrt(3.0) / 2;
    box.disks.add(x, y, std::min(r_cap, 0.5 * u(d_min, d_max)), density);
  }
  return box;
}

double measure_grain_steps_per_s(std::size_t n_grains, int threads, double seconds,
                                 double* contacts_per_grain) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  PackedBox box = packed_disks(n_grains, 42);
  DemConfig cfg;
  cfg.grain.damping_ratio = 0.3;
  cfg.wall = cfg.grain;
  cfg.walls = Walls::box(box.width, 0, true, true, true, false);
  cfg.gravity = {0, -9.81};
  DemSolver solver(box.disks, cfg);
  double rmin = box.disks.r[0];
  for (double r : box.disks.r) rmin = std::min(rmin, r);
  const double dt = recommended_dt(cfg.grain, smallest_pair_mass(rmin, 2230));
  for (int i = 0; i < 2000; ++i) solver.step(dt);  // ~27 ms: the lattice collapses into contact
  double contacts = 0;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::size_t steps = 0;
  double elapsed = 0;
  do {
    for (int i = 0; i < 10; ++i) solver.step(dt);
    steps += 10;
    contacts += static_cast<double>(solver.stats().contacts);
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  } while (elapsed < seconds);
  omp_set_num_threads(saved);
  if (contacts_per_grain)
    *contacts_per_grain = contacts * 10.0 / static_cast<double>(steps) / static_cast<double>(n_grains);
  return static_cast<double>(n_grains) * static_cast<double>(steps) / elapsed;
}

}  // namespace je::dem
