// A disk settling under gravity in a closed box (moving links, refill, Aidun bookkeeping,
// gravity + buoyancy on the grain only; body_force.hpp).
// References / tolerances:
//  * terminal velocity: a plateau, |v(last 1000 steps) / v(previous 1000) - 1| < 2 %, and its
//    value within 15 % of the quasi-steady Faxen drag balance (rho_s - rho_f) pi R^2 g =
//    K(r_h / L) mu v (docs/references.md §4; the box is finite in height, so only a band).
//  * momentum: the fluid carries no gravity, so d(P_fluid + m v)/dt = (m - rho_f V) g - F_walls,
//    F_walls the momentum exchange on the (off-lattice, Bouzidi) box walls. The residual of this
//    balance over the run is < 2 % of the gravity-buoyancy impulse.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "harness.hpp"
#include "sim/coupling/body_force.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"

using namespace je;
using namespace je::coupling;

TEST_CASE("settling disk: terminal velocity and momentum balance", "[validation]") {
  const int nx = 66, ny = 130, steps = 4000;
  const double R = 7.5, factor = 0.8, rho_s = 2.0, rho_f = 1.0, g = -1e-4, tau = 1.0;
  lbm::Lattice<double> lat(nx, ny);
  lbm::init_equilibrium(lat, 1.0, 0.0, 0.0);
  const Grid grid = grid_of(lat);
  // Box walls one cell inside the domain (cells of row/column 0 and n-1 solid), so no fluid
  // cell pulls from the halo and the wall momentum exchange sees every wall link.
  std::vector<Shape> walls{half_plane_shape(grid, 1, 0, 1, 0), half_plane_shape(grid, nx - 1, 0, -1, 0),
                           half_plane_shape(grid, 0, 1, 0, 1), half_plane_shape(grid, 0, ny - 1, 0, -1)};
  const LinkSet wall_links = build_static_links(grid, lat.flags(), walls);
  BodyMotion wall_motion;
  wall_motion.resize(4);
  BodyForces wall_forces;

  const double mass = rho_s * kPi * R * R, inertia = 0.5 * mass * R * R;
  const Vec2 f_body = gravity_buoyancy(R, rho_s, rho_f, {0, g});
  BodyMotion m;
  m.resize(1);
  m.x[0] = nx / 2.0 + 0.21;
  m.y[0] = 95.3;
  m.r[0] = R * factor;
  MovingGrains<double> grains(grid, MovingGrainsOptions{});
  grains.initialise(lat, m);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  BodyForces f;
  f.resize(1);
  lbm::CollisionParams p;
  p.tau = tau;
  const auto kernel = lbm::pick_stream_collide<double>(p);

  double pfx, pfy;
  test::fluid_momentum(lat, pfx, pfy);
  const double p0y = pfy + mass * m.uy[0], p0x = pfx + mass * m.ux[0];
  double impulse_y = 0, impulse_x = 0, body_impulse = 0;
  std::vector<double> vy;
  for (int step = 0; step < steps; ++step) {
    stepper.links(lat, wall_links, wall_motion, wall_forces);
    stepper.links(lat, grains, m, f);
    kernel(lat, p);
    lat.swap();
    // DEM, one sub-step (symplectic Euler) with the held hydrodynamic force.
    m.ux[0] += (f.fx[0] + f_body.x) / mass;
    m.uy[0] += (f.fy[0] + f_body.y) / mass;
    m.omega[0] += f.tz[0] / inertia;
    m.x[0] += m.ux[0];
    m.y[0] += m.uy[0];
    stepper.update_solid_map(lat, grains, m);
    double wfx = 0, wfy = 0;
    for (std::size_t w = 0; w < 4; ++w) {
      wfx += wall_forces.fx[w];
      wfy += wall_forces.fy[w];
    }
    impulse_x += f_body.x - wfx;
    impulse_y += f_body.y - wfy;
    body_impulse += f_body.y;
    vy.push_back(m.uy[0]);
  }
  test::fluid_momentum(lat, pfx, pfy);
  const double res_y = pfy + mass * m.uy[0] - p0y - impulse_y;
  const double res_x = pfx + mass * m.ux[0] - p0x - impulse_x;
  double v_last = 0, v_prev = 0;
  for (int k = steps - 1000; k < steps; ++k) v_last += vy[k] / 1000;
  for (int k = steps - 2000; k < steps - 1000; ++k) v_prev += vy[k] / 1000;
  const double nu = (tau - 0.5) / 3;
  const double v_faxen = f_body.y / (test::faxen_drag_coefficient(R * factor / ((nx - 2) / 2.0)) * nu);
  std::printf("settling: v_terminal %.5f (previous 1000 steps %.5f, Faxen balance %.5f), momentum "
              "residual y %.3e x %.3e of impulse %.3e\n",
              v_last, v_prev, v_faxen, res_y, res_x, body_impulse);
  CHECK(std::abs(v_last / v_prev - 1) < 0.02);
  CHECK(std::abs(v_last / v_faxen - 1) < 0.15);
  CHECK(std::abs(res_y) < 0.02 * std::abs(body_impulse));
  CHECK(std::abs(res_x) < 0.02 * std::abs(body_impulse));
}
