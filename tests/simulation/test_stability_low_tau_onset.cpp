// Issue 12, table case 2: erosion_onset.toml at fluid.viscosity = 1.5333e-5 (tau = 0.51, MRT,
// grid Re 18: inside MRT's limit of 60) was reported as "DEM instability: overlap/R = 3.4e9"
// with a garbage frame written first. Rerun to the end (1.5 s, 32,609 LBM steps, 2026-12-16):
// exit 0, first mover grain 258 at 0.221 s, fluid mass within -0.07 % / +0.04 % of the start,
// largest overlap 0.014 R. The fast version here: the first 0.25 s (bed generation, settling,
// the jet's arrival and the first movers), through the same guards as a run.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

TEST_CASE("erosion_onset at tau 0.51 (MRT, grid Re 18) stays stable through the first movers", "[validation]") {
  // Pass (the "Done means" 1): finite fields (the guard stage throws otherwise), fluid
  // mass drift < 0.5 %, grain overlaps < 0.1 R (the failure was overlap/R = 3.4e9).
  const auto spec = scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/erosion_onset.toml",
                                      {"fluid.viscosity=1.5333e-5", "scene.duration=0.25", "output.frames=[]"});
  sim::Simulation s(spec);
  REQUIRE(s.units().tau == Approx(0.51).epsilon(1e-4));
  const double m0 = s.total_fluid_mass();
  double drift = 0;
  while (!s.finished()) {
    s.step();
    if (s.steps() % 500 == 0) {
      drift = std::max(drift, std::abs(s.total_fluid_mass() / m0 - 1));
      s.sample_series();  // energy.csv row: the largest overlap now
    }
  }
  s.check_health();
  drift = std::max(drift, std::abs(s.total_fluid_mass() / m0 - 1));
  s.sample_series();
  double overlap = 0;
  const auto series = s.series();
  const auto ov = series.at("energy").column("max_overlap_over_radius");
  REQUIRE(ov.size() > 10);
  for (double v : ov) overlap = std::max(overlap, v);  // NaN fails the check below
  INFO("mass drift " << drift << ", largest overlap " << overlap << " R at t = " << s.time() << " s");
  CHECK(s.time() == Approx(0.25).margin(1e-4));
  CHECK(drift < 5e-3);
  CHECK(overlap < 0.1);
  for (double v : ov) CHECK(std::isfinite(v));
}
