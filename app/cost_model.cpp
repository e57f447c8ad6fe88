// Cost model: counts from the scene, coefficients per stage, calibration (see cost_model.hpp).
#include "app/cost_model.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "render/frame_renderer.hpp"
#include "sim/dem/bed.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/units/preflight.hpp"

namespace fs = std::filesystem;

namespace je::app {

namespace {
const char* kModels[] = {"bgk", "trt", "mrt"};
const char* kPrecisions[] = {"double", "float"};
std::string cell_key(int model, int precision) {
  return std::string(kModels[std::clamp(model, 0, 2)]) + "/" + kPrecisions[std::clamp(precision, 0, 1)];
}
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double perimeter_cells(const std::vector<double>& rh, double dx) {
  double p = 0;
  for (double r : rh) p += 2 * std::numbers::pi * r / dx;
  return p;
}
}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] Counts
// ---------------------------------------------------------------------------------------
CostInputs cost_inputs(const scene::SceneSpec& s) {
  using scene::Effect;
  CostInputs in;
  auto pre = units::preflight(s);
  in.fluid = s.has(Effect::Fluid);
  in.coupled = s.has(Effect::Coupling);
  in.collision = int(s.fluid.collision);
  in.precision = int(s.fluid.precision);
  if (in.fluid) {
    in.cells = std::round(s.lx / s.dx) * std::round(s.ly / s.dx);
    in.steps = std::ceil(s.duration / pre.scale.dt - 0.5);
    in.lattice_bytes = in.cells * 2 * 9 * (s.fluid.precision == scene::Precision::Float ? 4 : 8);
  } else {
    in.steps = pre.dem_dt > 0 ? std::ceil(s.duration / pre.dem_dt) : 0;
  }
  in.subcycles = in.fluid && s.has(Effect::Grains) ? std::max(1, pre.subcycles) : 1;
  if (s.has(Effect::Obstacles)) {
    const bool generated = s.obstacles.empty() && s.obstacle_bed.empty() && s.grains.mean_diameter > 0;
    if (generated) {  // not built: its perimeter from the area it covers
      const double dmin = 2 * s.grains.mean_diameter / (1 + s.grains.polydispersity);
      const double dmax = s.grains.polydispersity * dmin, d = s.grains.mean_diameter;
      const double area = std::numbers::pi / 4 * (d * d + (dmax - dmin) * (dmax - dmin) / 12);
      const double n = 0.82 * s.lx * s.grains.bed_height / area;
      in.fixed_link_cells = n * std::numbers::pi * d * s.grains.hydraulic_radius_factor / s.dx;
      in.generated_grains = n;
    } else {
      in.fixed_link_cells = perimeter_cells(sim::load_fixed_disks(s).rh, s.dx);
    }
  }
  if (s.has(Effect::Grains)) {
    const bool generated = s.grains.list.empty() && s.grains.bed_file.empty() && s.grains.mean_diameter > 0;
    if (generated) {
      // 2D random packing of polydisperse disks covers ~0.82 of the bed's area; D uniform in
      // [D_min, D_max] gives a mean disk area (pi/4)(D^2 + (D_max - D_min)^2 / 12)
      const double dmin = 2 * s.grains.mean_diameter / (1 + s.grains.polydispersity);
      const double dmax = s.grains.polydispersity * dmin, d = s.grains.mean_diameter;
      const double area = std::numbers::pi / 4 * (d * d + (dmax - dmin) * (dmax - dmin) / 12);
      in.grains = 0.82 * s.lx * s.grains.bed_height / area;
      in.generated_grains = in.grains;
      if (in.coupled) in.moving_link_cells = in.grains * std::numbers::pi * d * s.grains.hydraulic_radius_factor / s.dx;
    } else {
      auto g = sim::load_grains(s);
      in.grains = double(g.size());
      if (in.coupled) in.moving_link_cells = perimeter_cells(g.rh, s.dx);
    }
    in.contacts = 3 * in.grains;
    if (s.grains.settle_time > 0 && pre.dem_dt > 0) in.settle_steps = std::ceil(s.grains.settle_time / pre.dem_dt);
  }
  if (in.fluid && !s.output.frames.empty()) {
    const double every = s.output.every > 0 ? s.output.every : s.duration;
    in.frames = (std::floor(s.duration / every + 1e-9) + 1) * double(s.output.frames.size());
    in.pixels = double(s.output.frame_width) * s.output.frame_height;
  }
  in.full_duration_bound = s.onset.stop_at_onset || s.analysis.steady_tolerance > 0;
  return in;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Prediction
// ---------------------------------------------------------------------------------------
double predict_memory_bytes(const CostInputs& in) {
  const double real = in.precision == 1 ? 4 : 8;
  double m = 0;
  if (in.fluid) m += in.cells * (2 * 9 * real + 2) + in.cells * 24;
  m += (in.fixed_link_cells + in.moving_link_cells) * 4 * 48;
  m += in.grains * 400;
  return m;
}

CostPrediction predict(const CostInputs& in, const CostCoefficients& c) {
  CostPrediction p;
  auto it = c.c_cell.find(cell_key(in.collision, in.precision));
  const double cc = it != c.c_cell.end() ? it->second : 0.0;
  p.stage_s["setup"] = c.t_setup;
  p.stage_s["bed"] = in.generated_grains * c.c_bed_grain;
  p.stage_s["settle"] = in.settle_steps * in.grains * c.c_grain_dry;
  if (in.fluid) {
    p.stage_s["lbm"] = in.steps * in.cells * cc;
    const double m = link_memory_factor(in.lattice_bytes);
    p.stage_s["fixed_links"] = in.steps * in.fixed_link_cells * c.c_fixed * m;
    p.stage_s["moving_links"] = in.steps * in.moving_link_cells * c.c_moving * m;
    p.stage_s["dem"] = in.steps * in.subcycles * in.grains * c.c_grain;
    p.stage_s["frames"] = in.frames * (in.cells * c.c_field + in.pixels * c.c_pixel);
  } else {
    p.stage_s["dem"] = in.steps * in.grains * c.c_grain_dry;
  }
  for (auto& [k, v] : p.stage_s) p.wall_s += v;
  p.data_memory_bytes = predict_memory_bytes(in);
  p.memory_bytes = p.data_memory_bytes + kProcessBytes;
  p.upper_bound = in.full_duration_bound;
  return p;
}

CostCoefficients default_coefficients(int threads) {
  // From `jeterosion bench` on the 2-core development machine, nothing else running
  // (2026-12-15, 2 threads; README "Benchmarks"): bulk kernel MLUPS on 2000^2 plus the ~5 % of
  // lbm.boundary and the guard; per link cell from the paper's fixed-bed scene (fixed_links
  // 1.124 ms per step over 2,494 disks of 32.8 link cells, 109 MB lattice: m = 3.18) and the
  // erosion-onset scene (grain_links + solid_map 0.147 ms per step over 284 grains of 16.2 link
  // cells, 5.2 MB: m = 1.10; DEM 0.043 ms per step over 2 sub-cycles x 284 grains); frames ~ 30 ms each at 1024 x 768 (render + PNG); the deposition
  // of a Table-1 bed ~ 76,000 DEM steps of the whole bed (5.8 ms per grain).
  CostCoefficients c;
  c.threads = 2;
  // mrt/double: the mean of the shipped scenes' bulk stages (5.0e-9 s on the erosion-onset
  // lattice, 5.95e-9 on the paper's onset lattice, 6.7e-9 on the paper's fixed bed, whose kernel
  // also skips solid cells); the others in the ratios of the 2000^2 bench
  c.c_cell = {{"bgk/double", 5.6e-9}, {"trt/double", 5.8e-9}, {"mrt/double", 5.9e-9},
              {"bgk/float", 2.8e-9},  {"trt/float", 2.9e-9},  {"mrt/float", 3.0e-9}};
  c.c_fixed = 4.3e-9;
  c.c_moving = 2.9e-8;
  c.c_grain = 7.6e-8;
  c.c_grain_dry = 7.6e-8;
  c.c_bed_grain = 5.8e-3;
  c.c_field = 1.0e-8;
  c.c_pixel = 3.5e-8;
  c.t_setup = 0.25;  // process start, lattice allocation, summary and end-of-run plots (free_jet_ci: 0.27 s)
  if (threads != 2) {  // nearest measured count scaled by the thread ratio (rough)
    const double f = 2.0 / std::max(1, threads);
    for (auto& [k, v] : c.c_cell) v *= f;
    c.c_fixed *= f;
    c.c_moving *= f;
    c.c_grain *= f;
    c.c_field *= f;
    c.threads = threads;
  }
  return c;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Calibration file: {"threads": {"2": {coefficients}, ...}} (written by io::Json)
// ---------------------------------------------------------------------------------------
std::string cost_model_path() {
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return std::string(x) + "/jeterosion/cost_model.json";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.local/share/jeterosion/cost_model.json";
  return "";
}

namespace {
io::Json to_json(const CostCoefficients& c) {
  io::Json j = io::Json::object();
  for (auto& [k, v] : c.c_cell) j["c_cell_s_per_cell_step"][k] = v;
  j["c_fixed_s_per_link_cell_step"] = c.c_fixed;
  j["c_moving_s_per_link_cell_step"] = c.c_moving;
  j["c_grain_s_per_grain_substep"] = c.c_grain;
  j["c_grain_dry_s_per_grain_step"] = c.c_grain_dry;
  j["c_bed_s_per_generated_grain"] = c.c_bed_grain;
  j["c_field_s_per_cell_frame"] = c.c_field;
  j["c_pixel_s_per_pixel_frame"] = c.c_pixel;
  j["t_setup_s"] = c.t_setup;
  return j;
}
// Reads one thread count's block of our own file (nlohmann-json); false when the block or one
// of its coefficients is missing, negative or not a number (a file that is not JSON too).
bool parse_block(const std::string& text, int threads, CostCoefficients& c) {
  const io::Json j = io::Json::parse(text, nullptr, false);
  if (j.is_discarded()) return false;
  const std::string block = "/threads/" + std::to_string(threads) + "/";
  auto num = [&](const std::string& key, double& out) {
    out = io::number_at(j, block + key);
    return std::isfinite(out) && out >= 0;
  };
  auto pointer_token = [](std::string k) {  // a '/' in a key is "~1" in a JSON pointer (RFC 6901)
    for (std::size_t i; (i = k.find('/')) != std::string::npos;) k.replace(i, 1, "~1");
    return k;
  };
  bool ok = true;
  for (int m = 0; m < 3; ++m)
    for (int p = 0; p < 2; ++p)
      ok = num("c_cell_s_per_cell_step/" + pointer_token(cell_key(m, p)), c.c_cell[cell_key(m, p)]) && ok;
  ok = num("c_fixed_s_per_link_cell_step", c.c_fixed) && ok;
  ok = num("c_moving_s_per_link_cell_step", c.c_moving) && ok;
  ok = num("c_grain_s_per_grain_substep", c.c_grain) && ok;
  ok = num("c_grain_dry_s_per_grain_step", c.c_grain_dry) && ok;
  ok = num("c_bed_s_per_generated_grain", c.c_bed_grain) && ok;
  ok = num("c_field_s_per_cell_frame", c.c_field) && ok;
  ok = num("c_pixel_s_per_pixel_frame", c.c_pixel) && ok;
  ok = num("t_setup_s", c.t_setup) && ok;
  c.threads = threads;
  return ok;
}
std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

CostCoefficients load_coefficients(int threads, std::string* source) {
  const std::string path = cost_model_path();
  if (!path.empty() && fs::exists(path)) {
    const std::string text = read_text(path);
    CostCoefficients c = default_coefficients(2);
    if (parse_block(text, threads, c)) {
      if (source) *source = "calibrated (" + path + ", " + std::to_string(threads) + " threads)";
      return c;
    }
    for (int d = 1; d <= 64; ++d)
      for (int t : {threads - d, threads + d})
        if (t >= 1 && parse_block(text, t, c)) {
          const double f = double(t) / threads;
          for (auto& [k, v] : c.c_cell) v *= f;
          c.c_fixed *= f;
          c.c_moving *= f;
          c.c_grain *= f;
          c.c_field *= f;
          if (source)
            *source = "calibrated for " + std::to_string(t) + " threads (" + path + "), scaled to " +
                      std::to_string(threads) + " (rough)";
          return c;
        }
  }
  if (source)
    *source = threads == 2 ? "built-in defaults (2 threads, development machine; run `jeterosion bench` to calibrate)"
                           : "built-in defaults for 2 threads scaled to " + std::to_string(threads) +
                                 " (rough; run `jeterosion bench` to calibrate)";
  return default_coefficients(threads);
}

CostPrediction predict_scene_cost(const scene::SceneSpec& s, int threads) {
  std::string src;
  auto c = load_coefficients(threads, &src);
  auto p = predict(cost_inputs(s), c);
  p.source = src;
  return p;
}

std::string format_prediction(const CostPrediction& p) {
  char b[512];
  std::string stages;
  for (auto& [k, v] : p.stage_s)
    if (v >= 0.005 * p.wall_s && v > 0) {
      char e[64];
      std::snprintf(e, sizeof e, "%s%s %.3g s", stages.empty() ? "" : ", ", k.c_str(), v);
      stages += e;
    }
  std::snprintf(b, sizeof b, "predicted cost: %s%.3g s wall (%s), memory %.3g MB (data %.3g MB); cost model: %s%s\n",
                p.upper_bound ? "up to " : "", p.wall_s, stages.c_str(), p.memory_bytes * 1e-6,
                p.data_memory_bytes * 1e-6, p.source.c_str(),
                p.upper_bound ? "; the run may stop earlier (at onset or when steady)" : "");
  return b;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Calibration: each coefficient from the step plan's own stage timers.
// ---------------------------------------------------------------------------------------
namespace {
std::string box_scene(const char* model, const char* prec, double duration, const std::string& extra,
                      const char* effects) {
  char b[1024];
  std::snprintf(b, sizeof b, R"([scene]
name = "cost_calibration"
effects = [%s]
duration = %g
[domain]
size = [0.12, 0.06]
dx = 3e-4
[fluid]
density = 1000.0
viscosity = 1e-4
collision = "%s"
precision = "%s"
lattice_speed = 10.0
[boundary]
left = "outlet"
right = "outlet"
bottom = "wall"
top = "wall"
[[inlet]]
side = "top"
center = 0.06
width = 0.005
profile = "poiseuille"
velocity = 0.3
)",
                effects, duration, model, prec);
  return b + extra;
}
double stage_sum(const sim::Simulation& s, std::initializer_list<const char*> names) {
  double t = 0;
  for (auto& st : s.plan().stages())
    for (auto* n : names)
      if (st.name == n) t += st.seconds;
  return t;
}
}  // namespace

CostCoefficients calibrate_cost_model(bool quick) {
  const int threads = omp_get_max_threads();
  CostCoefficients c = default_coefficients(2);
  c.threads = threads;
  const double dur = quick ? 0.004 : 0.015;  // 133 or 500 steps at dt = 3e-5 s
  const int reps = quick ? 1 : 3;
  std::printf("cost model calibration (%d threads; 400 x 200 cells)\n", threads);
  // fluid: c_cell per model and precision (stream_collide + boundary + guard)
  for (int m = 0; m < 3; ++m)
    for (int p = 0; p < 2; ++p) {
      auto spec = scene::parse_scene_text(box_scene(kModels[m], kPrecisions[p], dur, "", "\"fluid\""), "calibration");
      double best = HUGE_VAL;
      for (int rep = 0; rep < reps; ++rep) {  // best of reps: the least load-disturbed
        sim::Simulation s(spec);
        while (!s.finished()) s.step();
        const double t = stage_sum(s, {"lbm.stream_collide", "lbm.boundary", "probe.guard"});
        best = std::min(best, t / (double(s.steps()) * double(s.cells())));
      }
      c.c_cell[cell_key(m, p)] = best;
      std::printf("  %-12s %.3g s per cell-step (%.1f MLUPS)\n", cell_key(m, p).c_str(), c.c_cell[cell_key(m, p)],
                  1e-6 / c.c_cell[cell_key(m, p)]);
    }
  // fixed disks: 40 obstacles of radius 2 mm
  {
    std::string ob;
    for (int i = 0; i < 20; ++i)
      for (int k = 0; k < 2; ++k) {
        char e[128];
        std::snprintf(e, sizeof e, "[[obstacle]]\ncenter = [%g, %g]\nradius = 0.002\n", 0.004 + 0.0058 * i,
                      0.003 + 0.005 * k);
        ob += e;
      }
    auto spec = scene::parse_scene_text(box_scene("mrt", "double", dur, ob, "\"fluid\", \"obstacles\""), "calibration");
    const double links = perimeter_cells(sim::load_fixed_disks(spec).rh, spec.dx);
    c.c_fixed = HUGE_VAL;
    for (int rep = 0; rep < reps; ++rep) {
      sim::Simulation s(spec);
      while (!s.finished()) s.step();
      const double m = link_memory_factor(double(s.cells()) * 2 * 9 * 8);
      c.c_fixed = std::min(c.c_fixed, stage_sum(s, {"coupling.fixed_links"}) / (double(s.steps()) * links * m));
    }
    std::printf("  fixed links  %.3g s per link-cell-step\n", c.c_fixed);
  }
  // coupled grains: 2 rows of 38 grains (D 3 mm) resting on the bottom wall
  {
    std::string gr = "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
                     "[gravity]\ng = [0.0, -9.81]\n[coupling]\nwall = \"bouzidi\"\nmax_subcycles = 2\n";
    for (int i = 0; i < 38; ++i)
      for (int k = 0; k < 2; ++k) {
        char e[160];
        std::snprintf(e, sizeof e, "[[grain]]\ncenter = [%g, %g]\nradius = 0.0015\n", 0.0025 + 0.00305 * i + 0.0015 * k,
                      0.0015 + 0.0026 * k);
        gr += e;
      }
    auto spec = scene::parse_scene_text(
        box_scene("mrt", "double", dur, gr, "\"fluid\", \"grains\", \"gravity\", \"coupling\""), "calibration");
    const double links = perimeter_cells(sim::load_grains(spec).rh, spec.dx);
    c.c_moving = c.c_grain = HUGE_VAL;
    for (int rep = 0; rep < reps; ++rep) {
      sim::Simulation s(spec);
      while (!s.finished()) s.step();
      const double n = double(s.grain_count()), steps = double(s.steps()), sub = s.plan().subcycles();
      const double m = link_memory_factor(double(s.cells()) * 2 * 9 * 8);
      c.c_moving =
          std::min(c.c_moving, stage_sum(s, {"coupling.grain_links", "coupling.solid_map"}) / (steps * links * m));
      c.c_grain = std::min(c.c_grain, stage_sum(s, {"dem.body_force", "dem.neighbours", "dem.contacts",
                                                    "dem.integrate", "probe.onset"}) / (steps * sub * n));
    }
    c.c_grain_dry = c.c_grain;  // settling runs the same DEM kernels, one step per grain-step
    std::printf("  moving links %.3g s per link-cell-step; DEM %.3g s per grain-substep\n", c.c_moving, c.c_grain);
  }
  // generated bed: deposition of a small Table-1 bed
  {
    dem::BedSpec b;
    b.width = 0.06;
    b.height = quick ? 0.008 : 0.015;
    b.mean_diameter = 3e-3;
    b.polydispersity = 1.5;
    b.density = 2230;
    b.contact.kn = 1.1e5;
    b.contact.ks = 1.1e5;
    b.contact.mu = 0.3;
    b.settle_speed_fraction = 0.02;
    b.max_time = 20;
    b.seed = 2;
    double t0 = now_s();
    auto bed = dem::build_bed(b);
    c.c_bed_grain = (now_s() - t0) / double(std::max<std::size_t>(1, bed.disks.size()));
    std::printf("  bed          %.3g s per generated grain (%zu grains)\n", c.c_bed_grain, bed.disks.size());
  }
  // frames: derived fields and one 1024 x 768 speed frame
  try {
    auto spec = scene::parse_scene_text(box_scene("mrt", "double", dur, "", "\"fluid\""), "calibration");
    sim::Simulation s(spec);
    for (int i = 0; i < 10; ++i) s.step();
    double t0 = now_s();
    for (int i = 0; i < 3; ++i) {
      s.step();
      s.compute_fields();
    }
    c.c_field = (now_s() - t0) / 3 / double(s.cells());
    render::FrameRenderer r(1024, 768);
    render::FrameStyle st;
    st.lo = 0;
    st.hi = 0.3f;
    auto v = s.view();
    r.render(v, st);  // warm-up (fonts, GL state): not timed
    t0 = now_s();
    for (int i = 0; i < 3; ++i) r.render(v, st);
    c.c_pixel = (now_s() - t0) / 3 / (1024.0 * 768.0);
    std::printf("  frames       %.3g s per cell (fields), %.3g s per pixel (render)\n", c.c_field, c.c_pixel);
  } catch (const std::exception& e) {
    std::printf("  frames       not measured (%s); built-in values kept\n", e.what());
  }
  // write: keep the other thread counts' blocks
  const std::string path = cost_model_path();
  if (!path.empty()) {
    std::string old = fs::exists(path) ? read_text(path) : "";
    io::Json j = io::Json::object();
    j["about"] = "jeterosion cost model coefficients (app/cost_model.hpp), written by `jeterosion bench`";
    for (int t = 1; t <= 256; ++t) {
      if (t == threads) {
        j["threads"][std::to_string(t)] = to_json(c);
        continue;
      }
      CostCoefficients o = default_coefficients(2);
      if (!old.empty() && parse_block(old, t, o)) j["threads"][std::to_string(t)] = to_json(o);
    }
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    io::write_file_atomic(path, io::to_text(j));
    std::printf("  written to %s\n", path.c_str());
  }
  return c;
}

}  // namespace je::app
