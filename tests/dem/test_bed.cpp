// Bed builder, bed files, surface detection, broad phase, determinism.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>

#include "sim/dem/bed.hpp"
#include "sim/dem/bed_io.hpp"
#include "sim/dem/benchmark.hpp"
#include "sim/dem/cell_list.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/random.hpp"
#include "sim/dem/surface.hpp"
#include "sim/dem/time_step.hpp"

using namespace je;
using namespace je::dem;

namespace {
struct ThreadGuard {
  int saved = omp_get_max_threads();
  explicit ThreadGuard(int n) { omp_set_num_threads(n); }
  ~ThreadGuard() { omp_set_num_threads(saved); }
};

BedSpec small_spec(std::uint64_t seed) {
  BedSpec s;
  s.width = 0.06;   // ~200 grains of Table 1 size
  s.height = 0.03;
  s.seed = seed;
  s.contact.kt = s.contact.kn / 3;
  return s;
}

const Bed& small_bed() {
  static const Bed bed = build_bed(small_spec(7));
  return bed;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

std::string tmp_path(const char* name) { return std::string("/tmp/je_dem_test_") + name; }
}  // namespace

TEST_CASE("bed builder: size, polydispersity, overlaps below 5 % of R", "[validation]") {
  // Reference: the spec. D uniform in [D_min, D_max] = [2.4, 3.6] mm (Dmin + Dmax = 2 Dmean),
  // centres below the target height (+ 0.1 D for the elastic rebound after trimming), grain
  // count within 25 % of packing 0.82 of the box (2D random polydisperse packings:
  // 0.80-0.84), max pair overlap < 0.05 R (Table 1 kn under a 3 cm column gives ~0.025 R).
  const Bed& bed = small_bed();
  const Disks& d = bed.disks;
  REQUIRE(d.size() > 150);
  const double n_est = 0.82 * 0.06 * 0.03 / (0.25 * M_PI * (9e-6 + 1.44e-6 / 12));
  CHECK(std::abs(d.size() / n_est - 1) < 0.25);
  double rmin = 1, rmax = 0, max_ratio = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    rmin = std::min(rmin, d.r[i]);
    rmax = std::max(rmax, d.r[i]);
    CHECK(d.y[i] <= 0.03 + 0.1 * 3e-3);
    CHECK(d.x[i] - d.r[i] > -0.02 * d.r[i]);
    CHECK(d.x[i] + d.r[i] < 0.06 + 0.02 * d.r[i]);
  }
  CHECK(rmin >= 1.2e-3);
  CHECK(rmax <= 1.8e-3);
  for (const Pair& p : brute_force_pairs(d.x, d.y, d.r, 0.0)) {
    const double dist = std::hypot(d.x[p.j] - d.x[p.i], d.y[p.j] - d.y[p.i]);
    max_ratio = std::max(max_ratio, (d.r[p.i] + d.r[p.j] - dist) / std::min(d.r[p.i], d.r[p.j]));
  }
  CHECK(max_ratio < 0.05);
}

TEST_CASE("deposited bed stays at rest over a long run", "[validation]") {
  // Criterion: during 0.3 s of gravity with the bed's material (Table 1 with rolling friction,
  // tangential spring kt = kn/3, zeta = 0.2) the largest grain speed stays < 0.02 sqrt(g D_mean)
  // (3.4 mm/s), the largest displacement < 0.1 D_mean, overlaps < 5 % of R (static overlaps at
  // the walls reach 3.4 %: Janssen arching concentrates the load). Residual motion (~1e-3 m/s)
  // comes from the capped viscous ROLLING law, which has no spring (contact_law.hpp).
  Bed bed = small_bed();
  Disks& d = bed.disks;
  const std::vector<double> x0 = d.x, y0 = d.y;
  DemConfig cfg;
  cfg.grain = small_spec(7).contact;
  cfg.wall = cfg.grain;
  cfg.walls = Walls::box(bed.width, 0, true, true, true, false);
  cfg.gravity = {0, -9.81};
  DemSolver s(d, cfg);
  const double dt = recommended_dt(cfg.grain, smallest_pair_mass(1.2e-3, 2230));
  const double v_stop = 0.02 * std::sqrt(9.81 * 3e-3);
  double vmax = 0, ratio = 0;
  for (int it = 0; it < static_cast<int>(0.3 / dt); ++it) {
    s.step(dt);
    if (it > 200) vmax = std::max(vmax, max_speed(d));  // skip the release of zeroed velocities
    ratio = std::max(ratio, s.stats().max_overlap_ratio);
  }
  double disp = 0;
  for (std::size_t i = 0; i < d.size(); ++i) disp = std::max(disp, std::hypot(d.x[i] - x0[i], d.y[i] - y0[i]));
  CHECK(vmax < v_stop);
  CHECK(ratio < 0.05);
  CHECK(disp < 0.1 * 3e-3);
}

TEST_CASE("bed builder is deterministic for a seed", "[unit]") {
  // Same seed -> identical bits; another seed -> a different bed.
  const Bed a = build_bed(small_spec(7));
  const Bed& b = small_bed();
  CHECK(same_bits(a.disks.x, b.disks.x));
  CHECK(same_bits(a.disks.y, b.disks.y));
  CHECK(same_bits(a.disks.r, b.disks.r));
  BedSpec other = small_spec(7);
  other.width = 0.03;  // a cheaper bed for the "different seed" check
  other.seed = 8;
  const Bed c1 = build_bed(other);
  other.seed = 9;
  const Bed c2 = build_bed(other);
  CHECK_FALSE(same_bits(c1.disks.r, c2.disks.r));
}

TEST_CASE("a deposition reports its progress: both phases, steps rising, the same bed", "[unit]") {
  // `jeterosion bed` and `run` print these reports (a 1 mm Table-1 bed deposits for tens of
  // minutes); watching must not change the bed.
  std::vector<BedProgress> seen;
  const Bed a = build_bed(small_spec(7), [&](const BedProgress& p) { seen.push_back(p); });
  const Bed& b = small_bed();
  CHECK(same_bits(a.disks.x, b.disks.x));
  CHECK(same_bits(a.disks.y, b.disks.y));
  REQUIRE(seen.size() >= 2);
  CHECK(seen.front().phase == 1);
  CHECK(seen.back().phase == 2);
  CHECK(seen.back().steps == a.steps);
  CHECK(seen.back().grains == a.disks.size());
  CHECK(seen.back().max_speed < seen.back().stop_speed);  // settled: the last report is calm
  CHECK(seen.back().calm_s >= seen.back().hold_s);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    CHECK(seen[i].steps > seen[i - 1].steps);
    CHECK(seen[i].phase >= seen[i - 1].phase);
  }
}

TEST_CASE("1 and 2 OpenMP threads give identical bits", "[unit]") {
  // 3000 disks (above the serial cut-off of the loops), gravity, shear spring + rolling
  // friction, walls; 300 steps with Verlet rebuilds. Positions, velocities, spins must match.
  auto run = [](int threads) {
    ThreadGuard tg(threads);
    PackedBox box = packed_disks(3000, 3);
    Uniform u(5);
    for (std::size_t i = 0; i < box.disks.size(); ++i) {
      box.disks.vx[i] = u(-0.05, 0.05);
      box.disks.vy[i] = u(-0.05, 0.05);
    }
    DemConfig cfg;
    cfg.grain.kt = cfg.grain.kn / 3;
    cfg.wall = cfg.grain;
    cfg.walls = Walls::box(box.width, 0, true, true, true, false);
    cfg.walls.segments.push_back({{0, 2e-5}, {0.05, 2e-5}});  // touches the bottom row
    cfg.gravity = {0, -9.81};
    DemSolver s(box.disks, cfg);
    for (int i = 0; i < 300; ++i) s.step(1e-5);
    REQUIRE(s.rebuild_count() > 1);
    return box.disks;
  };
  const Disks a = run(1), b = run(2);
  CHECK(same_bits(a.x, b.x));
  CHECK(same_bits(a.y, b.y));
  CHECK(same_bits(a.vx, b.vx));
  CHECK(same_bits(a.vy, b.vy));
  CHECK(same_bits(a.omega, b.omega));
}

TEST_CASE("broad phase agrees with brute-force pair search", "[unit]") {
  // Random polydisperse sets (dense and sparse, with a far stray disk), skins 0 and 0.3 R,
  // 1 and 2 threads: the cell list must find exactly the brute-force pair set, each pair once.
  for (int threads : {1, 2}) {
    ThreadGuard tg(threads);
    for (double box : {0.02, 0.2}) {
      Uniform u(11);
      std::vector<double> x, y, r;
      for (int i = 0; i < 1500; ++i) {
        x.push_back(u(0, box));
        y.push_back(u(0, box / 2));
        r.push_back(u(1.2e-3, 1.8e-3));
      }
      x.push_back(10.0);  // stray disk far away: grid must coarsen, not explode
      y.push_back(-5.0);
      r.push_back(1.5e-3);
      for (double skin : {0.0, 0.3 * 1.2e-3}) {
        CellList cl;
        cl.build(x, y, r, skin);
        std::set<std::pair<std::uint32_t, std::uint32_t>> got;
        for (const Pair& p : cl.pairs()) got.insert({std::min(p.i, p.j), std::max(p.i, p.j)});
        CHECK(got.size() == cl.pairs().size());  // no duplicates
        std::set<std::pair<std::uint32_t, std::uint32_t>> ref;
        for (const Pair& p : brute_force_pairs(x, y, r, skin)) ref.insert({p.i, p.j});
        CHECK(got == ref);
        CHECK(!ref.empty());
      }
    }
  }
}

TEST_CASE("bed file round trip is bit-exact", "[unit]") {
  const Bed& bed = small_bed();
  const std::string path = tmp_path("roundtrip.txt");
  write_bed(path, bed);
  const Bed b = read_bed(path);
  CHECK(same_bits(b.disks.x, bed.disks.x));
  CHECK(same_bits(b.disks.y, bed.disks.y));
  CHECK(same_bits(b.disks.r, bed.disks.r));
  CHECK(same_bits(b.disks.inv_mass, bed.disks.inv_mass));
  CHECK(b.seed == bed.seed);
  CHECK(b.width == bed.width);
  CHECK(b.mean_diameter == bed.mean_diameter);
  CHECK(b.polydispersity == bed.polydispersity);
  std::remove(path.c_str());
}

TEST_CASE("corrupt or foreign bed files raise InputError naming file and line", "[unit]") {
  const Bed& bed = small_bed();
  const std::string good = tmp_path("good.txt");
  write_bed(good, bed);
  std::vector<std::string> lines;
  {
    std::ifstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto expect_error = [&](std::vector<std::string> ls, const std::string& where_suffix) {
    const std::string p = tmp_path("bad.txt");
    {
      std::ofstream out(p);
      for (const auto& l : ls) out << l << "\n";
    }
    try {
      read_bed(p);
      FAIL("no InputError");
    } catch (const InputError& e) {
      CAPTURE(e.where, e.what());
      CHECK(e.where == p + ":" + where_suffix);
    }
    std::remove(p.c_str());
  };
  auto ls = lines;
  ls[0] = "# some other format v3";
  expect_error(ls, "1");  // foreign file
  ls = lines;
  ls[10] = "3 0.1 0.2";  // missing column on line 11
  expect_error(ls, "11");
  ls = lines;
  ls[12] = "5 0.1 abc 0.001";  // not a number on line 13
  expect_error(ls, "13");
  ls = lines;
  ls[9] = "0 0.1 0.2 -0.001";  // negative radius on line 10
  expect_error(ls, "10");
  ls = lines;
  ls.resize(ls.size() - 5);  // truncated: count mismatch, reported after the last line
  expect_error(ls, std::to_string(ls.size() + 1));
  try {
    read_bed(tmp_path("does_not_exist.txt"));
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.where == tmp_path("does_not_exist.txt"));
  }
  std::remove(good.c_str());
}

TEST_CASE("surface detection on a constructed profile", "[unit]") {
  // Analytic case: a flat row of disks R = 1.5 mm touching at y = R, one disk raised by
  // 1 mm at x = 30 mm, and a buried disk below the row. Expect: the row and the raised disk
  // are surface grains, the buried one is not; elevation at a disk centre = its top; the
  // raised disk is the only prominent grain (prominence > 0.25 D) inside |x - 30 mm| < 10 mm.
  Disks d;
  const double R = 1.5e-3;
  for (int k = 0; k < 20; ++k) d.add(R + 2 * R * k, k == 10 ? R + 1e-3 : R, R, 2230);
  d.add(0.0105, -R, R, 2230);  // buried
  SurfaceSpec s;
  s.x_begin = 0;
  s.x_end = 0.06;
  s.mean_diameter = 2 * R;
  s.axis_x = d.x[10];
  s.half_range = 0.01;
  const Surface surf = detect_surface(d.view(), s);
  CHECK(surf.grains.size() == 20);
  for (const auto& g : surf.grains) CHECK(g.id != 20);
  REQUIRE(surf.prominent.size() == 1);
  CHECK(surf.prominent[0].id == 10);
  CHECK(surf.prominent[0].top == Approx(2 * R + 1e-3));
  // Window 5 D = 15 mm. A flat row's mean elevation is y_c + (pi/4) R (chords), so the raised
  // disk stands 1 mm + (1 - pi/4) R = 1.32 mm above a flat window, a bit less with its own
  // chord inside the window: between 1.0 and 1.32 mm.
  CHECK(surf.prominent[0].prominence > 1.0e-3);
  CHECK(surf.prominent[0].prominence < 1e-3 + (1 - M_PI / 4) * R);
  const std::size_t k = static_cast<std::size_t>(std::lround(d.x[3] / (s.mean_diameter / 15.0)));
  CHECK(surf.elevation[k] == Approx(d.y[3] + R).margin(1e-5));  // sample within h/2 of centre
}

TEST_CASE("surface of a deposited bed is a connected top layer", "[validation]") {
  // Every sample of [0, width] is covered (a settled bed has no holes from above), the
  // profile lies within one D_max of the bed's top, and surface grains are ~ width / D_mean
  // (one layer): between 0.7 and 2 times that.
  const Bed& bed = small_bed();
  SurfaceSpec s;
  s.x_end = bed.width;
  s.mean_diameter = bed.mean_diameter;
  const Surface surf = detect_surface(bed.disks.view(), s);
  for (double e : surf.elevation) {
    CHECK(std::isfinite(e));
    CHECK(e > bed.surface_height - 3 * 3.6e-3);
  }
  const double layer = bed.width / bed.mean_diameter;
  CHECK(surf.grains.size() > 0.7 * layer);
  CHECK(surf.grains.size() < 2.0 * layer);
}

TEST_CASE("Cundall local damping: free fall at g (1 - alpha), none at alpha = 0", "[unit]") {
  // Reference: F_i -= alpha |F_i| sign(v_i) (Cundall 1987). A grain falling from rest under
  // gravity alone feels a constant load m g against its velocity's direction after the first
  // step, so v(t) = -g (1 - alpha) t after n steps of symplectic Euler (the first step starts
  // at v = 0, sign 0: the full g), to round-off. This slowed fall is why the damping is for bed
  // preparation only.
  for (double alpha : {0.0, 0.3}) {
    Disks d;
    d.add(0.05, 0.05, 1.5e-3, 2230);
    DemConfig cfg;
    cfg.gravity = {0, -9.81};
    cfg.local_damping = alpha;
    DemSolver s(d, cfg);
    const double dt = 1e-5;
    const int n = 1000;
    for (int k = 0; k < n; ++k) s.step(dt);
    const double expect = -9.81 * dt - 9.81 * (1 - alpha) * dt * (n - 1);
    CHECK(d.vy[0] == Approx(expect).epsilon(1e-12));
    CHECK(d.vx[0] == 0.0);
  }
}

TEST_CASE("a damped or stably capped deposition settles in fewer steps into an equally tight bed",
          "[validation]") {
  // Same checks as the undamped bed above (count within 25 % of packing 0.82, overlaps < 5 % R,
  // centres below the target height), for two ways to bring the bed to rest sooner:
  //  - local damping alpha = 0.3 (DemConfig::local_damping);
  //  - viscous caps at 0.25 of the one-step caps (ContactParams::viscous_cap): no over-correction
  //    of grains with several contacts (contact_law.hpp), the spring kt holds the static load.
  // Both change how the bed comes to rest, not what a resting bed is.
  for (int variant : {0, 1}) {
    BedSpec spec = small_spec(7);
    if (variant == 0) spec.local_damping = 0.3;
    else spec.contact.viscous_cap = 0.25;
    const Bed bed = build_bed(spec);
    const Bed& plain = small_bed();
    INFO((variant == 0 ? "damped" : "capped") << " steps " << bed.steps << ", plain " << plain.steps);
    CHECK(bed.steps < plain.steps);
    const Disks& d = bed.disks;
    const double n_est = 0.82 * 0.06 * 0.03 / (0.25 * M_PI * (9e-6 + 1.44e-6 / 12));
    CHECK(std::abs(d.size() / n_est - 1) < 0.25);
    double max_ratio = 0;
    for (std::size_t i = 0; i < d.size(); ++i) CHECK(d.y[i] <= 0.03 + 0.1 * 3e-3);
    for (const Pair& p : brute_force_pairs(d.x, d.y, d.r, 0.0)) {
      const double dist = std::hypot(d.x[p.j] - d.x[p.i], d.y[p.j] - d.y[p.i]);
      max_ratio = std::max(max_ratio, (d.r[p.i] + d.r[p.j] - dist) / std::min(d.r[p.i], d.r[p.j]));
    }
    CHECK(max_ratio < 0.05);
    CHECK(bed.final_max_speed < 0.01 * std::sqrt(9.81 * 3e-3));
  }
}
