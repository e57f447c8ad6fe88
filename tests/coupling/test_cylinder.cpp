// Drag on a fixed cylinder in a channel: Schaefer & Turek 1996, case 2D-1 (Re 20,
// c_D = 5.57953523384 high-accuracy value; docs/references.md §4). Channel 2.2 x 0.41, D = 0.1 at
// (0.2, 0.2), parabolic inflow U_max = 1.5 U_mean, outflow. Run at D = 10 and D = 20 cells
// with Bouzidi and simple bounce-back; TRT Lambda = 3/16 (wall position independent of tau).
// Tolerances: Bouzidi within 3 % at D = 10 and 1.5 % at D = 20 (measured +0.5 % and 0.0 %;
// simple BB +1.9 % and +0.9 %), and at each resolution Bouzidi closer to the reference than simple bounce-back.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "harness.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"

using namespace je;
using namespace je::coupling;

namespace {

constexpr double kCdRef = 5.57953523384;

double cylinder_cd(int d_cells, WallScheme scheme) {
  const double scale = d_cells / 0.1;  // cells per metre of the benchmark
  const int nx = int(std::lround(2.2 * scale)), ny = int(std::lround(0.41 * scale));
  const double u_max = 0.15, u_mean = u_max / 1.5;
  lbm::CollisionParams p;
  p.model = lbm::Collision::Trt;
  p.trt_lambda = 3.0 / 16.0;
  p.tau = 0.5 + 3.0 * u_mean * d_cells / 20.0;  // Re = U_mean D / nu = 20
  lbm::Lattice<double> lat(nx, ny);
  const double H = ny;
  lbm::init_equilibrium(lat, [&](int, int y, double& rho, double& ux, double& uy) {
    const double s = (y + 0.5) / H;
    rho = 1;
    ux = 4 * u_max * s * (1 - s);
    uy = 0;
  });
  BodyMotion m;
  m.resize(1);
  m.x[0] = 0.2 * scale;
  m.y[0] = 0.2 * scale;
  m.r[0] = 0.5 * d_cells;
  const LinkSet links = build_fixed_disks(grid_of(lat), lat.flags(), m);
  lbm::SideSpec sides;
  sides.right = lbm::SideKind::Outlet;
  lbm::InletSpec inlet;
  inlet.side = 0;
  inlet.start = 0;
  inlet.end = ny;
  lbm::DomainBoundary<double> domain;
  domain.build(nx, ny, sides, {inlet}, lat.flags());
  const auto kernel = lbm::pick_stream_collide<double>(p);
  CoupledStepper<double> stepper(scheme);
  BodyForces f;
  const double peak[1] = {u_max};
  // Steady state: c_D averaged over windows of 250 steps (the channel rings acoustically);
  // stop when two successive window means agree to 3e-4 relative.
  double cd = 0, cd_prev = 1e9, sum = 0;
  const int window = 250, max_steps = 30000;
  for (int step = 1; step <= max_steps; ++step) {
    domain.apply(lat, peak);
    stepper.links(lat, links, m, f);
    kernel(lat, p);
    lat.swap();
    sum += 2 * f.fx[0] / (u_mean * u_mean * d_cells);
    if (step % window == 0) {
      cd = sum / window;
      sum = 0;
      if (std::abs(cd - cd_prev) < 3e-4 * cd) break;
      cd_prev = cd;
    }
  }
  return cd;
}

}  // namespace

void check_resolution(int d_cells, double bouzidi_tolerance) {
  const double cd_b = cylinder_cd(d_cells, WallScheme::Bouzidi);
  const double cd_s = cylinder_cd(d_cells, WallScheme::Simple);
  const double eb = cd_b / kCdRef - 1, es = cd_s / kCdRef - 1;
  std::printf("Schaefer-Turek 2D-1 D = %d cells: Bouzidi c_D = %.4f (%+.2f %%), simple BB c_D = "
              "%.4f (%+.2f %%)\n", d_cells, cd_b, 100 * eb, cd_s, 100 * es);
  CHECK(std::abs(eb) < bouzidi_tolerance);
  CHECK(std::abs(eb) < std::abs(es));
}

TEST_CASE("Schaefer-Turek 2D-1 cylinder drag, D = 10 cells: Bouzidi beats simple BB",
          "[validation]") {
  check_resolution(10, 0.03);
}

TEST_CASE("Schaefer-Turek 2D-1 cylinder drag, D = 20 cells: Bouzidi beats simple BB",
          "[validation][slow]") {
  check_resolution(20, 0.015);
}
