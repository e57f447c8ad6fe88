// The DEM step preflight gives stays inside the explicit stability bound for the damping the
// contact law actually runs (sim/dem/time_step.hpp product_dt): restitution 1e-4 is zeta = 50
// in the clamped law, and the step from the textbook zeta(e) < 1 was 10x above the bound.
#include <catch2/catch.hpp>
#include <string>

#include "sim/core/core.hpp"
#include "sim/scene/parse.hpp"
#include "sim/units/preflight.hpp"

using namespace je;

static std::string scene_path(const std::string& root) { return std::string(JE_SOURCE_DIR) + "/assets/scenes/" + root; }

TEST_CASE("the dry DEM step is at most half the damped explicit bound at every restitution and dt_safety",
          "[unit]") {
  for (const char* e : {"1", "0.5", "0.1", "1e-2", "1e-4"})
    for (const char* safety : {"50", "5"}) {
      const auto s = scene::load_scene(scene_path("bed_small.toml"),
                                       {std::string("grains.restitution=") + e, std::string("grains.dt_safety=") + safety});
      const auto p = units::preflight(s);
      INFO("restitution " << e << ", dt_safety " << safety << ": dt " << p.dem_dt << " s, bound " << p.dem_stability_dt);
      CHECK(p.dem_dt <= 0.5 * p.dem_stability_dt * (1 + 1e-12));
      CHECK(p.dem_dt > 0);
    }
  // e = 0.5 at 50 steps per contact: the cap is not reached, the step is t_c / 50 as before
  const auto p = units::preflight(scene::load_scene(scene_path("bed_small.toml")));
  CHECK(p.dem_dt == Approx(p.dem_contact_time / 50).epsilon(1e-12));
}

TEST_CASE("a coupled scene whose capped sub-cycles leave the bound at restitution 1e-4 is refused with the fix",
          "[unit]") {
  // erosion_onset: LBM dt 4.6e-5 s, coupling.max_subcycles = 2 -> DEM dt 2.3e-5 s; at e = 1e-4
  // (zeta 50) the explicit bound is ~1/(50 omega0) = 4.3e-6 s for its lightest pair.
  const auto s = scene::load_scene(scene_path("erosion_onset.toml"), {"grains.restitution=1e-4"});
  try {
    units::preflight(s);
    FAIL("expected a refusal");
  } catch (const InputError& err) {
    const std::string m = err.what();
    INFO(m);
    CHECK(m.find("coupling.max_subcycles") != std::string::npos);
    CHECK(m.find("raise coupling.max_subcycles to") != std::string::npos);
  }
}
