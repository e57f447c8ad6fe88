// Cost model (app/cost_model.hpp): the form of the prediction (linear in each count, stage by
// stage), the counts a scene gives, memory per cell, and the calibration file's round trip.
// Accuracy against measured wall times is a benchmark (scripts/cost_model_check.sh), not a test.
#include <omp.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/cost_model.hpp"
#include "sim/scene/parse.hpp"

namespace fs = std::filesystem;
using namespace je::app;

namespace {
const std::string kScenes = std::string(JE_SOURCE_DIR) + "/assets/scenes/";
}

TEST_CASE("Cost model: each stage is linear in its counts", "[cost]") {
  auto c = default_coefficients(2);
  CostInputs in;
  in.fluid = true;
  in.cells = 1e5;
  in.steps = 1000;
  in.grains = 300;
  in.subcycles = 2;
  in.moving_link_cells = 5000;
  in.fixed_link_cells = 2000;
  auto p = predict(in, c);
  CHECK(p.stage_s["lbm"] == Approx(1e8 * c.c_cell["mrt/double"]));
  CHECK(p.stage_s["dem"] == Approx(1000 * 2 * 300 * c.c_grain));
  CHECK(p.stage_s["moving_links"] == Approx(1000 * (5000 * c.c_moving * link_memory_factor(in.lattice_bytes) + c.c_moving_step)));
  double sum = 0;
  for (auto& [k, v] : p.stage_s) sum += v;
  CHECK(p.wall_s == Approx(sum));
  auto in2 = in;
  in2.steps *= 2;
  auto p2 = predict(in2, c);
  CHECK(p2.stage_s["lbm"] == Approx(2 * p.stage_s["lbm"]));
  CHECK(p2.stage_s["setup"] == Approx(p.stage_s["setup"]));  // fixed costs do not scale with steps
  in2 = in;  // link stages cost more per link once the lattice outgrows the caches
  in2.lattice_bytes = 2 * kLinkCacheBytes;
  CHECK(predict(in2, c).stage_s["moving_links"] == Approx(1000 * (3 * 5000 * c.c_moving + c.c_moving_step)));
  CHECK(predict(in2, c).stage_s["lbm"] == Approx(p.stage_s["lbm"]));
  in2 = in;  // a scene without disks pays no link stage, not even its per-step part
  in2.fixed_link_cells = in2.moving_link_cells = 0;
  CHECK(predict(in2, c).stage_s["fixed_links"] == 0);
  CHECK(predict(in2, c).stage_s["moving_links"] == 0);
  in2 = in;
  in2.precision = 1;
  CHECK(predict(in2, c).stage_s["lbm"] < p.stage_s["lbm"]);  // float moves half the bytes
  // memory: 2 x 9 doubles + flags + derived fields per cell
  CostInputs m;
  m.fluid = true;
  m.cells = 1e6;
  CHECK(predict_memory_bytes(m) / 1e6 == Approx(2 * 9 * 8 + 2 + 24));
  m.precision = 1;
  CHECK(predict_memory_bytes(m) / 1e6 == Approx(2 * 9 * 4 + 2 + 24));
  // the prediction is a peak resident size: the process itself on top of the data
  auto pm = predict(m, c);
  CHECK(pm.data_memory_bytes == Approx(predict_memory_bytes(m)));
  CHECK(pm.memory_bytes == Approx(predict_memory_bytes(m) + kProcessBytes));
  CHECK(predict(CostInputs{}, c).memory_bytes == Approx(kProcessBytes));
}

TEST_CASE("Cost model: a dry DEM step has a fixed cost plus one per grain", "[cost]") {
  auto c = default_coefficients(2);
  REQUIRE(c.c_dem_step > 0);
  CostInputs in;  // grains only: steps are DEM steps
  in.steps = 1e4;
  in.grains = 6;
  const double few = predict(in, c).stage_s["dem"];
  CHECK(few == Approx(1e4 * (6 * c.c_grain_dry + c.c_dem_step)));
  in.grains = 0;  // the fork/joins and timers of the step remain
  CHECK(predict(in, c).stage_s["dem"] == Approx(1e4 * c.c_dem_step));
  in.grains = 60;
  CHECK(predict(in, c).stage_s["dem"] - few == Approx(1e4 * 54 * c.c_grain_dry));
  in.grains = 6;  // settling before a coupled run pays the same per step
  in.settle_steps = 500;
  CHECK(predict(in, c).stage_s["settle"] == Approx(500 * (6 * c.c_grain_dry + c.c_dem_step)));
}

TEST_CASE("Cost model: counts of shipped scenes", "[cost]") {
  auto s = je::scene::load_scene(kScenes + "erosion_onset.toml");
  auto in = cost_inputs(s);
  CHECK(in.cells == 260.0 * 140.0);
  CHECK(in.steps == Approx(1.5 / (4.6e-4 / 10.0)).margin(1));
  CHECK(in.subcycles == 2);
  // generated bed, estimated from its area: the built bed has 284 grains (README)
  CHECK(in.grains == Approx(284).epsilon(0.15));
  CHECK(in.generated_grains == in.grains);
  CHECK(in.settle_steps > 0);
  CHECK(in.frames == Approx(1.5 / 0.05 + 1));
  auto fixed = cost_inputs(je::scene::load_scene(kScenes + "jet_fixed_bed_ci.toml"));
  CHECK(fixed.fixed_link_cells > 0);
  CHECK(fixed.grains == 0);
  auto dry = cost_inputs(je::scene::load_scene(kScenes + "grain_pile.toml"));
  CHECK(dry.cells == 0);
  CHECK(predict(dry, default_coefficients(2)).stage_s["lbm"] == 0);
  // stop at onset: the prediction is an upper bound
  auto stop = cost_inputs(je::scene::load_scene(kScenes + "erosion_onset.toml", {"onset.stop_at_onset=true"}));
  CHECK(stop.full_duration_bound);
  // the 3 mm bed's deposition is what c_bed_grain is fitted to: no caveat; a 1 mm bed is known
  // to take far longer than the model's linear estimate, and the printed prediction says so
  CHECK(predict(in, default_coefficients(2)).note.empty());
  auto fine = cost_inputs(je::scene::load_scene(kScenes + "erosion_onset_paper.toml",
                                                {"grains.bed=\"\"", "grains.mean_diameter=1e-3"}));
  CHECK(fine.generated_diameter == 1e-3);
  const std::string text = format_prediction(predict(fine, default_coefficients(2)));
  CHECK(text.find("note: the bed deposition estimate is fitted to 3 mm grains") != std::string::npos);
}

TEST_CASE("Cost model: calibration is written where the user's data lives and read back", "[cost]") {
  fs::path d = fs::temp_directory_path() / ("je_cost_" + std::to_string(getpid()));
  fs::remove_all(d);
  const char* old = std::getenv("XDG_DATA_HOME");
  std::string keep = old ? old : "";
  setenv("XDG_DATA_HOME", d.c_str(), 1);
  CHECK(cost_model_path() == (d / "jeterosion" / "cost_model.json").string());
  std::string src;
  load_coefficients(2, &src);
  CHECK(src.find("built-in") != std::string::npos);
  auto c = calibrate_cost_model(true);
  REQUIRE(fs::exists(cost_model_path()));
  const int t = omp_get_max_threads();
  auto back = load_coefficients(t, &src);
  CHECK(src.find("calibrated") != std::string::npos);
  CHECK(back.c_cell["mrt/double"] == Approx(c.c_cell["mrt/double"]).epsilon(1e-6));
  CHECK(back.c_grain == Approx(c.c_grain).epsilon(1e-6));
  CHECK(back.c_cell["mrt/double"] > 0);
  if (old) setenv("XDG_DATA_HOME", keep.c_str(), 1);
  else unsetenv("XDG_DATA_HOME");
  fs::remove_all(d);
}
