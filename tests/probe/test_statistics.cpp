// probe statistics: least squares with standard errors, Pearson correlation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/core/core.hpp"
#include "sim/probe/statistics.hpp"

using namespace je::probe;

TEST_CASE("linear_fit recovers an exact line with zero standard errors", "[unit]") {
  // Reference: y = 2 - 3x exactly; tolerance round-off (1e-12).
  std::vector<double> x{0, 1, 2, 3, 4}, y;
  for (double v : x) y.push_back(2 - 3 * v);
  const LinearFit f = linear_fit(x, y);
  CHECK(f.n == 5);
  CHECK(f.slope == Approx(-3).epsilon(1e-12));
  CHECK(f.intercept == Approx(2).epsilon(1e-12));
  CHECK(f.se_slope == Approx(0).margin(1e-12));
  CHECK(f.r2 == Approx(1).epsilon(1e-12));
}

TEST_CASE("linear_fit standard errors match the hand computation", "[unit]") {
  // Reference: x = 0..3, y = (0, 1, 1, 3): slope 0.9, intercept -0.1, SSR = 0.7,
  // s^2 = 0.35, Sxx = 5 -> se_slope = sqrt(0.07) = 0.264575,
  // se_intercept = sqrt(0.35 (1/4 + 2.25/5)) = 0.494975. Tolerance 1e-9.
  std::vector<double> x{0, 1, 2, 3}, y{0, 1, 1, 3};
  const LinearFit f = linear_fit(x, y);
  CHECK(f.slope == Approx(0.9).epsilon(1e-12));
  CHECK(f.intercept == Approx(-0.1).epsilon(1e-12));
  CHECK(f.se_slope == Approx(std::sqrt(0.07)).epsilon(1e-9));
  CHECK(f.se_intercept == Approx(std::sqrt(0.35 * (0.25 + 0.45))).epsilon(1e-9));
}

TEST_CASE("linear_fit skips NaN pairs and rejects degenerate input", "[unit]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x{0, 1, nan, 3}, y{1, 3, 100, 7};
  const LinearFit f = linear_fit(x, y);
  CHECK(f.n == 3);
  CHECK(f.slope == Approx(2).epsilon(1e-12));
  std::vector<double> same{1, 1, 1};
  CHECK_THROWS_AS(linear_fit(same, same), je::InputError);
  std::vector<double> one{1};
  CHECK_THROWS_AS(linear_fit(one, one), je::InputError);
}

TEST_CASE("pearson of perfectly (anti)correlated inputs is +-1", "[unit]") {
  // Reference: any affine map b = alpha a + beta has r = sign(alpha); tolerance 1e-12.
  std::vector<double> a{0.3, 1.7, 2.2, 5.0, 4.1}, b, c, d{1, 2, 1, 2, 1};
  for (double v : a) {
    b.push_back(4 * v + 1);
    c.push_back(-0.5 * v + 7);
  }
  CHECK(pearson(a, b) == Approx(1).epsilon(1e-12));
  CHECK(pearson(a, c) == Approx(-1).epsilon(1e-12));
  CHECK(std::abs(pearson(a, d)) < 0.9);
  std::vector<double> k{2, 2, 2, 2, 2};
  CHECK(std::isnan(pearson(a, k)));
}
