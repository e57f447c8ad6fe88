// Grains at rest on walls and on each other (erosion_onset failure, step ~400: "local Mach
// number 0.35 at cell (90, 0)"). Two root causes, each with its own test here:
//  1. Reference pressure: the momentum exchange summed rho0 c_s^2 = 1/3 over the wetted part of
//     a grain whose cells touch the domain edge or another grain's cells: a force of ~0.05-1.7
//     lattice units (10^2-10^4 x the buoyant weight) on grains at rest in still fluid.
//  2. Odd-even instability: a grain resting on a wall leaves a 1-cell fluid gap between two
//     bounce-back surfaces whose populations bounce with a 2-step period (an undamped lattice
//     mode); with the raw end-of-cycle velocity in the links, grain velocity and gap force
//     alternate sign each step and grow (force response ~10^4 x U at the Nyquist frequency vs
//     ~60 x U in the bulk). The links now see the two-cycle mean velocity (zero at Nyquist).
// Plus the incremental solid map (only grains that moved or whose surroundings changed are
// rebuilt): it must give the same flags and links as a from-scratch build.
// Set-up in the units of assets/scenes/erosion_onset.toml (dx 4.6e-4 m, lattice speed 10 m/s,
// MRT tau 0.5326, Bouzidi, rho_s 2230, rho_f 847, kn 1.1e5, 2 DEM sub-cycles, r_h = 0.8 R).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

#include "harness.hpp"
#include "sim/coupling/body_force.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"
#include "sim/dem/contact_params.hpp"
#include "sim/dem/dem_solver.hpp"

using namespace je;
using namespace je::coupling;

namespace {

constexpr double kDx = 4.6e-4, kDt = 4.6e-5, kRhoF = 847.0, kRhoS = 2230.0, kNu = 5e-5;
constexpr double kHydraulic = 0.8;

lbm::CollisionParams scene_collision() {
  lbm::CollisionParams p;
  p.model = lbm::Collision::Mrt;
  p.tau = 0.5 + 3.0 * kNu * kDt / (kDx * kDx);  // 0.5326
  return p;
}

struct MaxFluid {
  double speed = 0;
  bool finite = true;
};

template <class T>
MaxFluid fluid_speed(const lbm::Lattice<T>& lat) {
  MaxFluid r;
  for (int y = 0; y < lat.ny(); ++y)
    for (int x = 0; x < lat.nx(); ++x) {
      const std::size_t c = lat.idx(x, y);
      if (lat.flags()[c] != lbm::kFluid) continue;
      double rho = 0, jx = 0, jy = 0;
      for (int i = 0; i < lbm::kQ; ++i) {
        const double f = lat.src(i)[c];
        rho += f;
        jx += lbm::kCx[i] * f;
        jy += lbm::kCy[i] * f;
      }
      if (!std::isfinite(rho) || !std::isfinite(jx) || !std::isfinite(jy)) r.finite = false;
      else r.speed = std::max(r.speed, std::hypot(jx, jy) / rho);
    }
  return r;
}

}  // namespace

TEST_CASE("partly dry grains at rest feel no reference pressure", "[coupling][bed]") {
  // Uniform fluid at rest at density 1 and 1.2 (a closed box fed by an inlet fills up): a grain
  // whose cells touch the right domain edge, two grains whose cells touch each other, one
  // grain free. Every force must vanish (round-off), whatever the density level.
  for (const double rho : {1.0, 1.2}) {
    const int nx = 40, ny = 20;
    lbm::Lattice<double> lat(nx, ny);
    lbm::init_equilibrium(lat, rho, 0.0, 0.0);
    BodyMotion m;
    m.resize(4);
    const double xs[4] = {nx - 2.1, 10.0, 15.3, 25.0}, ys[4] = {10.0, 10.0, 10.2, 10.4};
    for (int b = 0; b < 4; ++b) {
      m.x[b] = xs[b];
      m.y[b] = ys[b];
      m.r[b] = 2.7;
    }
    MovingGrains<double> grains(grid_of(lat), MovingGrainsOptions{});
    grains.initialise(lat, m);
    CoupledStepper<double> stepper(WallScheme::Bouzidi);
    BodyForces f;
    f.resize(4);
    stepper.links(lat, grains, m, f);
    for (int b = 0; b < 4; ++b) {
      INFO("rho " << rho << " grain " << b << " F = (" << f.fx[b] << ", " << f.fy[b] << ")");
      CHECK(std::abs(f.fx[b]) < 1e-12);
      CHECK(std::abs(f.fy[b]) < 1e-12);
      CHECK(std::abs(f.tz[b]) < 1e-11);
    }
    CHECK(grains.warnings().size() == 1);  // the grain cut by the right edge
  }
}

TEST_CASE("grain velocity alternating each step does not pump a wall gap", "[coupling][bed]") {
  // A grain 0.5 cell above the bottom wall (as a grain of the bed resting on it): the links see
  // the mean of the last two end-of-cycle velocities, so an odd-even velocity (the unstable
  // mode of the explicit coupling) puts no momentum into the 1-cell gap. With the raw velocity
  // the force grows secularly (~10^4 x U after 1500 steps).
  const int nx = 40, ny = 30;
  lbm::Lattice<double> lat(nx, ny);
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  lbm::DomainBoundary<double> domain;
  domain.build(nx, ny, lbm::SideSpec{}, {}, lat.flags());
  const auto p = scene_collision();
  const auto kernel = lbm::pick_stream_collide<double>(p);
  BodyMotion m;
  m.resize(1);
  m.x[0] = 20.2;
  m.y[0] = 2.68;
  m.r[0] = 2.16;
  MovingGrains<double> grains(grid_of(lat), MovingGrainsOptions{});
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces f;
  f.resize(1);
  const double U = 1e-4;
  m.uy[0] = U;  // the velocity before the first cycle
  grains.initialise(lat, m);
  double f_first = 0, f_late = 0, uw_max = 0;
  for (int s = 0; s < 1500; ++s) {
    domain.apply(lat, {});
    stepper.links(lat, grains, m, f);
    double& f_ref = s < 10 ? f_first : f_late;
    f_ref = std::max(f_ref, std::hypot(f.fx[0], f.fy[0]));
    kernel(lat, p);
    lat.swap();
    m.uy[0] = (s % 2 ? U : -U);  // position held: the wall term alone
    stepper.update_solid_map(lat, grains, m);
    uw_max = std::max(uw_max, std::abs(grains.wall_motion(m).uy[0]));
  }
  std::printf("odd-even grain velocity %.1e next to a wall: max |F| first 10 steps %.3e, steps "
              "10-1500 %.3e\n", U, f_first, f_late);
  CHECK(uw_max == 0.0);
  // The first step (wall velocity U) excites the gap mode once; it must not grow after that.
  CHECK(f_late <= f_first);
}

TEST_CASE("bed grains resting on the wall and each other stay at rest in still fluid",
          "[coupling][bed][validation]") {
  // Five grains on the bottom wall: two touching each other (a 1-cell gap between their
  // hydraulic disks), one in each bottom corner (cells against the domain edges), one free; DEM
  // contacts with the walls and each other, buoyant weight on
  // the grains only (the fluid carries no gravity). 2000 coupled steps in still fluid: the
  // fluid must stay finite and nearly still, the grains at rest, the hydrodynamic forces a
  // small fraction of the buoyant weight.
  const int nx = 48, ny = 28;
  LatticeScale s;
  s.dx = kDx;
  s.dt = kDt;
  s.rho0 = kRhoF;
  // The DEM box as in the scene: its right wall 0.43 cell beyond the lattice edge (lx / dx =
  // 130.43 there), so a grain against it is cut by the edge (cells next to the halo).
  const double lx = (nx + 0.43) * kDx, ly = ny * kDx;
  dem::Disks disks;
  const double R[5] = {1.25e-3, 1.35e-3, 1.2e-3, 1.0e-3, 1.4e-3};
  disks.add(0.008, R[0], R[0], kRhoS);
  disks.add(0.008 + R[0] + R[1], R[1], R[1], kRhoS);  // touching grain 0
  disks.add(lx - R[2], R[2], R[2], kRhoS);             // in the bottom-right corner
  disks.add(R[3], R[3], R[3], kRhoS);  // bottom-left corner; 0.2 R < dx / 2: cells in row 0
  disks.add(0.015, R[4] + 1e-5, R[4], kRhoS);          // just above the wall, settles onto it
  const std::size_t n = disks.size();

  dem::DemConfig cfg;
  cfg.grain.kn = 1.1e5;
  cfg.grain.ks = 1.1e5;
  cfg.grain.mu = 0.3;
  cfg.grain.has_shear = true;
  cfg.grain.mu_roll = 0.1;
  cfg.grain.k_roll = 1.1e4;
  cfg.grain.has_rolling = true;
  cfg.grain.damping_ratio = dem::damping_ratio_for_restitution(0.5);
  cfg.wall = cfg.grain;
  cfg.walls = dem::Walls::box(lx, ly, true, true, true, true);
  dem::DemSolver dem(disks, cfg);
  const int n_sub = 2;
  const double dt_dem = kDt / n_sub;
  std::vector<double> body_fx(n, 0.0), body_fy(n, 0.0), weight(n);
  add_gravity_buoyancy(disks.r, kRhoS, kRhoF, {0, -9.81}, body_fx, body_fy);
  for (std::size_t i = 0; i < n; ++i) weight[i] = std::abs(body_fy[i]);
  // Settle (DEM only) for 0.04 s, then start at rest, as the simulation does.
  for (int k = 0; k < 1740; ++k) {
    disks.clear_loads();
    for (std::size_t i = 0; i < n; ++i) {
      disks.fx_ext[i] = body_fx[i];
      disks.fy_ext[i] = body_fy[i];
    }
    dem.step(dt_dem);
  }
  for (std::size_t i = 0; i < n; ++i) disks.vx[i] = disks.vy[i] = disks.omega[i] = 0;
  dem.invalidate_neighbours();
  const std::vector<double> x0 = disks.x, y0 = disks.y;

  lbm::Lattice<double> lat(nx, ny);
  lbm::DomainBoundary<double> domain;
  domain.build(nx, ny, lbm::SideSpec{}, {}, lat.flags());
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  const auto p = scene_collision();
  const auto kernel = lbm::pick_stream_collide<double>(p);
  BodyMotion motion;
  motion.assign(disks.view(), s, kHydraulic);
  MovingGrainsOptions opt;
  opt.scale = s;
  MovingGrains<double> grains(grid_of(lat), opt);
  grains.initialise(lat, motion);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces forces;
  forces.resize(n);

  double f_ratio = 0, v_max = 0, u_max = 0;
  bool finite = true;
  for (int step = 0; step < 2000; ++step) {
    domain.apply(lat, {});
    stepper.links(lat, grains, motion, forces);
    forces.write_si(disks.loads(), s);
    for (std::size_t i = 0; i < n; ++i)
      f_ratio = std::max(f_ratio, std::hypot(disks.fx_ext[i], disks.fy_ext[i]) / weight[i]);
    kernel(lat, p);
    lat.swap();
    for (std::size_t i = 0; i < n; ++i) {
      disks.fx_ext[i] += body_fx[i];
      disks.fy_ext[i] += body_fy[i];
    }
    for (int k = 0; k < n_sub; ++k) dem.step(dt_dem);
    motion.assign(disks.view(), s, kHydraulic);
    stepper.update_solid_map(lat, grains, motion);
    v_max = std::max(v_max, dem::max_speed(disks));
    if (step % 100 == 99) {
      const MaxFluid mf = fluid_speed(lat);
      finite = finite && mf.finite;
      u_max = std::max(u_max, mf.speed);
    }
  }
  double disp = 0;
  for (std::size_t i = 0; i < n; ++i)
    disp = std::max(disp, std::hypot(disks.x[i] - x0[i], disks.y[i] - y0[i]) / disks.r[i]);
  std::printf("resting bed, 2000 steps: max |F_hydro| / buoyant weight %.3g, max grain speed "
              "%.3g m/s, max displacement %.3g R, max fluid speed %.3g m/s\n",
              f_ratio, v_max, disp, s.velocity_si(u_max));
  CHECK(finite);
  CHECK(f_ratio < 0.5);
  CHECK(v_max < 1e-3);                   // m/s (lattice speed 10 m/s)
  CHECK(disp < 0.01);                    // fraction of R
  CHECK(s.velocity_si(u_max) < 1e-3);    // m/s
}

TEST_CASE("incremental solid map equals a from-scratch build", "[coupling][bed]") {
  // Grains at rest, one passing close by them (cells change state next to the resting ones,
  // cells handed over), one creeping below the relink tolerance. After every update the flags
  // and links must equal those of a fresh MovingGrains built at the same positions (link
  // fractions within the tolerance), and only the grains concerned may have been rebuilt.
  const int nx = 60, ny = 30;
  lbm::Lattice<double> lat(nx, ny);
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  BodyMotion m;
  m.resize(5);
  const double xs[5] = {12.0, 18.4, 30.0, 52.0, 8.0}, ys[5] = {10.0, 10.3, 10.0, 24.0, 14.6};
  for (int b = 0; b < 5; ++b) {
    m.x[b] = xs[b];
    m.y[b] = ys[b];
    m.r[b] = 2.6;
  }
  // Grain 4 passes over grains 0, 1, 2 (hydraulic disks overlapping by up to a cell: cells
  // change state next to them); grain 3 creeps below the tolerance. Resting grains have the
  // lower indices: a cell inside two disks belongs to the lower one in a fresh build, and to
  // the one that had it first incrementally, which is then the same grain.
  MovingGrainsOptions opt;
  MovingGrains<double> grains(grid_of(lat), opt);
  grains.initialise(lat, m);
  int too_many = 0;
  for (int step = 0; step < 420; ++step) {
    m.x[4] += 0.09;
    m.y[4] = 14.6 - 0.4 * std::sin(0.05 * step);
    m.ux[4] = 0.09;
    m.x[3] += 2e-6;
    grains.update(lat, m);
    std::size_t near = 1;
    for (int b = 0; b < 4; ++b)
      near += std::hypot(m.x[b] - m.x[4], m.y[b] - m.y[4]) < m.r[b] + m.r[4] + 5;
    too_many += grains.rebuilt_last_update() > near;
    CHECK(grains.rebuilt_last_update() >= 1);

    lbm::Lattice<double> ref(nx, ny);
    lbm::init_equilibrium(ref, 1.0, 0.0, 0.0);
    MovingGrains<double> fresh(grid_of(ref), opt);
    fresh.initialise(ref, m);
    int flag_diff = 0;
    for (std::size_t c = 0; c < lat.cells_with_halo(); ++c) flag_diff += lat.flags()[c] != ref.flags()[c];
    REQUIRE(flag_diff == 0);
    auto key = [](const Link& l) { return std::make_tuple(l.body, l.cell, l.q); };
    std::vector<Link> a = grains.links().links, b = fresh.links().links;
    auto less = [&](const Link& u, const Link& v) { return key(u) < key(v); };
    std::sort(a.begin(), a.end(), less);
    std::sort(b.begin(), b.end(), less);
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      REQUIRE(key(a[k]) == key(b[k]));
      REQUIRE(a[k].second_fluid == b[k].second_fluid);
      // The wall point of the kept link lies within the tolerance of the true surface.
      const Link& l = a[k];
      const double xb = (l.cell % (nx + 2)) - 0.5 + l.delta * lbm::kCx[l.q];
      const double yb = (l.cell / (nx + 2)) - 0.5 + l.delta * lbm::kCy[l.q];
      const double off = std::abs(std::hypot(xb - m.x[l.body], yb - m.y[l.body]) - m.r[l.body]);
      REQUIRE(off <= opt.relink_tolerance + 1e-5);  // + float delta
    }
  }
  // Only the passing grain and the grains next to it are rebuilt (never the creeping one).
  CHECK(too_many == 0);
}
