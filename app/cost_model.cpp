// Cost model: counts from the scene, coefficients per stage, the calibration file (see cost_model.hpp;
// the measurement itself is cost_calibration.cpp).
#include "app/cost_model.hpp"
#include "app/cost_model_detail.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/units/preflight.hpp"

namespace fs = std::filesystem;

namespace je::app {

namespace cost_detail {
const char* const kModels[] = {"bgk", "trt", "mrt"};
const char* const kPrecisions[] = {"double", "float"};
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
}  // namespace cost_detail
using namespace cost_detail;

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
      in.generated_diameter = d;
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
      in.generated_diameter = d;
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
  // c_bed_grain is fitted to 3 mm Table-1 beds; finer beds settle far longer than linearly in
  // their grains (more layers, and the last rattling grain sets the end; seed-dependent):
  // measured on 2 cores, 2 mm beds 90-730 s against 33 s predicted, the 1 mm bed of seed 1 not
  // settled after 59 min at 2 threads against 126 s predicted (2026-12-16).
  if (in.generated_grains > 0 && in.generated_diameter > 0 && in.generated_diameter < 2.5e-3)
    p.note = "the bed deposition estimate is fitted to 3 mm grains: beds of finer grains took 3-22x it (2 mm) and "
             "more than 25x (1 mm, not finished after 59 min on 2 cores); grains.deposition_viscous_cap = 0.25 "
             "settles them sooner (docs/contact_law.md); deposit once with `jeterosion bed` and pass the file as "
             "grains.bed";
  p.stage_s["settle"] = in.settle_steps * (in.grains * c.c_grain_dry + c.c_dem_step);
  if (in.fluid) {
    p.stage_s["lbm"] = in.steps * in.cells * cc;
    const double m = link_memory_factor(in.lattice_bytes);
    p.stage_s["fixed_links"] =
        in.fixed_link_cells > 0 ? in.steps * (in.fixed_link_cells * c.c_fixed * m + c.c_fixed_step) : 0.0;
    p.stage_s["moving_links"] =
        in.moving_link_cells > 0 ? in.steps * (in.moving_link_cells * c.c_moving * m + c.c_moving_step) : 0.0;
    p.stage_s["dem"] = in.steps * in.subcycles * in.grains * c.c_grain;
    p.stage_s["frames"] = in.frames * (in.cells * c.c_field + in.pixels * c.c_pixel);
  } else {
    p.stage_s["dem"] = in.steps * (in.grains * c.c_grain_dry + c.c_dem_step);
  }
  for (auto& [k, v] : p.stage_s) p.wall_s += v;
  p.data_memory_bytes = predict_memory_bytes(in);
  p.memory_bytes = p.data_memory_bytes + kProcessBytes;
  p.upper_bound = in.full_duration_bound;
  return p;
}

CostCoefficients default_coefficients(int threads) {
  // Fitted to the shipped scenes' own stage timers on the 2-core development machine, quiet,
  // 2 threads (2026-12-16, `jeterosion run SCENE` "time per stage"; the machine's speed itself
  // varied by up to ~1.7x between runs minutes apart, which bounds what any fit can promise):
  // bulk stages (stream_collide + boundary) per cell-step 3.24e-9 (jet_fixed_bed, 0.05 s),
  // 2.97e-9 (free_jet, 0.2 s), 4.16e-9 (critical_velocity, 0.5 s), 3.83e-9 (erosion_onset),
  // 4.41e-9 (erosion_onset_paper, 0.06 s): 3.8e-9; the models alike within 1 % and float 0.68x
  // (`bench --only cost`, 400 x 200). Moving links (grain_links + solid_map) per link cell and
  // step 1.92e-8 on erosion_onset (5.2 MB lattice) and critical_velocity, 3.98e-8 on the paper
  // onset lattice (109 MB): m = 1 + bytes / 92 MB through both, c_moving 1.82e-8. Fixed links
  // 0.589 ms per step over 2,494 disks of 32.8 link cells on the paper bed (m = 2.19): 3.3e-9.
  // DEM per grain-substep 6.1e-8 (paper) and 7.3e-8 (erosion_onset). Per-step fixed costs of
  // the link stages from the calibration's two-point fit (2-3 us). Frames ~ 30 ms each at
  // 1024 x 768 (render + PNG); the deposition of a Table-1 bed ~ 76,000 DEM steps of the whole
  // bed (5.8 ms per grain).
  CostCoefficients c;
  c.threads = 2;
  c.c_cell = {{"bgk/double", 3.8e-9}, {"trt/double", 3.8e-9}, {"mrt/double", 3.8e-9},
              {"bgk/float", 2.6e-9},  {"trt/float", 2.6e-9},  {"mrt/float", 2.6e-9}};
  c.c_fixed = 3.3e-9;
  c.c_moving = 1.82e-8;
  c.c_fixed_step = 2e-6;
  c.c_moving_step = 3e-6;
  c.c_grain = 7.0e-8;
  // dry DEM: the line through grain_pile.toml (6 grains, 7.2 us per step) and bed_small.toml
  // (69 grains, 9.1 us per step), quiet, 2 threads (scripts/cost_model_check.sh, time loop alone)
  c.c_grain_dry = 3.0e-8;
  c.c_dem_step = 7.0e-6;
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
    c.threads = threads;  // c_dem_step: fork/join cost, not scaled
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

namespace cost_detail {
io::Json to_json(const CostCoefficients& c) {
  io::Json j = io::Json::object();
  for (auto& [k, v] : c.c_cell) j["c_cell_s_per_cell_step"][k] = v;
  j["c_fixed_s_per_link_cell_step"] = c.c_fixed;
  j["c_moving_s_per_link_cell_step"] = c.c_moving;
  j["c_fixed_step_s_per_step"] = c.c_fixed_step;
  j["c_moving_step_s_per_step"] = c.c_moving_step;
  j["c_grain_s_per_grain_substep"] = c.c_grain;
  j["c_grain_dry_s_per_grain_step"] = c.c_grain_dry;
  j["c_dem_step_s_per_dry_step"] = c.c_dem_step;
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
  // optional: files written before these terms keep the defaults
  if (double v; num("c_dem_step_s_per_dry_step", v)) c.c_dem_step = v;
  if (double v; num("c_fixed_step_s_per_step", v)) c.c_fixed_step = v;
  if (double v; num("c_moving_step_s_per_step", v)) c.c_moving_step = v;
  c.threads = threads;
  return ok;
}
std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace cost_detail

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
  return p.note.empty() ? std::string(b) : std::string(b) + "  note: " + p.note + "\n";
}

}  // namespace je::app
