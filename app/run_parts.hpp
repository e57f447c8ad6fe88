#pragma once
// [SECTION] The parts of `jeterosion run` / `check` (internal to app/): the run folder and its
// series files (run_folder.cpp), progress and frames (here), the summary's JSON blocks, the
// results block and `check`'s counts (run_report.cpp). run.cpp drives them (run_main).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/colour_range.hpp"
#include "render/frame_renderer.hpp"
#include "render/png.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/io/vtk.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::app::run_parts {

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A progress line for a bed deposition (dem::build_bed), on stderr, at most one per `every_s`
// of wall time: a Table-1 bed of 1 mm grains deposits for tens of minutes.
inline dem::BedProgressFn bed_progress_printer(double every_s = 10.0) {
  const double t0 = now_s();
  return [t0, every_s, last = t0](const dem::BedProgress& p) mutable {
    const double t = now_s();
    if (t - last < every_s) return;
    last = t;
    const dem::FastestGrain f = p.disks ? dem::fastest_grain(*p.disks) : dem::FastestGrain{};
    std::fprintf(stderr,
                 "  bed deposition: phase %d of 2 (%s), %.3g s simulated, %zu DEM steps, %zu grains, fastest "
                 "%.3g m/s (grain %zu at x = %.4g m, %.1f D below the top; settled below %.3g m/s held %.3g s: %.0f %%), "
                 "%.0f s wall\n",
                 p.phase, p.phase == 1 ? "fall and settle" : "trimmed to the bed height, settle again", p.time_s,
                 p.steps, p.grains, p.max_speed, f.index, f.x, f.depth_d, p.stop_speed, p.hold_s,
                 p.hold_s > 0 ? 100.0 * std::min(1.0, p.calm_s / p.hold_s) : 0.0, t - t0);
  };
}

// ---- run_folder.cpp
inline constexpr const char* kRunMarker = ".jeterosion_run";
void validate_out(const std::string& dir, bool force);
void prepare_out(const std::string& dir, bool force, const std::string& scene);
double available_memory_bytes();

// Series files grow as the run goes: after each output the new rows are appended and the file
// is closed (flushed to the OS), so a run killed at any point keeps every row it had sampled.
struct SeriesWriter {
  std::map<std::string, std::size_t> written;  // rows already in each file
  void sync(const std::string& dir, const std::map<std::string, io::CsvTable>& series) {
    for (auto& [name, table] : series) {
      const std::string path = dir + "/series/" + name + ".csv";
      auto it = written.find(name);
      if (it == written.end()) {
        io::write_file_atomic(path, table.str());
        written[name] = table.rows();
      } else if (table.rows() > it->second) {
        io::append_file(path, table.rows_str(it->second));
        it->second = table.rows();
      }
    }
  }
};

// ---------------------------------------------------------------------------------------
// [SECTION] Progress: a bar on a terminal, one plain line every few seconds otherwise.
// ---------------------------------------------------------------------------------------
struct Progress {
  bool tty = isatty(2);
  bool quiet = false;
  double t_start = now_s(), last = 0;
  void update(const sim::Simulation& s, bool final = false) {
    if (quiet) return;
    double now = now_s(), el = now - t_start;
    if (!final && now - last < (tty ? 0.25 : 5.0)) return;
    last = now;
    double frac = std::min(1.0, s.time() / s.spec().duration);
    double sps = el > 0 ? s.steps() / el : 0, mlups = sps * double(s.cells()) * 1e-6;
    // An ETA from the first steps is noise (start-up, first frame, cache warm-up): shown from
    // kEtaFrom of the run on, "--" before.
    char eta[32] = "--";
    if (frac >= kEtaFrom) std::snprintf(eta, sizeof eta, "%.0f s", el * (1 - frac) / frac);
    // onset scenes: how near the leading candidate is to the threshold (100 %: it moved)
    char lead[48] = "";
    if (const auto l = s.onset_leader(); l.progress >= 0)
      std::snprintf(lead, sizeof lead, "%sonset lead %.0f %%", tty ? "  " : ", ", 100 * std::min(l.progress, 1.0));
    if (tty) {
      int w = 30, k = int(frac * w);
      std::fprintf(stderr, "\r  [%.*s%*s] %5.1f%%  t = %.4g s  %.0f steps/s  %.1f MLUPS%s  ETA %s   ", k,
                   "##############################", w - k, "", 100 * frac, s.time(), sps, mlups, lead, eta);
      if (final) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "  t = %.4g / %.4g s (%.1f%%), step %llu, %.0f steps/s, %.1f MLUPS%s, ETA %s\n", s.time(),
                   s.spec().duration, 100 * frac, (unsigned long long)s.steps(), sps, mlups, lead, eta);
    }
  }
  static constexpr double kEtaFrom = 0.03;
  // The bar's last word: why it ends where it ends (a run stopped at onset ends at 45 %, say).
  void stopped(const sim::Simulation& s, const std::string& why) const {
    if (quiet) return;
    const bool early = s.time() < s.spec().duration - 0.5 * s.dt();
    std::fprintf(stderr, "  %s at t = %.6g s (%.1f %% of scene.duration = %.6g s): %s\n", early ? "stopped" : "ended", s.time(),
                 100 * std::min(1.0, s.time() / s.spec().duration), s.spec().duration, why.c_str());
  }
};

// ---------------------------------------------------------------------------------------
// [SECTION] Frames: fixed colour range per run (from the scene's physics scales, so a movie
// does not flicker and the first, still frame does not set a zero range).
// ---------------------------------------------------------------------------------------
struct FrameWriter {
  std::unique_ptr<render::FrameRenderer> r;
  std::map<std::string, render::ColourRange> range;
  int index = 0;
  double seconds = 0, png_seconds = 0;

  render::ColourRange physical_range(const scene::SceneSpec& s, const std::string& f, const sim::Simulation&) {
    double u = 0, b = s.dx * 10;
    for (auto& in : s.inlets) {
      u = std::max(u, in.max_over(s.duration));
      b = in.width;
    }
    if (u <= 0) u = std::max(std::abs(s.fluid.initial_velocity), 1e-3);
    if (f == "speed" || f == "hot_spots") return {0.f, float(1.05 * u)};
    if (f == "ux" || f == "uy") return {float(-1.05 * u), float(1.05 * u)};
    if (f == "pressure") return {float(-0.5 * s.fluid.density * u * u), float(0.5 * s.fluid.density * u * u)};
    // shear stress of that shear layer, rho nu u / (b/2) (the vorticity frames' scale times rho nu)
    if (f == "shear") return {0.f, float(2 * s.fluid.density * s.fluid.viscosity * u / b)};
    return {float(-2 * u / b), float(2 * u / b)};  // vorticity: shear layer u / (b/2)
  }

  std::uint64_t last_steps = ~std::uint64_t(0);  // sim.steps() of the last cadence frame

  // frames/<field>_<index>.png, or frames/<prefix><field>.png for a named frame ("final_")
  static std::string frame_path(const std::string& dir, const std::string& prefix, const std::string& f, int index) {
    char name[512];
    if (prefix.empty())
      std::snprintf(name, sizeof name, "%s/frames/%s_%05d.png", dir.c_str(), f.c_str(), index);
    else
      std::snprintf(name, sizeof name, "%s/frames/%s%s.png", dir.c_str(), prefix.c_str(), f.c_str());
    return name;
  }

  void write(sim::Simulation& sim, const std::string& dir, const std::string& prefix = "") {
    const auto& s = sim.spec();
    if (s.output.frames.empty()) return;
    double t0 = now_s();
    if (!prefix.empty() && index > 0 && sim.steps() == last_steps) {
      // the named frame is the last cadence frame: copy it instead of rendering it again
      bool copied = true;
      for (auto& f : s.output.frames) {
        std::error_code ec;
        std::filesystem::copy_file(frame_path(dir, "", f, index - 1), frame_path(dir, prefix, f, 0),
                                   std::filesystem::copy_options::overwrite_existing, ec);
        copied = copied && !ec;
      }
      if (copied) {
        seconds += now_s() - t0;
        return;
      }
    }
    if (!r) r = std::make_unique<render::FrameRenderer>(s.output.frame_width, s.output.frame_height);
    FrameView v = sim.view();
    for (auto& f : s.output.frames) {
      if (!range.count(f)) range[f] = physical_range(s, f, sim);
      render::FrameStyle st;
      st.field = f;
      st.lo = range[f].lo;
      st.hi = range[f].hi;
      st.arrows = s.output.arrows && f == "speed";
      st.grain_colour = s.output.grain_colour;
      st.theme = s.output.theme;
      render::Image img = r->render(v, st);
      double tp = now_s();
      render::write_png(frame_path(dir, prefix, f, index), img, 1);
      png_seconds += now_s() - tp;
    }
    if (prefix.empty()) {
      ++index;
      last_steps = sim.steps();
    }
    seconds += now_s() - t0;
  }
};

// ---- run_checkpoint.cpp: the output loop's own state, saved with each checkpoint so a
// restarted run numbers its frames, snapshots and .pvd entries on from where it left off.
struct LoopState {
  int frame_index = 0;
  std::uint64_t last_frame_steps = ~std::uint64_t(0);
  double next_out = 0;
  bool have_last_good = false;
  double last_good_time = -1;
  bool onset_announced = false;
  std::string save(io::VtkSeries* vtk) const;
  // throws InputError(path, "--restart", ...); vtk is created (in vtk_dir) when the run had one
  void load(const std::string& bytes, const std::string& path, std::optional<io::VtkSeries>& vtk,
            const std::string& vtk_dir);
};
// RUNDIR of RUNDIR/checkpoints/NAME.jeck when RUNDIR is a run folder (has the marker), else "".
std::string restart_folder(const std::string& checkpoint);
// Removes the numbered outputs (frames, snapshots, vtk) from `index` on and the final_ frames.
void drop_outputs_from(const std::string& out, int index);
struct Checkpoints {
  bool enabled = true;
  std::size_t bytes = 0;  // size of the last one
  double seconds = 0;     // all writes (serialise, write, rename; last_good copy)
  int writes = 0;
  void write(sim::Simulation& sim, const std::string& out, const LoopState& st, io::VtkSeries* vtk, bool last_good);
};
// `check`: size and cost of the checkpoints (grains: the count check prints).
void print_checkpoint_estimate(const scene::SceneSpec& s, const units::Preflight& p, double grains);

// ---- run_report.cpp
io::Json units_json(const units::Preflight& p);
io::Json scene_echo(const scene::SceneSpec& s);
io::Json plan_json(const sim::StepPlan& plan);
void print_plan(const sim::Simulation& sim);
void print_breakdown(const sim::Simulation& sim, double frames_s, double wall);
double scalar(const sim::Simulation& sim, const std::string& key, double fallback = NAN);
struct Mover {
  double id, t, x_over_H, u;
};
std::vector<Mover> first_movers(const io::Json& r);
std::string mover_line(const Mover& m);
void print_results(const sim::Simulation& sim, const io::Json& r, const std::string& stop_reason);
bool is_note(const std::string& w);
std::vector<std::string> build_notes(const sim::Simulation& sim);
std::vector<std::string> run_warnings(const sim::Simulation& sim);
double generated_bed_estimate(const scene::SceneSpec& s);
double print_grain_count(const scene::SceneSpec& s);  // returns the (estimated) grain count
void print_snapping(const scene::SceneSpec& s);

}  // namespace je::app::run_parts
