// The moving grains' compiled links (GrainLink, fill_grains) against the general link fill, and
// the determinism of a coupled moving bed across thread counts.
//  * Compiled fill: same Bouzidi (Bouzidi, Firdaouss & Lallemand 2001) and simple bounce-back
//    formulas and the same Wen et al. 2014 (J. Comput. Phys. 266:161) momentum exchange with the
//    grain's own reference density as wall_fill.hpp's general fill over grains.links(); only the
//    coefficients are written with one division (1/(2q) f instead of f/(2q)), so ghosts and
//    forces must agree to round-off: 1e-13 (double), 1e-5 relative (float).
//  * Threads: per-grain work writes per-grain buffers and the shared solid map is changed
//    serially in grain order, so a coupled run (DEM, solid map, links, refill, bookkeeping)
//    must give the same bits at 1 and 2 threads, with the parallel paths taken (> 64 grains
//    rebuilt in an update with parallel_grains = 64, > 4096 links).
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "harness.hpp"
#include "sim/coupling/body_force.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/dem/contact_params.hpp"
#include "sim/dem/dem_solver.hpp"

using namespace je;
using namespace je::coupling;

namespace {

template <class T>
void compare_fills(WallScheme scheme, bool periodic, double tol) {
  const int nx = 64, ny = 40;
  lbm::Lattice<T> lat(nx, ny);
  lbm::init_equilibrium(lat, 1.0, 0.02, -0.01);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 0; q < lbm::kQ; ++q)
    for (std::size_t c = 0; c < lat.cells_with_halo(); ++c) lat.src(q)[c] *= T(1 + 0.05 * u(rng));
  BodyMotion m;
  m.resize(7);
  // free, touching each other, across the periodic edge (or cut by the closed edge), tiny
  const double xs[7] = {10.3, 16.1, 30.0, 63.2, 45.5, 52.4, 24.0};
  const double ys[7] = {10.2, 12.9, 30.4, 20.0, 6.1, 9.3, 22.0};
  const double rs[7] = {3.3, 2.9, 5.7, 4.1, 2.2, 3.6, 0.9};
  for (int b = 0; b < 7; ++b) {
    m.x[b] = xs[b];
    m.y[b] = ys[b];
    m.r[b] = rs[b];
    m.ux[b] = 0.01 * u(rng);
    m.uy[b] = 0.01 * u(rng);
    m.omega[b] = 0.003 * u(rng);
  }
  MovingGrains<T> grains(Grid{nx, ny, periodic, false}, MovingGrainsOptions{});
  grains.initialise(lat, m);
  int kinds[3] = {0, 0, 0};
  for (const auto& v : grains.grain_links())
    for (const GrainLink& l : v) ++kinds[l.kind];
  CHECK(kinds[0] > 0);
  CHECK(kinds[1] > 0);
  CHECK(kinds[2] > 0);
  REQUIRE(grains.links().size() == grains.n_links());

  lbm::Lattice<T> ref = lat;
  BodyForces fa, fb;
  pick_wall_fill<T>(scheme)(ref, grains.links(), m, fa);
  pick_grain_fill<T>(scheme)(lat, grains.grid(), grains.grain_links(), grains.n_links(), m, fb);
  double worst = 0;
  for (int q = 0; q < lbm::kQ; ++q)
    for (std::size_t c = 0; c < lat.cells_with_halo(); ++c)
      worst = std::max(worst, std::abs(double(lat.src(q)[c]) - double(ref.src(q)[c])) /
                                  std::max(1e-3, std::abs(double(ref.src(q)[c]))));
  double fworst = 0, fscale = 0;
  for (int b = 0; b < 7; ++b) {
    fscale = std::max({fscale, std::abs(fa.fx[b]), std::abs(fa.fy[b]), std::abs(fa.tz[b])});
    fworst = std::max({fworst, std::abs(fa.fx[b] - fb.fx[b]), std::abs(fa.fy[b] - fb.fy[b]),
                       std::abs(fa.tz[b] - fb.tz[b])});
  }
  CHECK(fscale > 1e-4);  // the comparison is not between zeros
  CHECK(worst <= tol);
  CHECK(fworst <= tol * fscale);
}

struct Run {
  std::vector<double> x0, x, y, omega, fx, fy, tz;
  std::vector<double> f;  // all populations at the end
  std::size_t max_rebuilt = 0, links = 0;
};

// Grains in a box of fluid, released with random velocities under their buoyant weight: every
// stage of the coupled step (DEM sub-cycles, solid map with covers/releases/refill, links,
// bookkeeping) with many grains rebuilt per update.
Run coupled_bed(int threads) {
  omp_set_num_threads(threads);
  constexpr double kDx = 4.6e-4, kDt = 4.6e-5, kRhoF = 847.0, kRhoS = 2230.0, kNu = 5e-5;
  const int cols = 24, rows = 8, nx = cols * 8, ny = rows * 8 + 8;
  LatticeScale s;
  s.dx = kDx;
  s.dt = kDt;
  s.rho0 = kRhoF;
  dem::Disks disks;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double R = (1.4 + 0.2 * u(rng)) * 1e-3;
      const std::size_t k = disks.add((i * 8 + 4 + 0.5 * u(rng)) * kDx, (j * 8 + 5 + 0.5 * u(rng)) * kDx, R, kRhoS);
      disks.vx[k] = 0.1 * u(rng);  // m/s (lattice speed 10 m/s: up to 0.01 cells per step)
      disks.vy[k] = 0.1 * u(rng);
    }
  const std::size_t n = disks.size();
  dem::DemConfig cfg;
  cfg.grain.kn = 1.1e5;
  cfg.grain.ks = 1.1e5;
  cfg.grain.mu = 0.3;
  cfg.grain.has_shear = true;
  cfg.grain.damping_ratio = dem::damping_ratio_for_restitution(0.5);
  cfg.wall = cfg.grain;
  cfg.walls = dem::Walls::box(nx * kDx, ny * kDx, true, true, true, true);
  dem::DemSolver dem(disks, cfg);
  std::vector<double> body_fx(n, 0.0), body_fy(n, 0.0);
  add_gravity_buoyancy(disks.r, kRhoS, kRhoF, {0, -9.81}, body_fx, body_fy);

  lbm::Lattice<double> lat(nx, ny);
  lbm::DomainBoundary<double> domain;
  domain.build(nx, ny, lbm::SideSpec{}, {}, lat.flags());
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  lbm::CollisionParams p;
  p.model = lbm::Collision::Mrt;
  p.tau = 0.5 + 3.0 * kNu * kDt / (kDx * kDx);
  const auto kernel = lbm::pick_stream_collide<double>(p);
  BodyMotion motion;
  motion.assign(disks.view(), s, 0.8);
  MovingGrainsOptions opt;
  opt.scale = s;
  opt.parallel_grains = 64;  // the parallel per-grain passes are the ones under test
  MovingGrains<double> grains(grid_of(lat), opt);
  grains.initialise(lat, motion);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces forces;
  forces.resize(n);
  Run r;
  r.links = grains.n_links();
  r.x0 = disks.x;
  for (int step = 0; step < 60; ++step) {
    domain.apply(lat, {});
    forces.zero();
    stepper.links(lat, grains, motion, forces);
    forces.write_si(disks.loads(), s);
    for (std::size_t i = 0; i < n; ++i) {
      r.fx.push_back(forces.fx[i]);
      r.fy.push_back(forces.fy[i]);
      r.tz.push_back(forces.tz[i]);
    }
    kernel(lat, p);
    lat.swap();
    for (std::size_t i = 0; i < n; ++i) {
      disks.fx_ext[i] += body_fx[i];
      disks.fy_ext[i] += body_fy[i];
    }
    for (int k = 0; k < 2; ++k) dem.step(kDt / 2);
    motion.assign(disks.view(), s, 0.8);
    stepper.update_solid_map(lat, grains, motion);
    r.max_rebuilt = std::max(r.max_rebuilt, grains.rebuilt_last_update());
  }
  r.x = disks.x;
  r.y = disks.y;
  r.omega = disks.omega;
  for (int q = 0; q < lbm::kQ; ++q) r.f.insert(r.f.end(), lat.src(q), lat.src(q) + lat.cells_with_halo());
  return r;
}

}  // namespace

TEST_CASE("compiled grain fill equals the general fill (Bouzidi, simple, double, float)",
          "[unit][coupling]") {
  compare_fills<double>(WallScheme::Bouzidi, false, 1e-13);
  compare_fills<double>(WallScheme::Bouzidi, true, 1e-13);
  compare_fills<double>(WallScheme::Simple, false, 1e-13);
  compare_fills<float>(WallScheme::Bouzidi, false, 1e-5);
  compare_fills<float>(WallScheme::Simple, true, 1e-5);
}

TEST_CASE("coupled moving bed: same bits at 1 and 2 threads", "[coupling][bed]") {
  const int saved = omp_get_max_threads();
  const Run a = coupled_bed(1), b = coupled_bed(2);
  omp_set_num_threads(saved);
  std::printf("moving bed, 192 grains, 60 steps: %zu links, up to %zu grains rebuilt per update\n",
              a.links, a.max_rebuilt);
  CHECK(a.links > 4096);        // the fill's parallel path
  CHECK(a.max_rebuilt > 64);    // the solid map's parallel path (opt.parallel_grains)
  CHECK(a.x == b.x);            // exact equality: bits
  CHECK(a.y == b.y);
  CHECK(a.omega == b.omega);
  CHECK(a.fx == b.fx);
  CHECK(a.fy == b.fy);
  CHECK(a.tz == b.tz);
  CHECK(a.f == b.f);
  double moved = 0;  // the grains did move across cells (covers, releases, refills)
  for (std::size_t i = 0; i < a.x.size(); ++i) moved = std::max(moved, std::abs(a.x[i] - a.x0[i]));
  CHECK(moved > 0.3 * 4.6e-4);  // m: 0.3 cells
}
