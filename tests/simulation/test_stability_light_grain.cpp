// Issue 12 item 3: a diagnosis names the part that actually failed. A coupled grain lighter than
// the fluid fails by the added-mass instability of the explicit coupling; the guards see it as
// a grain moving too fast or as the fluid's Mach number next to it, and the diagnosis must name
// the grains (ids, density ratio, fix), not the fluid. Preflight refuses such grains below its
// measured limit (tests/units/test_stability_refusals.cpp); to see the failure itself this
// test lifts that refusal with the map's measurement switch, JETEROSION_STABILITY_MAP=1.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "sim/core/core.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {

// one grain (R = 1.5 mm, R_h = 2.61 cells) in a closed 40 x 60-cell box of still fluid, rising
// under buoyancy: measured 0.05 s (48 steps) at 50 kg/m^3: the coupling guard at step 16; at
// 100 kg/m^3 the fluid guard (local Mach 0.47 next to the grain) at step 400
std::string light_grain_scene(double density) {
  return "[scene]\nname = \"light\"\neffects = [\"fluid\", \"grains\", \"gravity\", \"coupling\"]\nduration = 0.03\n"
         "[domain]\nsize = [0.0184, 0.0276]\ndx = 4.6e-4\n"
         "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 10.0\n"
         "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
         "[grains]\ndensity = " + std::to_string(density) + "\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\n"
         "friction = 0.3\nhydraulic_radius_factor = 0.8\n"
         "[[grain]]\ncenter = [0.0092, 0.008]\nradius = 1.5e-3\n"
         "[gravity]\ng = [0.0, -9.81]\n";
}

struct MapSwitch {  // JETEROSION_STABILITY_MAP=1 for this scope only
  MapSwitch() { ::setenv("JETEROSION_STABILITY_MAP", "1", 1); }
  ~MapSwitch() { ::unsetenv("JETEROSION_STABILITY_MAP"); }
};

}  // namespace

TEST_CASE("a light grain's instability is diagnosed as the grains', with the id and the density ratio", "[unit]") {
  for (double density : {50.0, 100.0}) {
    INFO("grains.density = " << density);
    MapSwitch on;
    sim::Simulation s(scene::parse_scene_text(light_grain_scene(density), "light.toml"));
    std::string reported;
    try {
      while (!s.finished()) s.step();
      s.check_health();
    } catch (const InstabilityError& e) {
      reported = e.what();
    }
    REQUIRE(!reported.empty());  // measured: unstable at both densities
    const auto d = s.diagnose(reported);
    INFO(d.text);
    CHECK(d.failed_part == "grains");
    CHECK(d.text.find("grain 0 (lighter than the fluid") == 0);
    CHECK(d.text.find(density == 50.0 ? "= 0.059" : "= 0.118") != std::string::npos);
    CHECK(d.text.find("added-mass") != std::string::npos);
    CHECK(d.text.find("grains.density") != std::string::npos);
    CHECK(d.text.find(reported) != std::string::npos);  // what the guard saw is kept
  }
}

TEST_CASE("with grains as heavy as the paper's, a grain report stays the grains' and names no density", "[unit]") {
  // the diagnosis adds the light-grain reasoning only where rho_s < rho_f
  sim::Simulation s(scene::parse_scene_text(light_grain_scene(2230), "heavy.toml"));
  const auto d = s.diagnose("DEM instability: overlap/R = 0.6 exceeds 0.5 (dem.compute_contacts).");
  CHECK(d.failed_part == "grains");
  CHECK(d.text.find("added-mass") == std::string::npos);
}
