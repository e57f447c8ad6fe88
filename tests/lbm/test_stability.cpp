// Fast subset of the stability map (docs/stability.md): cases at the edge of what preflight
// accepts stay finite with bounded mass; still fluid in a closed box gains no energy.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "lbm_test_util.hpp"
#include "sim/lbm/guard.hpp"

using namespace je::lbm;
using je::lbm::test::Run;

namespace {

double kinetic_energy(const Lattice<double>& lat) {
  double e = 0;
  for (int y = 0; y < lat.ny(); ++y)
    for (int x = 0; x < lat.nx(); ++x) {
      double rho = 0, jx = 0, jy = 0;
      for (int q = 0; q < kQ; ++q) {
        const double f = lat.src(q)[lat.idx(x, y)];
        rho += f;
        jx += kCx[q] * f;
        jy += kCy[q] * f;
      }
      e += 0.5 * (jx * jx + jy * jy) / rho;
    }
  return e;
}

}  // namespace

TEST_CASE("Stability map, fast subset: nozzle jets at the preflight grid-Re limits",
          "[validation]") {
  // The free_jet_ci lattice (130 x 109, 11-cell Poiseuille nozzle in the top wall, outlets on
  // the other sides), tau 0.515, 4,350 steps = 0.2 s of the scene = 2.4 transit times H/U at
  // U = 0.06 (4 at U = 0.1). Each model at the grid Reynolds number preflight accepts at most
  // (sim/units/preflight.cpp): BGK 20, TRT 10, MRT with the magic s_q 10; MRT with its default
  // s_q at 20 (measured stable there, docs/stability.md; its limit 60 is not measured).
  // Pass: finite, max Mach < 0.3 (the guard's limit), total fluid mass within 0.5 % of the
  // initial mass (the box starts at rest at rho0; the jet's pressure field moves it ~0.05 %).
  struct Case {
    const char* name;
    Collision model;
    bool magic;
    double re;
  };
  const Case cases[] = {{"BGK", Collision::Bgk, false, 20},
                        {"TRT 1/4", Collision::Trt, false, 10},
                        {"MRT s_q 1.9", Collision::Mrt, false, 20},
                        {"MRT magic s_q", Collision::Mrt, true, 10}};
  const int nx = 130, ny = 109;
  for (const Case& c : cases) {
    CollisionParams p;
    p.model = c.model;
    p.tau = 0.515;
    p.trt_lambda = 0.25;
    p.magic_sq = c.magic;
    const double U = c.re * (p.tau - 0.5) / 3;
    SideSpec s;
    s.left = s.right = s.bottom = SideKind::Outlet;
    Run<double> r(nx, ny, p, s, {InletSpec{3, 59.78, 70.65, Profile::Poiseuille}});
    init_equilibrium(r.lat, 1.0, 0.0, 0.0);
    const double m0 = total_mass(r.lat);
    GuardReport g;
    for (int t = 0; t < 4350 && g.finite; ++t) {
      r.u_inlet[0] = U * (1 - std::exp(-t / 217.0));
      r.step();
      if (t % 500 == 499) g = check(r.lat);
    }
    g = check(r.lat);
    const double drift = total_mass(r.lat) / m0 - 1;
    INFO(c.name << " at grid Re " << c.re << " (U " << U << "): " << g.diagnosis()
                << ", mass drift " << drift);
    REQUIRE(g.finite);
    CHECK(g.max_mach < 0.3);
    CHECK(std::abs(drift) < 5e-3);
  }
}

TEST_CASE("Stability map, fast subset: still fluid in a closed box gains no energy",
          "[validation]") {
  // 32 x 32 box with half-way bounce-back walls, random velocity noise of amplitude 1e-3 at
  // rho0 (seeded), 2,000 steps, every model at tau 0.501, 0.51 and 0.6. Reference: a closed
  // box at rest has no energy source, so the kinetic energy can only decay (viscous and
  // ghost-mode damping). Pass: finite and E(end) < E(start), and mass conserved to 1e-12.
  for (Collision m : {Collision::Bgk, Collision::Trt, Collision::Mrt})
    for (double tau : {0.501, 0.51, 0.6}) {
      CollisionParams p;
      p.model = m;
      p.tau = tau;
      Run<double> r(32, 32, p, SideSpec{});
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1e-3, 1e-3);
      init_equilibrium(r.lat, [&](int, int, double& rho, double& ux, double& uy) {
        rho = 1;
        ux = u(rng);
        uy = u(rng);
      });
      const double e0 = kinetic_energy(r.lat), m0 = total_mass(r.lat);
      r.step(2000);
      const double e1 = kinetic_energy(r.lat), m1 = total_mass(r.lat);
      INFO("model " << int(m) << " tau " << tau << ": E " << e0 << " -> " << e1);
      REQUIRE(check(r.lat).finite);
      CHECK(e1 < e0);
      CHECK(std::abs(m1 / m0 - 1) < 1e-12);
    }
}
