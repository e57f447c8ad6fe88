// `jeterosion bench`: memory roofline, LBM MLUPS per collision model x precision x threads,
// DEM grain-steps/s, and the fixed-bed coupled scene against the fluid-only lattice.
// All figures of one table are measured side by side in one run (the machine is shared).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "app/commands.hpp"
#include "app/cost_model.hpp"
#include "app/run.hpp"
#include "sim/dem/benchmark.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/lbm/bench.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::app {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// MLUPS of a scene's full step plan (all stages) over `seconds`.
struct SceneCost {
  double mlups = 0, ms_per_step = 0;
  std::vector<std::pair<std::string, double>> stage_ms;  // per LBM step, sub-cycles summed
};

// Runs a shipped scene's full step plan (no output) for `seconds` after 5 warm-up steps.
// fluid_only: the same lattice with the obstacles effect and its disks removed (the bulk
// kernel, boundaries and guard as in the bed run), the reference of the fixed-bed ratio.
SceneCost scene_cost(const std::string& path, const std::vector<std::string>& sets, double seconds,
                     bool fluid_only) {
  auto spec = scene::load_scene(path, sets);
  if (fluid_only) {
    scene::EffectSet e;
    e.set(scene::Effect::Fluid);
    spec.effects = e;
    spec.obstacles.clear();
    spec.obstacle_bed.clear();
  }
  spec.duration = 1e9;
  sim::Simulation s(spec);
  for (int i = 0; i < 5; ++i) s.step();
  for (auto& st : s.plan().stages()) st.seconds = 0;
  double t0 = now_s();
  std::uint64_t n = 0;
  while (now_s() - t0 < seconds) {
    s.step();
    ++n;
  }
  const double dt = now_s() - t0;
  SceneCost c;
  c.ms_per_step = dt / double(n) * 1e3;
  c.mlups = double(n) * double(s.cells()) / dt * 1e-6;
  for (auto& st : s.plan().stages()) c.stage_ms.emplace_back(st.name, st.seconds / double(n) * 1e3);
  return c;
}
}  // namespace

int bench_main(const BenchOptions& o) {
  io::Json j = io::Json::object();
  const int maxt = omp_get_max_threads();
  std::vector<int> threads = {1};
  if (maxt > 1) threads.push_back(maxt);
  std::vector<int> sizes = o.sizes;
  if (sizes.empty()) sizes = o.quick ? std::vector<int>{256} : std::vector<int>{1000, 2000};
  double secs = o.quick ? 0.3 : o.seconds;
  j["machine"]["threads"] = maxt;
  j["machine"]["note"] = "figures measured side by side in one bench run";
  const bool all = o.only == "all";
  if (all || o.only == "lbm") {
    std::printf("memory bandwidth (STREAM-like triad)\n");
    io::Json bw = io::Json::object();
    std::vector<double> bwt;
    for (int t : threads) {
      double gb = lbm::stream_triad_bandwidth_gbs(t);
      bwt.push_back(gb);
      bw[std::to_string(t) + "_threads_GB_per_s"] = gb;
      std::printf("  %d thread(s): %.1f GB/s\n", t, gb);
    }
    j["bandwidth"] = bw;
    std::printf("\nLBM fused stream-collide, periodic box (roofline: 144 B/node double, 72 B/node float)\n");
    std::printf("  %-6s %-4s %-6s %-8s %10s %10s\n", "size", "thr", "model", "prec", "MLUPS", "roofline");
    io::Json rows = io::Json::array();
    const char* names[3] = {"bgk", "trt", "mrt"};
    for (int n : sizes)
      for (std::size_t ti = 0; ti < threads.size(); ++ti)
        for (int m = 0; m < 3; ++m)
          for (int fp = 0; fp < 2; ++fp) {
            double ml = lbm::measure_mlups(lbm::Collision(m), fp == 1, n, threads[ti], secs);
            double roof = bwt[ti] * 1e3 / (fp ? 72.0 : 144.0);
            std::printf("  %-6d %-4d %-6s %-8s %10.1f %9.0f%%\n", n, threads[ti], names[m], fp ? "float" : "double", ml,
                        100 * ml / roof);
            io::Json r = io::Json::object();
            r["size"] = n;
            r["threads"] = threads[ti];
            r["model"] = names[m];
            r["precision"] = fp ? "float" : "double";
            r["mlups"] = ml;
            r["roofline_mlups"] = roof;
            r["share_of_roofline"] = ml / roof;
            rows.push_back(r);
          }
    j["lbm"] = rows;
  }
  if (all || o.only == "dem") {
    std::printf("\nDEM dense beds (grain-steps per second)\n");
    io::Json rows = io::Json::array();
    std::vector<std::size_t> ns = o.quick ? std::vector<std::size_t>{2500} : std::vector<std::size_t>{2500, 10000, 50000};
    for (auto n : ns)
      for (int t : threads) {
        double gs = dem::measure_grain_steps_per_s(n, t, secs);
        std::printf("  %6zu grains, %d thread(s): %8.2f M grain-steps/s\n", n, t, gs * 1e-6);
        io::Json r = io::Json::object();
        r["grains"] = double(n);
        r["threads"] = t;
        r["grain_steps_per_s"] = gs;
        rows.push_back(r);
      }
    j["dem"] = rows;
  }
  if (all || o.only == "coupled") {
    std::string dir = std::string(JE_SOURCE_DIR) + "/assets/scenes/";
    std::printf("\nScenes (full step plan, %d threads)\n", maxt);
    io::Json rows = io::Json::array();
    struct Case {
      const char* label;
      const char* file;
      std::vector<std::string> sets;
      bool fluid_only;
    };
    std::vector<Case> cases = {
        {"fixed bed (fluid + obstacles)", "jet_fixed_bed.toml", {}, false},
        {"same lattice, fluid only", "jet_fixed_bed.toml", {}, true},
        {"erosion onset (coupled, moving grains)", "erosion_onset.toml", {}, false},
    };
    if (o.quick)
      for (auto& c : cases)
        if (c.file != std::string("erosion_onset.toml")) c.file = "jet_fixed_bed_ci.toml";
    double base = 0, bed = 0;
    for (auto& c : cases) {
      SceneCost sc;
      try {
        sc = scene_cost(dir + c.file, c.sets, secs * 2, c.fluid_only);
      } catch (const std::exception& e) {
        std::printf("  %-42s skipped: %s\n", c.label, e.what());
        continue;
      }
      std::printf("  %-42s %8.1f MLUPS  %8.3f ms/step\n", c.label, sc.mlups, sc.ms_per_step);
      io::Json r = io::Json::object();
      r["case"] = c.label;
      r["scene"] = c.file;
      r["mlups"] = sc.mlups;
      r["ms_per_step"] = sc.ms_per_step;
      io::Json st = io::Json::object();
      for (auto& [name, ms] : sc.stage_ms) {
        std::printf("      %-30s %8.3f ms/step\n", name.c_str(), ms);
        st[name] = ms;
      }
      r["stage_ms_per_step"] = st;
      rows.push_back(r);
      if (std::string(c.label).rfind("fixed bed", 0) == 0) bed = sc.mlups;
      if (std::string(c.label).rfind("same lattice", 0) == 0) base = sc.mlups;
    }
    if (base > 0 && bed > 0) {
      std::printf("  fixed-bed / fluid-only MLUPS ratio: %.2f (target >= 0.75)\n", bed / base);
      j["fixed_bed_over_fluid_only"] = bed / base;
    }
    j["scenes"] = rows;
  }
  // cost model (app/cost_model.hpp): per-stage coefficients for `check` / `run` predictions
  if (all || o.only == "cost") calibrate_cost_model(o.quick);
  std::string js = j.dump();
  if (!o.json.empty()) io::write_file_atomic(o.json, js);
  return kOk;
}

}  // namespace je::app
