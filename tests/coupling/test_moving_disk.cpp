// A disk translated at constant speed between two walls at low Re (moving Bouzidi links,
// Wen 2014 momentum exchange, refill and Aidun bookkeeping), compared with the Faxen 1946 /
// Happel & Brenner drag F/(mu U) (docs/references.md §4: F/(mu U) = 29.16 at a/L = 0.3; ~1-3 %
// expected at a >= 8 cells). Here a = 8 cells, L = 27 cells (a/L = 0.296), Re = 2aU/nu = 0.096,
// closed box 10 L long (far field at rest, as in Faxen's problem).
// Tolerances: |F/F_Faxen - 1| < 3 % in both frames; Galilean check: the disk at rest in a
// stream at -U with the walls moving at -U gives the same force within 1 %; force time series
// of the moving disk (it crosses ~12 lattice lines): std/mean < 5 %.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "harness.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"

using namespace je;
using namespace je::coupling;

namespace {

constexpr int kNx = 270, kNy = 54, kSteps = 6000, kAverage = 2000;
constexpr double kA = 8, kU = 0.002, kTau = 1.5;

lbm::CollisionParams params() {
  lbm::CollisionParams p;
  p.model = lbm::Collision::Trt;
  p.trt_lambda = 3.0 / 16.0;
  p.tau = kTau;
  return p;
}

struct Series {
  double mean = 0, std = 0;
};

Series stats(const std::vector<double>& v) {
  Series s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / v.size());
  return s;
}

// Lab frame: fluid at rest, walls at rest, disk moving at +U.
Series moving_disk() {
  lbm::Lattice<double> lat(kNx, kNy);
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  lbm::DomainBoundary<double> domain;
  domain.build(kNx, kNy, lbm::SideSpec{}, {}, nullptr);
  const auto p = params();
  const auto kernel = lbm::pick_stream_collide<double>(p);
  BodyMotion m;
  m.resize(1);
  m.x[0] = kNx / 2.0 - 6.3;
  m.y[0] = kNy / 2.0;
  m.r[0] = kA;
  m.ux[0] = kU;
  MovingGrains<double> grains(grid_of(lat), MovingGrainsOptions{});
  grains.initialise(lat, m);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces f;
  f.resize(1);
  std::vector<double> fx;
  for (int step = 0; step < kSteps; ++step) {
    domain.apply(lat, {});
    stepper.links(lat, grains, m, f);
    kernel(lat, p);
    lat.swap();
    m.x[0] += kU;
    stepper.update_solid_map(lat, grains, m);
    if (step >= kSteps - kAverage) fx.push_back(-f.fx[0]);  // drag opposes the motion
  }
  return stats(fx);
}

// Disk frame: disk at rest, fluid and walls at -U, uniform velocity inlets at both ends.
Series fixed_disk_moving_fluid() {
  lbm::Lattice<double> lat(kNx, kNy);
  lbm::init_equilibrium(lat, 1.0, -kU, 0.0);
  BodyMotion m;
  m.resize(1);
  m.x[0] = kNx / 2.0;
  m.y[0] = kNy / 2.0;
  m.r[0] = kA;
  const LinkSet links = build_fixed_disks(grid_of(lat), lat.flags(), m);
  lbm::SideSpec sides;
  sides.wall_tangential_velocity[2] = sides.wall_tangential_velocity[3] = -kU;
  lbm::InletSpec left, right;
  left.side = 0;
  right.side = 1;
  left.start = right.start = 0;
  left.end = right.end = kNy;
  left.profile = right.profile = lbm::Profile::Uniform;
  lbm::DomainBoundary<double> domain;
  domain.build(kNx, kNy, sides, {left, right}, lat.flags());
  const double peak[2] = {-kU, kU};  // into the domain is positive: out on the left, in on the right
  const auto p = params();
  const auto kernel = lbm::pick_stream_collide<double>(p);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces f;
  std::vector<double> fx;
  for (int step = 0; step < kSteps; ++step) {
    domain.apply(lat, peak);
    stepper.links(lat, links, m, f);
    kernel(lat, p);
    lat.swap();
    if (step >= kSteps - kAverage) fx.push_back(f.fx[0]);  // drag along the stream (-x): -F
  }
  for (double& v : fx) v = -v;
  return stats(fx);
}

}  // namespace

TEST_CASE("moving disk between walls: Faxen drag, Galilean invariance, smooth force",
          "[validation]") {
  const double nu = (kTau - 0.5) / 3;
  const double f_ref = test::faxen_drag_coefficient(kA / (kNy / 2.0)) * nu * kU;
  const Series lab = moving_disk();
  const Series disk = fixed_disk_moving_fluid();
  std::printf("Faxen drag F/(mu U): reference %.3f, moving disk %.3f (std/mean %.2e), fixed disk "
              "in a stream %.3f\n",
              f_ref / (nu * kU), lab.mean / (nu * kU), lab.std / lab.mean, disk.mean / (nu * kU));
  CHECK(std::abs(lab.mean / f_ref - 1) < 0.03);
  CHECK(std::abs(disk.mean / f_ref - 1) < 0.03);
  CHECK(std::abs(lab.mean / disk.mean - 1) < 0.01);
  CHECK(lab.std / lab.mean < 0.05);
}
