// Shields helpers against the Soulsby & Whitehouse 1997 table of docs/references.md §8.
#include <catch2/catch.hpp>

#include "sim/probe/shields.hpp"

using namespace je::probe;

TEST_CASE("Soulsby-Whitehouse critical Shields numbers for glass beads in water", "[validation]") {
  // Reference: docs/references.md §8 table (glass beads s = 2.5, water rho = 1000, nu = 1e-6,
  // g = 9.81), values given to 2-3 significant digits: tolerance = half a unit of the last
  // printed digit (rounding).
  struct Row { double d, d_star, theta, tau, u_star_cm; };
  const Row rows[] = {{0.5e-3, 12.3, 0.031, 0.23, 1.5},
                      {1e-3, 24.5, 0.031, 0.46, 2.1},
                      {2e-3, 49, 0.039, 1.16, 3.4},
                      {3e-3, 73.5, 0.046, 2.0, 4.5}};
  const double rho = 1000, rho_s = 2500, nu = 1e-6;
  for (const Row& r : rows) {
    INFO("d = " << r.d);
    const double ds = dimensionless_grain_size(r.d, rho_s, rho, nu);
    CHECK(ds == Approx(r.d_star).margin(0.05 + 1e-3 * r.d_star));
    const double th = critical_shields_soulsby(ds);
    CHECK(th == Approx(r.theta).margin(0.0005));
    const double tau = critical_shear_stress(r.d, rho_s, rho, nu);
    CHECK(tau == Approx(r.tau).margin(r.tau < 1 ? 0.005 : (r.tau < 1.5 ? 0.005 : 0.05)));
    CHECK(100 * critical_shear_velocity(r.d, rho_s, rho, nu) == Approx(r.u_star_cm).margin(0.05));
    CHECK(shields_number(tau, r.d, rho_s, rho) == Approx(th).epsilon(1e-12));
  }
  CHECK_THROWS_AS(dimensionless_grain_size(1e-3, 900, 1000, nu), je::InputError);
}
