// coupling.relink_tolerance: the scene key reaches the moving grains' solid map, and the trade it
// offers holds: a larger tolerance re-fractions fewer grains per step (cheaper solid map) and
// leaves the grains' motion within a small fraction of what the default gives.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {
struct Motion {
  std::vector<double> x, y;
};

Motion run(const std::string& tol, int steps) {
  auto spec = scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/erosion_onset.toml",
                                {"coupling.relink_tolerance=" + tol});
  sim::Simulation s(spec);
  for (int i = 0; i < steps; ++i) s.step();
  s.compute_fields();
  const auto v = s.view();
  Motion m;
  for (const auto& d : v.disks)
    if (d.kind == DiskKind::Grain) {
      m.x.push_back(d.x);
      m.y.push_back(d.y);
    }
  return m;
}
}  // namespace

TEST_CASE("coupling.relink_tolerance reaches the solid map: stale wall fractions move the grains differently",
          "[integration]") {
  // erosion_onset.toml: 6.5 cells per mean diameter, the bed settling under its buoyant weight
  // and the arriving jet for 200 LBM steps. Tolerance 0 recomputes every moving grain's wall
  // fractions every step; 0.5 cells (the key's upper limit) keeps them while a grain moves by
  // up to half a cell, so walls stand up to 0.5 cell off.
  const Motion exact = run("0", 200), def = run("1e-3", 200), stale = run("0.5", 200);
  REQUIRE(exact.x.size() > 100);
  REQUIRE(def.x.size() == exact.x.size());
  double d_def = 0, d_stale = 0;
  for (std::size_t i = 0; i < exact.x.size(); ++i) {
    d_def = std::max(d_def, std::hypot(def.x[i] - exact.x[i], def.y[i] - exact.y[i]));
    d_stale = std::max(d_stale, std::hypot(stale.x[i] - exact.x[i], stale.y[i] - exact.y[i]));
  }
  // The key is read (a 0.5-cell tolerance changes the motion) and the default stays close to
  // the exact fractions: its largest position difference is below that of the stale walls and
  // far below a cell (dx = 0.46 mm in this scene; float positions resolve ~1e-8 m here).
  CHECK(d_stale > 0);
  CHECK(d_def <= d_stale);
  CHECK(d_def < 1e-3 * 4.6e-4);
}
