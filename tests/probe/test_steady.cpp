// SteadyDetector: the steady-state stop's criterion on synthetic signals whose answer is known.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/core/core.hpp"
#include "sim/probe/steady.hpp"

using je::probe::SteadyDetector;

TEST_CASE("Steady stop: a decaying transient is steady once its change over the window is below tolerance",
          "[steady]") {
  // q = 1 + A exp(-t/T): the spread over the window [t - W, t] is q(t - W) - q(t) =
  // A e^(-t/T) (e^(W/T) - 1), so the detector must fire at t* = T ln(A (e^(W/T) - 1) / tol)
  // (q ~ 1 there), within one sample interval.
  const double A = 0.5, T = 2.0, W = 1.0, tol = 1e-4;
  SteadyDetector d(tol, W);
  const double dt = d.sample_interval();
  double fired = -1;
  for (double t = 0; t < 100; t += dt)
    if (d.update(t, 1 + A * std::exp(-t / T))) {
      fired = t;
      break;
    }
  const double expect = T * std::log(A * (std::exp(W / T) - 1) / tol);
  REQUIRE(fired > 0);
  CHECK(std::abs(fired - expect) <= 1.01 * dt);
  CHECK(d.steady_time() == fired);
  CHECK(d.relative_change() < tol);
}

TEST_CASE("Steady stop: an oscillation above the tolerance never becomes steady", "[steady]") {
  SteadyDetector d(1e-3, 0.5);
  bool any = false;
  for (double t = 0; t < 50; t += d.sample_interval()) any = any || d.update(t, 1 + 0.01 * std::sin(7 * t));
  CHECK_FALSE(any);
  CHECK(d.steady_time() < 0);
}

TEST_CASE("Steady stop: needs the whole window covered, a constant is steady after one window", "[steady]") {
  SteadyDetector d(1e-6, 1.0);
  double fired = -1;
  for (double t = 0; t < 5; t += d.sample_interval())
    if (d.update(t, 3.0)) {
      fired = t;
      break;
    }
  CHECK(fired == Approx(1.0).margin(d.sample_interval() * 1.01));
  CHECK_THROWS_AS(SteadyDetector(0, 1), je::InputError);
  CHECK_THROWS_AS(SteadyDetector(1e-3, 0), je::InputError);
}
