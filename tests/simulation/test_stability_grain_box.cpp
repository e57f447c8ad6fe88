// Regression for a tiny coupled grain in a closed box of still fluid (issue 12, defect 14):
// a grain that nearly fills a closed box gained energy from nothing and the run ended "done".
// Cause (measured, sim/units/preflight.cpp): the fluid around the grain's hydraulic disk is
// thinner than the lattice resolves in both directions, its added mass exceeds the grain's,
// and the explicit coupling amplifies round-off. Such a scene is now refused up front; the
// nearest accepted box (the refusal's own fix) loses energy.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sim/core/core.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/units/preflight.hpp"

using namespace je;

namespace {

// dx = 4.6e-4 m, lattice_speed 10 m/s (tau 0.533, MRT), rho_s / rho_f = 2230 / 847, one grain of
// R = 2 dx (hydraulic diameter 3.2 cells) near the lower left corner, kicked at 1 mm/s.
std::string box_scene(double side) {
  return "[scene]\nname = \"grain_box\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.3\n"
         "[domain]\nsize = [" + std::to_string(side) + ", " + std::to_string(side) + "]\ndx = 4.6e-4\n"
         "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 10.0\n"
         "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
         "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
         "[[grain]]\ncenter = [0.001, 0.001]\nradius = 9.2e-4\nvelocity = [0.001, 0.001]\n";
}

double grain_speed(sim::Simulation& s) {
  s.compute_fields();
  const FrameView v = s.view();
  for (const DiskDraw& d : v.disks)
    if (d.kind == DiskKind::Grain) return std::hypot(double(d.vx), double(d.vy));
  return NAN;
}

}  // namespace

TEST_CASE("a grain caged in a closed 5 x 5-cell box is refused, naming domain.size and the size to use",
          "[unit]") {
  const auto s = scene::parse_scene_text(box_scene(5 * 4.6e-4), "box.toml");
  try {
    units::preflight(s);
    FAIL("expected a refusal");
  } catch (const InputError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("domain.size") != std::string::npos);
    CHECK(m.find("[[grain]] 0") != std::string::npos);
    CHECK(m.find("at least 0.00263 m") != std::string::npos);  // 3.2 + 2.5 cells = 5.7 dx, rounded up
  }
}

TEST_CASE("the nearest accepted box (6 x 6 cells) loses the grain's energy", "[validation]") {
  // Reference: still fluid in a closed box has no energy source, so the kicked grain can only
  // slow down (viscous dissipation). Before the refusal the 5 x 5-cell box grew the speed from
  // 1 mm/s to the guard's limit within 0.12 s; measured in the 6 x 6 box: decays to < 1e-6 m/s.
  // Pass: finite, and the speed after 0.3 s (6,500 LBM steps) below a tenth of the kick.
  sim::Simulation s(scene::parse_scene_text(box_scene(6 * 4.6e-4), "box6.toml"));
  const double v0 = grain_speed(s);
  REQUIRE(v0 == Approx(std::sqrt(2.0) * 1e-3).epsilon(1e-3));
  double vmax = 0;
  while (!s.finished()) {
    s.step();
    if (s.steps() % 500 == 0) vmax = std::max(vmax, grain_speed(s));
  }
  const double v1 = grain_speed(s);
  INFO("speed " << v0 << " -> " << v1 << " m/s, largest sampled " << vmax);
  REQUIRE(std::isfinite(v1));
  CHECK(v1 < 0.1 * v0);
  CHECK(vmax < 1.5 * v0);
}
