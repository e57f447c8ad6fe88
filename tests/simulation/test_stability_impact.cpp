// Issue 12: a grain fired at a wall. Preflight refuses a dry [[grain]] whose predicted impact
// overlap (dem::peak_impact_overlap) exceeds 1/1.2 of the DEM guard's 0.5 R
// (tests/units/test_stability_refusals.cpp); here the accepted case at the refusal's own fix
// (2.33 m/s) runs, and the overlap it reaches is the predicted one.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

TEST_CASE("a dry grain at the largest accepted speed (2.33 m/s) bounces off the wall within the prediction",
          "[validation]") {
  // R = 1.5 mm, rho_s = 2230, kn = 1.1e5, e = 0.5, 0.6 mm above the bottom wall. Reference: the
  // Kelvin-Voigt peak overlap 0.417 R (1/1.2 of the guard's 0.5 R); measured 0.408 R (the step
  // lags the peak by a fraction of a DEM step). Tolerance: between 0.9 and 1.02 of it.
  const std::string text =
      "[scene]\nname = \"dry_fast\"\neffects = [\"grains\"]\nduration = 0.01\n"
      "[domain]\nsize = [0.0184, 0.0276]\ndx = 4.6e-4\n"
      "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
      "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
      "[[grain]]\ncenter = [0.0092, 0.0021]\nradius = 1.5e-3\nvelocity = [0.0, -2.33]\n"
      "[output]\nseries = [\"energy\"]\n";
  sim::Simulation s(scene::parse_scene_text(text, "dry.toml"));
  while (!s.finished()) {
    s.step();
    s.sample_series();
  }
  s.check_health();
  double peak = 0;
  for (double v : s.series().at("energy").column("max_overlap_over_radius")) peak = std::max(peak, v);
  INFO("peak overlap " << peak << " R");
  CHECK(peak > 0.9 * 0.417);
  CHECK(peak < 1.02 * 0.417);
}
