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

// preflight's refusal of the scene `text` ("" if accepted) and its key
std::string refusal_of(const std::string& text, std::string* key) {
  try {
    units::preflight(scene::parse_scene_text(text, "box.toml"));
  } catch (const InputError& e) {
    *key = e.key;
    return e.what();
  }
  return "";
}

// Runs `s` to its end, measuring `q` (a speed or an energy of the grains) at the start, every
// 500 steps and at the end; checks the still box's reference: finite, the end below a tenth of
// the start and never above 1.5 times it.
template <class Q>
void check_loses_its_kick(sim::Simulation& s, Q q, double expected_start) {
  const double q0 = q(s);
  REQUIRE(q0 == Approx(expected_start).epsilon(1e-3));
  double qmax = 0;
  while (!s.finished()) {
    s.step();
    if (s.steps() % 500 == 0) qmax = std::max(qmax, q(s));
  }
  const double q1 = q(s);
  INFO(q0 << " -> " << q1 << ", largest sampled " << qmax);
  REQUIRE(std::isfinite(q1));
  CHECK(q1 < 0.1 * q0);
  CHECK(qmax < 1.5 * q0);
}

}  // namespace

TEST_CASE("a grain caged in a closed 5 x 5-cell box is refused, naming domain.size and the size to use",
          "[unit]") {
  std::string key;
  const std::string m = refusal_of(box_scene(5 * 4.6e-4), &key);
  INFO(m);
  CHECK(key == "domain.size");
  CHECK(m.find("[[grain]] 0") != std::string::npos);
  CHECK(m.find("at least 0.00295 m") != std::string::npos);  // 3.2 + 3.2 cells = 6.4 dx, rounded up
}

TEST_CASE("the nearest accepted box (7 x 7 cells) loses the grain's energy", "[validation]") {
  // Reference: still fluid in a closed box has no energy source, so the kicked grain can only
  // slow down (viscous dissipation). Before the refusal the 5 x 5-cell box grew the speed from
  // 1 mm/s to the guard's limit within 0.12 s; measured in the 6 x 6 box (2.8 cells of fluid
  // across, now refused by the margin of the multi-grain limit 3.2): decays to < 1e-6 m/s.
  // Pass: finite, and the speed after 0.3 s (6,500 LBM steps) below a tenth of the kick.
  sim::Simulation s(scene::parse_scene_text(box_scene(7 * 4.6e-4), "box7.toml"));
  check_loses_its_kick(s, grain_speed, std::sqrt(2.0) * 1e-3);  // m/s
}

namespace {

// Grains caging each other (docs/stability.md): 2 x 2 grains of R = 2 dx in a closed square box
// of `side` cells, the centres `pitch` cells apart and `margin` cells from the walls; grain 0
// kicked at 1 mm/s. Small offsets break the symmetry.
std::string cage_scene(double pitch, double margin) {
  const double dx = 4.6e-4, side = pitch + 2 * margin;
  std::string s = "[scene]\nname = \"cage\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.3\n"
                  "[domain]\nsize = [" + std::to_string(side * dx) + ", " + std::to_string(side * dx) + "]\ndx = 4.6e-4\n"
                  "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 10.0\n"
                  "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
                  "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n";
  int k = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j, ++k) {
      const double x = (margin + i * pitch + 0.05 * (k % 3)) * dx, y = (margin + j * pitch + 0.03 * (k % 2)) * dx;
      s += "[[grain]]\ncenter = [" + std::to_string(x) + ", " + std::to_string(y) + "]\nradius = 9.2e-4\n";
      if (k == 0) s += "velocity = [0.001, 0.001]\n";
    }
  return s;
}

double kinetic_energy(sim::Simulation& s) {
  s.compute_fields();
  const FrameView v = s.view();
  double ke = 0;
  for (const DiskDraw& d : v.disks)
    if (d.kind == DiskKind::Grain) ke += double(d.vx) * d.vx + double(d.vy) * d.vy;
  return ke;  // sum of v^2 (equal masses): enough to compare with the kick
}

}  // namespace

TEST_CASE("grains caging each other in a closed box are refused, naming the grains and domain.size", "[unit]") {
  // 1.3 cells of fluid between the hydraulic disks and 0.7 to the walls: 2.6 - 2.7 cells across
  // each row and column. Measured before the refusal: from a kick of 1.4e-9 J/m to 4e-3 J/m in
  // 0.065 s (from round-off without a kick), until the grains jam in contact.
  std::string key;
  const std::string m = refusal_of(cage_scene(4.5, 2.3), &key);
  INFO(m);
  CHECK(key == "domain.size");
  CHECK(m.find("[[grain]] 0") != std::string::npos);
  CHECK(m.find("caged by the domain's sides and [[grain]] 1, 2") != std::string::npos);
  CHECK(m.find("space the grains further apart") != std::string::npos);
}

TEST_CASE("four grains 2 cells apart in an 11-cell box (4.6 cells across) are accepted and lose the kick",
          "[validation]") {
  // Reference: still fluid in a closed box has no energy source. Measured: the kick decays by
  // more than 1e9 in 1 s. Pass: finite, the sum of v^2 after 0.3 s below a tenth of the kick's
  // and never above 1.5 times it.
  sim::Simulation s(scene::parse_scene_text(cage_scene(5.2, 2.9), "cage_ok.toml"));
  check_loses_its_kick(s, kinetic_energy, 2e-6);  // sum of v^2, m^2/s^2
}
