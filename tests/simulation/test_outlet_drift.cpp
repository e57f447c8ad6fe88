// boundary.outlet_pressure_relaxation and the through-flow of open sides with free grains.
// Known limit (README, "Open sides"): with the inlet off, the reduced critical-velocity scene
// (free grains under gravity, outlets left and right) develops a uniform flow above the bed,
// driven by a pressure difference between the two outlets that the DEM jitter of the viscous
// friction law sets up in the pores at the sides (2.3 mm/s after 1 s, ~0.2 Pa). There is no
// analytic reference: the physical answer is a fluid at rest, so the test asserts (a) the key
// reaches the outlets, (b) pinning the outlet level harder reduces the spurious flow, measured
// in the same run of the same bed (1 s: 7x at 10x the relaxation; here 0.05 s, a factor 2).
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {
// Mean x-velocity (m/s) over the fluid rows at 75-90 % of the box height (above the 0.02 m bed
// of the 0.0644 m box) after `steps` LBM steps with no jet.
double drift(const std::string& relaxation, int steps) {
  auto spec = scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/critical_velocity.toml",
                                {"scene.seed=1", "inlet.velocity=0.0", "inlet.ramp=0.0",
                                 "boundary.outlet_pressure_relaxation=" + relaxation});
  sim::Simulation s(spec);
  for (int i = 0; i < steps; ++i) s.step();
  const auto& f = s.compute_fields();
  double sum = 0;
  long n = 0;
  for (int j = int(0.75 * f.ny); j < int(0.9 * f.ny); ++j)
    for (int i = 0; i < f.nx; ++i) {
      const float u = f.ux[std::size_t(j) * f.nx + i];
      if (std::isfinite(u)) {
        sum += u;
        ++n;
      }
    }
  REQUIRE(n > 0);
  return sum / double(n);
}
}  // namespace

TEST_CASE("open sides with free grains: a spurious through-flow, smaller when the outlet level is pinned harder",
          "[integration][slow]") {
  const int steps = 1100;  // 0.05 s at dt = 4.6e-5 s
  const double weak = drift("0.005", steps), firm = drift("0.05", steps), fixed = drift("1.0", steps);
  INFO("mean u_x above the bed after 0.05 s: " << weak << " m/s (0.005), " << firm << " (0.05), " << fixed
                                                << " (1.0)");
  // the default shows the known limit (measured 1.3e-4 m/s at 0.04 s), the fluid should be still
  CHECK(std::abs(weak) > 2e-5);
  // the key is read and pins the level: 10x the relaxation at least halves the drift
  CHECK(std::abs(firm) < 0.5 * std::abs(weak));
  CHECK(std::abs(fixed) <= std::abs(firm));
}
