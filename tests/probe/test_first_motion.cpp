// FirstMotionDetector on synthetic trajectories (paper Section 4, Figs. 10-11).
#include <catch2/catch.hpp>

#include <vector>

#include "sim/core/core.hpp"
#include "sim/probe/first_motion.hpp"

using namespace je::probe;

namespace {
constexpr double kD = 3e-3, kH = 0.07, kAxis = 0.13;  // paper Table 1: D_mean, H; axis mid-bed
}

TEST_CASE("creeping grains below threshold never trigger, a jumping grain does, on time", "[validation]") {
  // Reference: micro-slip creep of the regularised Coulomb law, v ~ 1e-6 m/s (header), over
  // a 10 s run moves 1e-5 m = 0.0033 D < 0.1 D: never a first mover. Grain 2 is set in motion
  // at t = 4 s and moves 1 D/s (a sub-second diameter): it crosses 0.1 D at t = 4.1 s; with
  // checks every 0.01 s it is confirmed at the 3rd check above threshold and recorded with
  // the onset time 4.10 s (+- 1 check), x/H = (0.145 - 0.13)/0.07 = 0.2143, and the inlet
  // velocity of the paper's ramp 0.45 + 0.02 t m/s at the onset (0.532 m/s). Jitter: grain 3
  // oscillates +-3e-4 D (contact overlap) and grain 4 makes one 0.2 D single-check excursion
  // (rejected by the 3-check persistence).
  std::vector<double> x0{0.11, 0.12, 0.145, 0.15, 0.16}, y0{0.08, 0.081, 0.082, 0.08, 0.079},
      d(5, kD);
  FirstMotionDetector det(x0, y0, d, kDefaultThresholdFraction, kAxis, kH);
  std::vector<double> x(5), y(5);
  bool fired = false;
  double fired_at = -1;
  for (int step = 0; step <= 1000; ++step) {
    const double t = 0.01 * step;
    x = x0;
    y = y0;
    x[0] += 1e-6 * t;                                     // creep
    y[1] -= 1e-6 * t;                                     // creep (compaction)
    if (t > 4.0) x[2] += kD * (t - 4.0);                  // set in motion at 4 s
    x[3] += (step % 2 ? 3e-4 : -3e-4) * kD;               // settling jitter
    if (step == 200) y[4] += 0.2 * kD;                    // one-off excursion
    const double u_in = 0.45 + 0.02 * t;
    if (det.update(t, x.data(), y.data(), u_in) && !fired) {
      fired = true;
      fired_at = t;
    }
  }
  REQUIRE(det.movers().size() == 1);
  const FirstMover& m = det.movers()[0];
  CHECK(m.id == 2);
  CHECK(m.t == Approx(4.10).margin(0.0101));
  CHECK(fired_at == Approx(m.t + 0.02).margin(1e-9));  // confirmed 2 checks after onset
  CHECK(m.x_over_H == Approx((0.145 - kAxis) / kH).epsilon(1e-12));
  CHECK(m.inlet_velocity == Approx(0.45 + 0.02 * m.t).epsilon(1e-12));
  CHECK(m.displacement_over_d >= 0.1);
  CHECK(m.displacement_over_d < 0.12);
  CHECK(m.x == Approx(0.145 + kD * (m.t - 4.0)).epsilon(1e-12));
}

TEST_CASE("without persistence a one-check excursion is taken for motion", "[unit]") {
  // Reference: the same 0.2 D single-check excursion at t = 2 s as above, persist_checks = 1:
  // it IS recorded (id 0, t = 2.00 s), which is why the default asks for 3 checks.
  std::vector<double> x0{0.1}, y0{0.08}, d{kD};
  FirstMotionDetector det(x0, y0, d, kDefaultThresholdFraction, kAxis, kH, 5, 1);
  for (int step = 0; step <= 400; ++step) {
    double y = y0[0] + (step == 200 ? 0.2 * kD : 0.0);
    det.update(0.01 * step, x0.data(), &y, 0.5);
  }
  REQUIRE(det.movers().size() == 1);
  CHECK(det.movers()[0].t == Approx(2.0).margin(1e-9));
}

TEST_CASE("first movers are recorded in onset order and capped at keep_first_n", "[unit]") {
  // Reference: grains start moving at t = 1.0, 0.5, 2.0, 1.5 s (ids 0..3), persistence 1:
  // records ids 1, 0, 3 in that order with keep_first_n = 3, then ignores grain 2.
  std::vector<double> x0{0, 0.01, 0.02, 0.03}, y0(4, 0.0), d(4, kD), start{1.0, 0.5, 2.0, 1.5};
  FirstMotionDetector det(x0, y0, d, 0.1, 0.015, kH, 3, 1);
  std::vector<double> x(4), y(4, 0.0);
  for (int s = 0; s <= 300; ++s) {
    const double t = 0.01 * s;
    for (int i = 0; i < 4; ++i) x[i] = x0[i] + (t >= start[i] ? kD : 0.0);
    det.update(t, x.data(), y.data(), 0.6);
  }
  REQUIRE(det.movers().size() == 3);
  CHECK(det.done());
  CHECK(det.movers()[0].id == 1);
  CHECK(det.movers()[1].id == 0);
  CHECK(det.movers()[2].id == 3);
  CHECK(det.movers()[0].t == Approx(0.5).margin(1e-9));
  CHECK(det.movers()[0].x_over_H == Approx((0.01 - 0.015) / kH).epsilon(1e-12));
}

TEST_CASE("first-motion detector rejects bad input", "[unit]") {
  std::vector<double> a{0, 1}, b{0}, d{kD, 0};
  CHECK_THROWS_AS(FirstMotionDetector(a, b, a, 0.1, 0, kH), je::InputError);
  CHECK_THROWS_AS(FirstMotionDetector(a, a, d, 0.1, 0, kH), je::InputError);
  std::vector<double> dd{kD, kD};
  CHECK_THROWS_AS(FirstMotionDetector(a, a, dd, 0.0, 0, kH), je::InputError);
  CHECK_THROWS_AS(FirstMotionDetector(a, a, dd, 0.1, 0, 0.0), je::InputError);
}
