// Preflight: the units table for the paper's Table 1 and the refusals with their fixes.
#include <catch2/catch.hpp>

#include "sim/scene/parse.hpp"
#include "sim/units/preflight.hpp"

using namespace je;

static std::string scene_path(const std::string& root) { return std::string(JE_SOURCE_DIR) + "/assets/scenes/" + root; }

TEST_CASE("Table 1 values give tau = 0.565 and 2 DEM sub-cycles", "[validation]") {
  // Paper Table 1: dx = 2.3e-4 m, c = 10 m/s, nu = 5e-5 m^2/s -> tau = 0.5 + 3 nu/(c dx) = 0.5652.
  // DEM: D_mean 3 mm, polydispersity 1.5, rho_s 2230, kn 1.1e5, e = 0.5, dt = t_c/50 -> n = 2.
  auto s = scene::load_scene(scene_path("erosion_onset_paper.toml"));
  auto p = units::preflight(s);
  CHECK(p.tau == Approx(0.5652).epsilon(1e-3));
  CHECK(p.subcycles == 2);
  CHECK(p.re_jet == Approx(60).epsilon(1e-6));
}

TEST_CASE("tau <= 1/2 is refused with the fix", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.viscosity=1e-17", "fluid.lattice_speed=10"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("tau") != std::string::npos);
    CHECK(std::string(e.what()).find("lattice_speed") != std::string::npos);
  }
}

TEST_CASE("Mach >= 0.3 is refused naming the lattice speed to use", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.lattice_speed=3"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "fluid.lattice_speed");
    CHECK(std::string(e.what()).find("at least") != std::string::npos);
  }
}

TEST_CASE("fewer than 3 cells across an inlet is refused", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"inlet.width=1e-3"});
  CHECK_THROWS_AS(units::preflight(s), InputError);
}

TEST_CASE("tau = 0.501 with BGK is refused; with MRT the message names the limit", "[unit]") {
  // nu chosen so that tau = 0.501 at dx = 4.6e-4 m, c = 10 m/s: nu = (0.001/3) c dx
  const double nu = 0.001 / 3 * 10 * 4.6e-4;
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.collision=bgk", "fluid.viscosity=" + std::to_string(nu)});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("use fluid.collision = \"mrt\"") != std::string::npos);
  }
  auto m = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.collision=mrt", "fluid.viscosity=" + std::to_string(nu)});
  try {
    units::preflight(m);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("stability limit 60 of mrt") != std::string::npos);
  }
}
