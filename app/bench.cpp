// `jeterosion bench`: memory roofline (regular and streaming-store triads), LBM MLUPS per
// collision model x precision x threads against a plain reference kernel measured alongside,
// DEM grain-steps/s, the fixed-bed scene against the fluid-only lattice, and the paper-scale
// coupled step against the reference kernel's step on the same lattice (docs/benchmarks.md).
// All figures of one table are measured side by side in one run (the machine is shared).
#include <omp.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <map>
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
  int warmup = 0;
  std::uint64_t cells = 0, fluid_cells = 0;  // lattice cells, of which fluid (end of the window)
  int nx = 0, ny = 0;
  bool float_precision = false;
  std::vector<std::pair<std::string, double>> stage_ms;  // per LBM step, sub-cycles summed
};

// Steps before a moving-grain scene's window: the bed must be moving for the solid map's cost
// to show (the first steps start from rest; on the paper bed the per-update counts of covers,
// link rebuilds and re-fractionings reach their settling-phase level, ~100-170 covers and
// ~300-660 re-fractioned grains per update, within the first 250 updates and stay there up to
// step 2,500 at least, the settling phase: docs/benchmarks.md). --quick keeps 5.
constexpr int kGrainWarmup = 200;

// Runs a shipped scene's full step plan (no output) for `seconds` after `warmup` steps.
// fluid_only: the same lattice with the obstacles effect and its disks removed (the bulk
// kernel, boundaries and guard as in the bed run), the reference of the fixed-bed ratio.
SceneCost scene_cost(const std::string& path, const std::vector<std::string>& sets, double seconds,
                     bool fluid_only, int warmup) {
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
  for (int i = 0; i < warmup; ++i) s.step();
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
  c.warmup = warmup;
  c.mlups = double(n) * double(s.cells()) / dt * 1e-6;
  for (auto& st : s.plan().stages()) c.stage_ms.emplace_back(st.name, st.seconds / double(n) * 1e3);
  c.cells = s.cells();
  const sim::FluidFields& f = s.compute_fields();  // NaN in solid cells
  c.nx = f.nx;
  c.ny = f.ny;
  for (float u : f.ux) c.fluid_cells += u == u;
  c.float_precision = spec.fluid.precision == scene::Precision::Float;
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
    std::printf("memory bandwidth (STREAM-like triad a = b + s c, 24 B counted per element)\n");
    io::Json bw = io::Json::object();
    std::vector<double> bwt, bwnt;
    for (int t : threads) {
      // --quick: 3 x 64 MiB arrays (still beyond the caches), fast to set up.
      const std::size_t elems = std::size_t(1) << (o.quick ? 23 : 25);
      const double gb = lbm::stream_triad_bandwidth_gbs(t, elems);
      const double nt = lbm::stream_triad_nt_bandwidth_gbs(t, elems);
      bwt.push_back(gb);
      bwnt.push_back(nt);
      bw[std::to_string(t) + "_threads_GB_per_s"] = gb;
      bw[std::to_string(t) + "_threads_streaming_GB_per_s"] = nt;
      std::printf("  %d thread(s): regular stores %.1f GB/s, streaming stores %.1f GB/s\n", t, gb, nt);
    }
    j["bandwidth"] = bw;
    std::printf("\nLBM fused stream-collide, periodic box, against the plain reference kernel measured in\n"
                "interleaved blocks in the same process. roof: share of the streaming-store roofline\n"
                "(streaming triad GB/s / (2 x 9 x sizeof(T)) B per node: 144 B double, 72 B float)\n");
    std::printf("  %-5s %-3s %-6s %-7s %8s %7s %6s\n", "size", "thr", "prec", "kernel", "MLUPS",
                "x ref", "roof");
    io::Json rows = io::Json::array();
    const char* names[3] = {"bgk", "trt", "mrt"};
    for (int n : sizes)
      for (std::size_t ti = 0; ti < threads.size(); ++ti)
        for (int fp = 0; fp < 2; ++fp) {
          const lbm::KernelRates k =
              lbm::measure_kernels(fp == 1, n, n, threads[ti], o.quick ? 0.05 : secs);
          const double roof = bwnt[ti] > 0 ? bwnt[ti] * 1e3 / (fp ? 72.0 : 144.0) : 0;
          auto line = [&](const std::string& name, double ml) {
            std::printf("  %-5d %-3d %-6s %-7s %8.1f %6.2fx %5.0f%%\n", n, threads[ti],
                        fp ? "float" : "double", name.c_str(), ml, ml / k.reference,
                        roof > 0 ? 100 * ml / roof : 0.0);
            io::Json r = io::Json::object();
            r["size"] = n;
            r["threads"] = threads[ti];
            r["model"] = name;
            r["precision"] = fp ? "float" : "double";
            r["mlups"] = ml;
            r["over_reference"] = ml / k.reference;
            r["streaming_roofline_mlups"] = roof;
            r["share_of_streaming_roofline"] = roof > 0 ? ml / roof : 0.0;
            rows.push_back(r);
          };
          line("ref", k.reference);
          for (int m = 0; m < 3; ++m) line(names[m], k.model[m]);
          for (int m = 0; m < 3; ++m)
            if (k.streaming[m] > 0) line(std::string(names[m]) + "-nt", k.streaming[m]);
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
      const char* key;
      const char* label;
      const char* file;
      std::vector<std::string> sets;
      bool fluid_only;
    };
    std::vector<Case> cases = {
        {"bed", "fixed bed (fluid + obstacles)", "jet_fixed_bed.toml", {}, false},
        {"fluid", "same lattice, fluid only", "jet_fixed_bed.toml", {}, true},
        {"onset", "erosion onset (coupled, moving grains)", "erosion_onset.toml", {}, false},
        {"paper", "paper-scale onset (coupled, moving grains)", "erosion_onset_paper.toml", {}, false},
    };
    if (o.quick) {
      cases.pop_back();  // the paper-scale case needs ~1 min of set-up: not in --quick
      for (auto& c : cases)
        if (c.file != std::string("erosion_onset.toml")) c.file = "jet_fixed_bed_ci.toml";
    }
    std::map<std::string, SceneCost> got;
    for (auto& c : cases) {
      SceneCost sc;
      try {
        const bool moving =
            c.file == std::string("erosion_onset.toml") || c.file == std::string("erosion_onset_paper.toml");
        sc = scene_cost(dir + c.file, c.sets, secs * 2, c.fluid_only, moving && !o.quick ? kGrainWarmup : 5);
      } catch (const std::exception& e) {
        std::printf("  %-44s skipped: %s\n", c.label, e.what());
        continue;
      }
      std::printf("  %-44s %8.1f MLUPS  %8.3f ms/step  (%d x %d cells, %.1f %% fluid, after %d steps)\n",
                  c.label, sc.mlups, sc.ms_per_step, sc.nx, sc.ny,
                  100.0 * double(sc.fluid_cells) / double(std::max<std::uint64_t>(1, sc.cells)), sc.warmup);
      io::Json r = io::Json::object();
      r["case"] = c.label;
      r["scene"] = c.file;
      r["mlups"] = sc.mlups;
      r["ms_per_step"] = sc.ms_per_step;
      r["warmup_steps"] = sc.warmup;
      r["cells"] = double(sc.cells);
      r["fluid_cells"] = double(sc.fluid_cells);
      io::Json st = io::Json::object();
      for (auto& [name, ms] : sc.stage_ms) {
        std::printf("      %-30s %8.3f ms/step\n", name.c_str(), ms);
        st[name] = ms;
      }
      r["stage_ms_per_step"] = st;
      rows.push_back(r);
      got[c.key] = sc;
    }
    auto stage = [](const SceneCost& c, const char* name) {
      for (auto& [n, ms] : c.stage_ms)
        if (n == name) return ms;
      return 0.0;
    };
    if (got.count("bed") && got.count("fluid")) {
      const double ratio = got["bed"].mlups / got["fluid"].mlups;
      std::printf("  fixed-bed / fluid-only MLUPS ratio: %.2f (target >= 0.75)\n", ratio);
      j["fixed_bed_over_fluid_only"] = ratio;
      // Bulk kernel per cell: the same lattice with and without obstacles (issue target: per
      // fluid cell within 15 %). Per lattice cell is what the kernel does (it computes solid cells
      // as fluid and fixes them up); per fluid cell adds the solid fraction.
      const SceneCost& fl = got["fluid"];
      const double ns_fluid = stage(fl, "lbm.stream_collide") * 1e6 / double(fl.cells);
      io::Json bk = io::Json::object();
      for (const char* key : {"bed", "paper"}) {
        if (!got.count(key)) continue;
        const SceneCost& c = got[key];
        if (c.cells != fl.cells) continue;
        const double ms = stage(c, "lbm.stream_collide");
        const double per_cell = ms * 1e6 / double(c.cells), per_fluid = ms * 1e6 / double(c.fluid_cells);
        std::printf("  bulk kernel %-5s vs fluid only: %.2f ns/cell (%.2fx), %.2f ns/fluid cell (%.2fx, "
                    "target <= 1.15); fluid only %.2f ns/cell\n",
                    key, per_cell, per_cell / ns_fluid, per_fluid, per_fluid / ns_fluid, ns_fluid);
        io::Json b = io::Json::object();
        b["ns_per_cell"] = per_cell;
        b["ns_per_fluid_cell"] = per_fluid;
        b["fluid_only_ns_per_cell"] = ns_fluid;
        b["per_fluid_cell_over_fluid_only"] = per_fluid / ns_fluid;
        bk[key] = b;
      }
      j["bulk_kernel_per_cell"] = bk;
    }
    if (got.count("paper")) {
      // The coupled step against the plain reference kernel's step on the same lattice size,
      // precision and thread count, measured now in this process.
      const SceneCost& c = got["paper"];
      const lbm::KernelRates k = lbm::measure_kernels(c.float_precision, c.nx, c.ny, maxt, secs);
      const double ref_ms = double(c.cells) / k.reference * 1e-3;
      std::printf("  paper-scale coupled step %.3f ms vs reference kernel step %.3f ms (%d x %d, %s): "
                  "%.2fx (target <= 2.0)\n",
                  c.ms_per_step, ref_ms, c.nx, c.ny, c.float_precision ? "float" : "double",
                  c.ms_per_step / ref_ms);
      // The moving-grain stages against the bulk kernel of the same steps (issue targets).
      const double bulk = stage(c, "lbm.stream_collide");
      if (bulk > 0) {
        const double links = stage(c, "coupling.grain_links") / bulk;
        const double map = stage(c, "coupling.solid_map") / bulk;
        std::printf("  paper-scale coupling.grain_links / lbm.stream_collide: %.2fx (target <= 0.35)\n", links);
        std::printf("  paper-scale coupling.solid_map   / lbm.stream_collide: %.2fx (target <= 0.10)\n", map);
        j["paper_grain_links_over_bulk"] = links;
        j["paper_solid_map_over_bulk"] = map;
      }
      j["paper_step_over_reference"] = c.ms_per_step / ref_ms;
      j["paper_reference_ms_per_step"] = ref_ms;
    }
    j["scenes"] = rows;
  }
  // cost model (app/cost_model.hpp): per-stage coefficients for `check` / `run` predictions
  if (all || o.only == "cost") calibrate_cost_model(o.quick);
  std::string js = io::to_text(j);
  if (!o.json.empty()) io::write_file_atomic(o.json, js);
  return kOk;
}

}  // namespace je::app
