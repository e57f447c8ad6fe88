// `jeterosion run` and `jeterosion check`.
// [SECTION] Output folder  [SECTION] Progress  [SECTION] Frames  [SECTION] Summary  [SECTION] main loop
#include "app/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

#include "app/cost_model.hpp"
#include "app/plots.hpp"
#include "render/colour_range.hpp"
#include "render/frame_renderer.hpp"
#include "render/movie.hpp"
#include "render/png.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/io/vtk.hpp"
#include "sim/scene/parse.hpp"
#include "sim/scene/write.hpp"
#include "sim/simulation/simulation.hpp"

namespace fs = std::filesystem;

namespace je::app {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---------------------------------------------------------------------------------------
// [SECTION] Output folder: an existing non-empty folder is refused unless --force, so two
// runs never mix silently. --force replaces only a folder this program wrote: one that holds
// the run marker (kRunMarker), written first thing into every run folder. A plain file, a
// folder without the marker, or a path below a plain file is refused (exit 2) and left alone.
// ---------------------------------------------------------------------------------------
constexpr const char* kRunMarker = ".jeterosion_run";

// Everything that can refuse the folder, checked before anything is built or written.
void validate_out(const std::string& dir, bool force) {
  std::error_code ec;
  const fs::path p(dir);
  const auto st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw InputError(dir, "--out", "'" + dir + "' exists and is not a folder (a plain file or other); it is left "
                                     "alone, --force or not: choose another --out");
    if (fs::is_empty(p, ec)) return;
    if (!force)
      throw InputError(dir, "--out", "output folder '" + dir + "' exists and is not empty; pass --force to replace it "
                                     "(only a jeterosion run folder) or choose another with --out");
    if (!fs::is_regular_file(p / kRunMarker, ec))
      throw InputError(dir, "--out", "output folder '" + dir + "' is not a jeterosion run folder (it has no " +
                                         std::string(kRunMarker) + " marker), so --force does not replace it; "
                                         "remove it yourself or choose another --out");
    if (::access(dir.c_str(), W_OK) != 0)
      throw InputError(dir, "--out", "output folder '" + dir + "' is not writable");
    return;
  }
  // a new folder: the nearest existing ancestor must be a writable folder
  fs::path a = p.has_parent_path() ? p.parent_path() : fs::path(".");
  while (!a.empty() && !fs::exists(a, ec)) a = a.parent_path();
  if (a.empty()) a = ".";
  if (!fs::is_directory(a, ec))
    throw InputError(dir, "--out", "cannot create output folder '" + dir + "': '" + a.string() +
                                       "' is a plain file, not a folder; choose another --out");
  if (::access(a.c_str(), W_OK) != 0)
    throw InputError(dir, "--out", "cannot create output folder '" + dir + "': no write permission in '" +
                                       a.string() + "'; choose another --out");
}

void prepare_out(const std::string& dir, bool force, const std::string& scene) {
  validate_out(dir, force);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    fs::remove_all(dir, ec);  // validate_out found the run marker
    if (ec) throw InputError(dir, "--out", "cannot clear '" + dir + "': " + ec.message());
  }
  for (const char* sub : {"", "series", "frames", "plots", "snapshots"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw InputError(dir, "--out", "cannot create '" + (fs::path(dir) / sub).string() + "': " + ec.message());
  }
  io::write_file_atomic((fs::path(dir) / kRunMarker).string(),
                        std::string("jeterosion run folder (") + JE_VERSION + "); scene " + scene +
                            "\nThis marker lets `jeterosion run --force` replace this folder.\n");
}

// Memory the machine can give this process now: the smaller of MemAvailable (/proc/meminfo) and
// the room left under a cgroup v2 limit (containers). 0 when neither can be read.
double available_memory_bytes() {
  double avail = 0;
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kb = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) avail = double(kb) * 1024;
    }
    std::fclose(f);
  }
  auto read_num = [](const char* path) -> double {
    std::FILE* f = std::fopen(path, "r");
    if (!f) return -1;
    char b[64] = {};
    double v = -1;
    if (std::fgets(b, sizeof b, f) && b[0] >= '0' && b[0] <= '9') v = std::atof(b);
    std::fclose(f);
    return v;
  };
  const double max = read_num("/sys/fs/cgroup/memory.max"), cur = read_num("/sys/fs/cgroup/memory.current");
  if (max > 0 && cur >= 0) avail = avail > 0 ? std::min(avail, max - cur) : max - cur;
  return avail;
}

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
    if (tty) {
      int w = 30, k = int(frac * w);
      std::fprintf(stderr, "\r  [%.*s%*s] %5.1f%%  t = %.4g s  %.0f steps/s  %.1f MLUPS  ETA %s   ", k,
                   "##############################", w - k, "", 100 * frac, s.time(), sps, mlups, eta);
      if (final) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "  t = %.4g / %.4g s (%.1f%%), step %llu, %.0f steps/s, %.1f MLUPS, ETA %s\n", s.time(),
                   s.spec().duration, 100 * frac, (unsigned long long)s.steps(), sps, mlups, eta);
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

io::Json units_json(const units::Preflight& p) {
  io::Json j = io::Json::object();
  for (auto& r : p.rows) {
    io::Json e = io::Json::object();
    e["value"] = r.value;
    e["unit"] = r.unit;
    e["label"] = r.label;
    j[r.key] = e;
  }
  return j;
}

io::Json scene_echo(const scene::SceneSpec& s) {
  io::Json j = io::Json::object();
  j["file"] = s.file;
  j["name"] = s.name;
  j["effects"] = s.effects.names();
  j["duration_s"] = s.duration;
  j["seed"] = double(s.seed);
  j["domain_size_m"] = std::vector<double>{s.lx, s.ly};
  j["dx_m"] = s.dx;
  if (s.has(scene::Effect::Fluid)) {
    j["fluid"]["density_kg_per_m3"] = s.fluid.density;
    j["fluid"]["viscosity_m2_per_s"] = s.fluid.viscosity;
    j["fluid"]["collision"] = scene::name_of(s.fluid.collision);
    j["fluid"]["lattice_speed_m_per_s"] = s.fluid.lattice_speed;
    j["fluid"]["precision"] = scene::name_of(s.fluid.precision);
    io::Json b = io::Json::object();
    for (int i = 0; i < 4; ++i) b[scene::name_of(scene::Side(i))] = scene::name_of(s.sides[i]);
    j["boundary"] = b;
    io::Json ins = io::Json::array();
    for (auto& in : s.inlets) {
      io::Json e = io::Json::object();
      e["side"] = scene::name_of(in.side);
      e["center_m"] = in.center;
      e["width_m"] = in.width;
      e["profile"] = scene::name_of(in.profile);
      e["velocity_m_per_s"] = in.velocity;
      e["ramp_m_per_s2"] = in.ramp;
      e["ramp_start_s"] = in.ramp_start;
      ins.push_back(e);
    }
    j["inlets"] = ins;
  }
  if (s.has(scene::Effect::Grains) || s.has(scene::Effect::Obstacles)) {
    j["grains"]["density_kg_per_m3"] = s.grains.density;
    j["grains"]["kn_N_per_m_per_m"] = s.grains.contact.kn;
    j["grains"]["ks_N_s_per_m_per_m"] = s.grains.contact.ks;
    j["grains"]["friction"] = s.grains.contact.friction;
    j["grains"]["rolling_friction"] = s.grains.contact.rolling_friction;
    j["grains"]["hydraulic_radius_factor"] = s.grains.hydraulic_radius_factor;
  }
  if (s.has(scene::Effect::Coupling)) {
    j["coupling"]["wall"] = scene::name_of(s.coupling.wall);
    j["coupling"]["max_subcycles"] = s.coupling.max_subcycles;
  }
  j["overrides"] = s.overrides;
  return j;
}

io::Json plan_json(const sim::StepPlan& plan) {
  io::Json a = io::Json::array();
  double total = plan.total_seconds();
  for (auto& st : plan.stages()) {
    io::Json e = io::Json::object();
    e["stage"] = st.name;
    std::vector<std::string> needs;
    for (auto n : st.needs) needs.emplace_back(scene::kEffectNames[int(n)]);
    e["needs"] = needs;
    e["subcycled"] = st.repeat_block != 0;
    e["calls"] = double(st.calls);
    e["seconds"] = st.seconds;
    e["share"] = total > 0 ? st.seconds / total : 0.0;
    a.push_back(e);
  }
  return a;
}

void print_plan(const sim::Simulation& sim) {
  std::printf("step plan (effects: %s; DEM sub-cycles per LBM step: %d)\n", sim.spec().effects.joined().c_str(),
              sim.plan().subcycles());
  for (auto& st : sim.plan().stages()) std::printf("  %s%s\n", st.name.c_str(), st.repeat_block ? "  (x n_sub)" : "");
}

void print_breakdown(const sim::Simulation& sim, double frames_s, double wall) {
  std::printf("time per stage (wall %.2f s)\n", wall);
  for (auto& st : sim.plan().stages())
    std::printf("  %-24s %9.3f s  %5.1f %%\n", st.name.c_str(), st.seconds, wall > 0 ? 100 * st.seconds / wall : 0);
  std::printf("  %-24s %9.3f s  %5.1f %%\n", "output.frames", frames_s, wall > 0 ? 100 * frames_s / wall : 0);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Results block: the scene kind's key results, read from the run's own results
// (Simulation::results(): its flat scalars, and its JSON for the values that have no scalar).
// ---------------------------------------------------------------------------------------
double scalar(const sim::Simulation& sim, const std::string& key, double fallback = NAN) {
  for (auto& [k, v] : sim.scalars())
    if (k == key) return v;
  return fallback;
}

struct Mover {
  double id, t, x_over_H, u;
};
// the first movers of results()["onset"]["first_movers"], in onset order
std::vector<Mover> first_movers(const io::Json& r) {
  std::vector<Mover> v;
  const io::Json::json_pointer list("/onset/first_movers");
  if (!r.contains(list) || !r.at(list).is_array()) return v;
  for (auto& m : r.at(list))
    v.push_back({io::number_at(m, "/id"), io::number_at(m, "/time_s"), io::number_at(m, "/x_over_H"),
                 io::number_at(m, "/inlet_velocity_m_per_s")});
  return v;
}

std::string mover_line(const Mover& m) {
  char b[200];
  std::snprintf(b, sizeof b, "grain %.0f at t = %.4f s, x/H = %+.2f, inlet velocity U = %.3f m/s", m.id, m.t,
                m.x_over_H, m.u);
  return b;
}

void print_results(const sim::Simulation& sim, const io::Json& r, const std::string& stop_reason) {
  const auto& s = sim.spec();
  std::printf("results (t = %.6g s)\n", sim.time());
  bool any = false;
  if (r.contains("onset")) {
    any = true;
    const auto mv = first_movers(r);
    if (mv.empty())
      std::printf("  onset: no grain moved (threshold %.3g of its diameter; %.0f candidates)\n", s.onset.threshold,
                  scalar(sim, "onset.candidate_count", 0));
    for (std::size_t k = 0; k < mv.size() && k < 3; ++k)
      std::printf("  %s mover: %s\n", k == 0 ? "first " : k == 1 ? "second" : "third ", mover_line(mv[k]).c_str());
    const double rp = scalar(sim, "onset.runner_up_progress");
    if (!mv.empty() && std::isfinite(rp))
      std::printf("  runner-up at the first mover's detection: grain %.0f at %.0f %% of the threshold\n",
                  scalar(sim, "onset.runner_up_id"), 100 * rp);
    const double tm = scalar(sim, "onset.time_margin_s");
    if (std::isfinite(tm)) std::printf("  time margin between the first two movers: %.4g s\n", tm);
  }
  if (std::isfinite(scalar(sim, "free_jet.exponent"))) {
    any = true;
    std::printf("  free jet: centreline decay exponent %.4f +- %.4f (standard error; Bickley theory -1/3)\n",
                scalar(sim, "free_jet.exponent"), io::number_at(r, "/free_jet/exponent_se"));
    std::printf("  free jet: virtual origin lambda = %.4g m (%.3g nozzle widths)\n", scalar(sim, "free_jet.lambda_m"),
                scalar(sim, "free_jet.lambda_over_b"));
  }
  if (std::isfinite(scalar(sim, "bed.peak_wall_shear_Pa"))) {
    any = true;
    std::printf("  bed: peak wall shear %.4g Pa at x/H = %+.2f\n", scalar(sim, "bed.peak_wall_shear_Pa"),
                scalar(sim, "bed.peak_wall_shear_x_over_H"));
    std::printf("  bed: peak pressure %.4g Pa at x/H = %+.2f\n", scalar(sim, "bed.peak_pressure_Pa"),
                scalar(sim, "bed.peak_pressure_x_over_H"));
  }
  if (std::isfinite(scalar(sim, "obstacles.drag_coefficient"))) {
    any = true;
    std::printf("  obstacles: drag coefficient c_D = %.4f, lift coefficient c_L = %.4f (per unit depth, mean inlet "
                "velocity %.4g m/s)\n",
                scalar(sim, "obstacles.drag_coefficient"), scalar(sim, "obstacles.lift_coefficient"),
                io::number_at(r, "/obstacles/reference_velocity_m_per_s"));
  }
  if (std::isfinite(scalar(sim, "steady.reached")))
    std::printf("  steady state: %s (watched value %.6g)\n", scalar(sim, "steady.reached") > 0 ? "reached" : "not reached",
                scalar(sim, "steady.value"));
  if (std::isfinite(scalar(sim, "grains.max_speed_m_per_s"))) {
    any = true;
    std::printf("  grains: fastest %.4g m/s; %.0f left the domain\n", scalar(sim, "grains.max_speed_m_per_s"),
                scalar(sim, "grains.left_domain_count", 0));
  }
  if (!any) std::printf("  (this scene has no analysis; see series/ and summary.json)\n");
  std::printf("  stop reason: %s\n", stop_reason.c_str());
}

// The domain snapped to whole cells is expected (a size that is not a multiple of dx) and
// harmless; Simulation lists it with its warnings, the run prints it as a note (as `check` does).
bool is_note(const std::string& w) { return w.rfind("domain snapped to whole cells", 0) == 0; }
std::vector<std::string> build_notes(const sim::Simulation& sim) {
  std::vector<std::string> v;
  for (auto& w : sim.warnings())
    if (is_note(w)) v.push_back(w);
  return v;
}
std::vector<std::string> run_warnings(const sim::Simulation& sim) {
  std::vector<std::string> v;
  for (auto& w : sim.warnings())
    if (!is_note(w)) v.push_back(w);
  return v;
}

// `check`: the grains the run will have. A bed file or [[grain]] list is counted (the file is
// read, nothing is built); a generated bed is estimated from its area and size distribution as
// preflight's memory estimate does (sim/units/preflight.cpp estimate_memory: bed area x packing
// fraction 0.85 / mean disk area), since check deposits no bed.
double generated_bed_estimate(const scene::SceneSpec& s) {
  const double d = s.grains.mean_diameter, pd = s.grains.polydispersity;
  const double dmin = 2 * d / (1 + pd), dmax = pd * dmin;
  const double area = 0.25 * std::numbers::pi * (d * d + (dmax - dmin) * (dmax - dmin) / 12);
  return 0.85 * s.lx * s.grains.bed_height / area;
}

void print_grain_count(const scene::SceneSpec& s) {
  const bool generated = s.grains.mean_diameter > 0 && s.grains.bed_file.empty();
  auto estimate_line = [&](const char* what, std::size_t explicit_n) {
    std::printf("%s: about %.0f (estimated from the generated bed's area %.4g x %.4g m and its sizes: mean diameter "
                "%.4g m, polydispersity %.3g%s; `run` deposits the bed and counts them)\n",
                what, generated_bed_estimate(s) + double(explicit_n), s.lx, s.grains.bed_height, s.grains.mean_diameter,
                s.grains.polydispersity, explicit_n ? ", plus the explicit entries" : "");
  };
  if (s.has(scene::Effect::Grains)) {
    if (generated)
      estimate_line("grains", s.grains.list.size());
    else  // a bed file and/or [[grain]] entries: counted (no generation on this path)
      std::printf("grains: %zu (%s)\n", sim::load_grains(s).size(),
                  s.grains.bed_file.empty() ? "[[grain]] entries" : ("bed file " + s.grains.bed_file).c_str());
  }
  if (s.has(scene::Effect::Obstacles)) {
    if (s.obstacle_bed.empty() && s.grains.mean_diameter > 0 && !s.has(scene::Effect::Grains))
      estimate_line("fixed disks", s.obstacles.size());  // a generated fixed bed
    else
      std::printf("fixed disks: %zu (%s)\n", sim::load_fixed_disks(s).size(),
                  s.obstacle_bed.empty() ? "[[obstacle]] entries" : ("bed file " + s.obstacle_bed).c_str());
  }
}

// `check`: the lattice has whole cells; the run snaps the domain to them (sim/simulation), and
// check says so beforehand. A note, not a warning.
void print_snapping(const scene::SceneSpec& s) {
  if (!s.has(scene::Effect::Fluid)) return;
  const double lx = std::lround(s.lx / s.dx) * s.dx, ly = std::lround(s.ly / s.dx) * s.dx;
  if (std::abs(lx - s.lx) > 1e-9 * s.lx || std::abs(ly - s.ly) > 1e-9 * s.ly)
    std::printf("domain: snapped to whole cells, %.6g x %.6g m (was %.6g x %.6g m; %ld x %ld cells of %.6g m)\n", lx, ly,
                s.lx, s.ly, std::lround(s.lx / s.dx), std::lround(s.ly / s.dx), s.dx);
  else
    std::printf("domain: %.6g x %.6g m = %ld x %ld whole cells of %.6g m (no snapping)\n", s.lx, s.ly,
                std::lround(s.lx / s.dx), std::lround(s.ly / s.dx), s.dx);
}

}  // namespace

void print_input_error(const std::exception& e) {
  if (auto* ie = dynamic_cast<const InputError*>(&e))
    std::fprintf(stderr, "error: %s%s%s%s%s\n", ie->where.c_str(), ie->where.empty() ? "" : ": ",
                 ie->key.empty() ? "" : ie->key.c_str(), ie->key.empty() ? "" : ": ", ie->what());
  else
    std::fprintf(stderr, "error: %s\n", e.what());
}

// ---------------------------------------------------------------------------------------
// [SECTION] main loop
// ---------------------------------------------------------------------------------------
int run_main(const RunOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  std::unique_ptr<sim::Simulation> sim;
  std::string out;
  try {
    auto spec = scene::load_scene(o.scene, o.overrides);
    if (spec.output.frames.size() && !spec.has(scene::Effect::Fluid))
      throw InputError(o.scene, "output.frames", "frames need effect \"fluid\"");
    // preflight from the scene alone (no bed built, nothing allocated), memory included; its
    // refusals name the line of the key they are about
    units::Preflight pre;
    try {
      pre = units::preflight(spec);
    } catch (const InputError& e) {
      throw scene::located(spec, e);
    }
    const double avail = available_memory_bytes();
    if (o.check_only) {
      // validate and print; build nothing (no bed is generated, no lattice allocated)
      std::printf("scene %s (%s)\n%s", spec.name.c_str(), o.scene.c_str(), units::format_table(pre).c_str());
      for (auto& w : pre.warnings) std::fprintf(stderr, "  warning: %s\n", w.c_str());
      print_grain_count(spec);
      print_snapping(spec);
      std::printf("memory estimate: %s (lattice %s, fields %s, coupling %s, DEM %s); available: %s\n",
                  units::format_bytes(pre.memory.total()).c_str(), units::format_bytes(pre.memory.lattice).c_str(),
                  units::format_bytes(pre.memory.fields).c_str(), units::format_bytes(pre.memory.coupling).c_str(),
                  units::format_bytes(pre.memory.dem).c_str(), avail > 0 ? units::format_bytes(avail).c_str() : "unknown");
      try {
        units::check_memory(spec, pre, avail);
      } catch (const InputError& e) {
        throw scene::located(spec, e);
      }
      std::printf("step plan (effects: %s)\n", spec.effects.joined().c_str());
      for (auto& n : sim::planned_stages(spec)) std::printf("  %s\n", n.c_str());
      std::printf("%s", format_prediction(predict_scene_cost(spec, omp_get_max_threads())).c_str());  // cost_model.hpp
      std::printf("check: scene is valid; nothing was run or written\n");
      return kOk;
    }
    try {
      units::check_memory(spec, pre, avail);
    } catch (const InputError& e) {
      throw scene::located(spec, e);
    }
    if (!o.quiet) std::printf("%s", format_prediction(predict_scene_cost(spec, omp_get_max_threads())).c_str());
    out = o.out.empty() ? "out/" + spec.name : o.out;
    validate_out(out, o.force);
    try {
      sim = std::make_unique<sim::Simulation>(spec);
    } catch (const InputError& e) {
      throw scene::located(spec, e);  // preflight again with the bed's radii, bed files
    } catch (const InstabilityError& e) {
      // a failure while the scene is built (bed deposition, settling): a normal diagnosis with
      // a run folder and summary.json that names the phase
      const std::string what = e.what();
      std::string phase = "setup";
      for (const char* ph : {sim::kPhaseBedGeneration, sim::kPhaseSettling})
        if (what.rfind(ph, 0) == 0) phase = ph;
      prepare_out(out, o.force, o.scene);
      io::write_file_atomic(out + "/scene.toml", scene::write_scene(spec));  // the resolved scene
      std::fprintf(stderr, "error: numerical instability during %s\n", what.c_str());
      io::Json summary = io::Json::object();
      summary["jeterosion_version"] = JE_VERSION;
      summary["status"] = "unstable";
      summary["exit_code"] = int(kUnstable);
      summary["phase"] = phase;
      summary["diagnosis"] = what;
      summary["scene"] = scene_echo(spec);
      summary["units"] = units_json(pre);
      summary["warnings"] = pre.warnings;
      summary["notes"] = pre.notes;
      summary["simulated_time_s"] = 0.0;
      io::write_file_atomic(out + "/summary.json", io::to_text(summary));
      io::write_file_atomic(out + "/results.tsv", "status\tunstable\nexit_code\t3\nsimulated_time_s\t0\n");
      std::fprintf(stderr, "%s: unstable during %s; summary in %s/summary.json\n", spec.name.c_str(), phase.c_str(),
                   out.c_str());
      return kUnstable;
    }
    if (!o.quiet) {
      std::printf("scene %s (%s)\n", spec.name.c_str(), o.scene.c_str());
      std::printf("%s", units::format_table(sim->units()).c_str());  // notes included, printed once
      print_plan(*sim);
      std::printf("memory by module:");
      for (auto& [k, v] : sim->bytes_by_module()) std::printf(" %s %.1f MB", k.c_str(), v * 1e-6);
      std::printf("\n");
      std::fflush(stdout);
      for (auto& n : build_notes(*sim)) std::printf("  note: %s\n", n.c_str());
      std::fflush(stdout);
      for (auto& w : run_warnings(*sim)) std::fprintf(stderr, "  warning: %s\n", w.c_str());  // preflight's and the build's
    }
    prepare_out(out, o.force, o.scene);
    io::write_file_atomic(out + "/scene.toml", scene::write_scene(spec));  // the resolved scene: `run` it again
  } catch (const InputError& e) {
    // a check below the scene parser (dem/, coupling/) knows the key but not the file: name it
    print_input_error(e.where.empty() ? InputError(o.scene, e.key, e.what()) : e);
    return kBadInput;
  }

  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  Progress prog;
  prog.quiet = o.quiet;
  FrameWriter frames;
  std::optional<io::VtkSeries> vtk;
  const auto& spec = sim->spec();
  const double every = spec.output.every > 0 ? spec.output.every : spec.duration;
  double next_out = 0;
  std::string status = "done";
  std::string diagnosis, failed_part;
  int code = kOk;
  bool have_last_good = false;  // snapshots/last_good.jesnap: the last state that passed the guards
  double last_good_time = -1;
  const double t0 = now_s();
  SeriesWriter series_files;
  // The event line, once per run, at the first output (or the end) after the first grain moved:
  // the view's first-mover flag tells that one has (fields are cached when a frame was just
  // drawn); results() then gives its exact id, time, x/H and inlet velocity.
  bool onset_announced = !spec.has(scene::Effect::Grains);
  auto announce_onset = [&]() {
    if (onset_announced) return;
    bool moved = false;
    for (auto& d : sim->view().disks) moved = moved || (d.kind == DiskKind::Grain && d.first_mover_rank == 1);
    if (!moved) return;
    onset_announced = true;
    const auto mv = first_movers(sim->results());
    if (mv.empty()) return;
    if (prog.tty && !o.quiet) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    std::printf("onset: first mover %s\n", mover_line(mv[0]).c_str());
    std::fflush(stdout);
  };
  // One output: the guard first (an instability found here throws before anything of this state
  // is written, so frames, snapshots and series stop at the last good output), then the series
  // row (appended to series/*.csv at once), snapshots and frames.
  auto output = [&]() {
    if (spec.has(scene::Effect::Fluid)) sim->check_health();
    sim->sample_series();
    series_files.sync(out, sim->series());
    if (spec.output.snapshots || spec.output.vtk) {
      FrameView v = sim->view();
      char name[256];
      if (spec.output.snapshots) {
        std::snprintf(name, sizeof name, "%s/snapshots/snap_%05d.jesnap", out.c_str(), frames.index);
        io::write_snapshot(name, v);
      }
      if (spec.output.vtk) {  // RUNDIR/vtk/: fluid_*.vti, grains_*.vtp and their .pvd collections
        if (!vtk) vtk.emplace(out + "/vtk");
        vtk->write(v, frames.index);
      }
    }
    if (spec.output.frames.empty()) ++frames.index;
    else frames.write(*sim, out);  // same index as the snapshot: render RUNDIR reproduces it
    announce_onset();
  };
  try {
    output();
    next_out = every;
    while (!sim->finished()) {
      if (g_interrupted) {
        status = "interrupted";
        code = kInterrupted;
        break;
      }
      sim->step();
      if (sim->time() >= next_out - 0.5 * sim->dt()) {
        output();
        next_out += every;
        if (spec.has(scene::Effect::Fluid) && sim->time() - last_good_time > 0.1 * spec.duration) {
          // output() has just passed the guard: this state is good
          io::write_snapshot(out + "/snapshots/last_good.jesnap", sim->view());
          have_last_good = true;
          last_good_time = sim->time();
        }
      }
      prog.update(*sim);
    }
    sim->check_health();
  } catch (const InstabilityError& e) {
    status = "unstable";
    diagnosis = e.what();
    code = kUnstable;
    // A fluid that has blown up throws the grains apart: the DEM (or the coupling guard) may be
    // the first to notice. Ask the fluid guard before blaming the part that reported it.
    if (diagnosis.rfind("at t = ", 0) != 0 || diagnosis.find("LBM:") == std::string::npos) {
      std::string fluid = sim->fluid_health();
      if (!fluid.empty()) diagnosis = fluid + " [reported first as a symptom by the grains: " + diagnosis + "]";
    }
    failed_part = diagnosis.find("LBM:") != std::string::npos ? "fluid" : "grains";
    if (spec.has(scene::Effect::Coupling) && spec.grains.density < spec.fluid.density) {
      // A body lighter than the fluid it displaces, coupled explicitly (the fluid force of one
      // step moves the grain in the next), is the added-mass instability of Ladd & Verberg (2001,
      // J. Stat. Phys. 104); raising the lattice speed does not cure it.
      char b[400];
      std::snprintf(b, sizeof b,
                    " [Likely cause in this scene: grains.density = %.4g kg/m^3 is below fluid.density = %.4g kg/m^3. "
                    "A grain lighter than the fluid can make this explicit coupling unstable (it drags the fluid "
                    "with it); raising lattice_speed is not the cure; use grains.density >= fluid.density.]",
                    spec.grains.density, spec.fluid.density);
      diagnosis += b;
    }
    std::fprintf(stderr, "\nerror: numerical instability (%s): %s\n", failed_part.c_str(), diagnosis.c_str());
    if (have_last_good) {
      auto last_good = io::Snapshot::read(out + "/snapshots/last_good.jesnap");
      if (!spec.output.frames.empty()) {
        render::FrameRenderer r(spec.output.frame_width, spec.output.frame_height);
        for (auto& f : spec.output.frames) {
          render::FrameStyle st;
          st.field = f;
          st.lo = frames.range.count(f) ? frames.range[f].lo : 0;
          st.hi = frames.range.count(f) ? frames.range[f].hi : 0;
          st.grain_colour = spec.output.grain_colour;
          st.theme = spec.output.theme;
          render::write_png(out + "/frames/last_good_" + f + ".png", r.render(last_good.view(), st), 1);
        }
      }
      std::fprintf(stderr, "  last good state (t = %.6g s) written to %s/snapshots/last_good.jesnap\n", last_good_time,
                   out.c_str());
    }
  }
  prog.update(*sim, true);
  const double wall = now_s() - t0;
  if (code != kUnstable) announce_onset();  // stopped at onset between two outputs

  // the results, once (also what the stop reason is read from)
  io::Json results;
  std::string results_error;
  bool have_results = false;
  if (code != kUnstable) {
    try {
      results = sim->results();
      have_results = true;
    } catch (const std::exception& e) {
      results_error = e.what();
    }
  }
  // why the run ended where it did: summary.json "status" and the bar's last line
  std::string stop_reason;
  char why[300];
  if (code == kOk && sim->time() < spec.duration - 0.5 * sim->dt()) {
    if (spec.onset.stop_at_onset && scalar(*sim, "onset.moved", 0) > 0) {
      status = "stopped_at_onset";
      stop_reason = "the first grain moved and onset.stop_at_onset = true";
    } else if (scalar(*sim, "steady.reached", 0) > 0) {
      status = "steady";
      std::snprintf(why, sizeof why,
                    "steady state: the watched value changed by less than analysis.steady_tolerance = %.3g over "
                    "analysis.steady_window = %.3g s",
                    spec.analysis.steady_tolerance, spec.analysis.steady_window);
      stop_reason = why;
    } else {
      status = "stopped";
      stop_reason = "stopped early by the simulation";
    }
  } else if (code == kOk) {
    std::snprintf(why, sizeof why, "reached scene.duration = %.6g s", spec.duration);
    stop_reason = why;
  } else if (code == kInterrupted) {
    stop_reason = "interrupted (SIGINT / SIGTERM)";
  } else {
    stop_reason = "numerical instability (" + failed_part + ")";
  }
  prog.stopped(*sim, stop_reason);

  // ---- summary: everything the run has, also after Ctrl-C or an instability ----
  io::Json summary = io::Json::object();
  summary["jeterosion_version"] = JE_VERSION;
  summary["status"] = status;
  summary["exit_code"] = code;
  if (!diagnosis.empty()) {
    summary["diagnosis"] = diagnosis;
    summary["phase"] = "run";
    summary["failed_part"] = failed_part;
  }
  summary["scene"] = scene_echo(spec);
  summary["units"] = units_json(sim->units());
  summary["stop_reason"] = stop_reason;
  summary["warnings"] = run_warnings(*sim);
  {
    auto notes = sim->units().notes;
    for (auto& n : build_notes(*sim)) notes.push_back(n);
    summary["notes"] = notes;
  }
  summary["plan"] = plan_json(sim->plan());
  summary["subcycles"] = sim->plan().subcycles();
  io::Json timing = io::Json::object();
  timing["wall_s"] = wall;
  timing["stages_s"] = sim->plan().total_seconds();
  timing["frames_s"] = frames.seconds;
  timing["png_s"] = frames.png_seconds;
  timing["frames_share"] = wall > 0 ? frames.seconds / wall : 0.0;
  timing["steps"] = double(sim->steps());
  timing["threads"] = omp_get_max_threads();
  timing["mlups"] = wall > 0 ? double(sim->steps()) * double(sim->cells()) / wall * 1e-6 : 0.0;
  summary["timing"] = timing;
  io::Json mem = io::Json::object();
  std::size_t total = 0;
  for (auto& [k, v] : sim->bytes_by_module()) {
    mem[k] = double(v);
    total += v;
  }
  mem["total"] = double(total);
  if (sim->cells()) mem["bytes_per_cell"] = double(total) / double(sim->cells());
  summary["memory_bytes"] = mem;
  summary["simulated_time_s"] = sim->time();
  if (have_results) summary["results"] = results;
  summary["scalars"] = io::Json::object();  // the flat results by key: what sweep and tradeoff read
  for (auto& [k, v] : sim->scalars()) summary["scalars"][k] = v;
  if (!results_error.empty()) summary["results_error"] = results_error;
  series_files.sync(out, sim->series());
  for (auto& [name, table] : sim->result_tables()) table.save(out + "/series/" + name + ".csv");
  io::write_file_atomic(out + "/summary.json", io::to_text(summary));
  // flat scalar results for studies
  // results.tsv: "done" for every normal end (the studies read it); summary.json has the reason
  std::string tsv = "status\t" + std::string(code == kOk ? "done" : status) + "\nexit_code\t" + std::to_string(code) + "\n";
  char b[128];
  std::snprintf(b, sizeof b, "wall_time_s\t%.6g\nsteps\t%llu\nsimulated_time_s\t%.9g\n", wall,
                (unsigned long long)sim->steps(), sim->time());
  tsv += b;
  for (auto& [k, v] : sim->scalars()) {
    std::snprintf(b, sizeof b, "\t%.9g\n", v);
    tsv += k + b;
  }
  io::write_file_atomic(out + "/results.tsv", tsv);
  if (code != kUnstable) {
    if (!spec.output.frames.empty()) frames.write(*sim, out, "final_");
    if (spec.analysis.kind == "impinging_jet" && spec.has(scene::Effect::Fluid)) {
      // paper Fig. 6: the velocity field as arrows whose size and colour follow the speed (a
      // quiver figure on white, not the last colour frame again)
      if (!frames.r) frames.r = std::make_unique<render::FrameRenderer>(spec.output.frame_width, spec.output.frame_height);
      render::FrameStyle st;
      st.field = "speed";
      auto rg = frames.physical_range(spec, "speed", *sim);
      st.lo = rg.lo;
      st.hi = rg.hi;
      st.arrows = true;
      st.quiver = true;
      st.arrow_ref_mps = 0.5f * rg.hi;  // half the jet speed is 0.9 spacing long: the slow flow shows too
      st.theme = "light";
      st.arrow_spacing_px = 18;
      render::write_png(out + "/plots/velocity_field_arrows.png", frames.r->render(sim->view(), st), 1);
    }
    try {
      write_run_plots(out, *sim, frames.seconds);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: plots not written: %s\n", e.what());
    }
  }
  if (!o.quiet) print_breakdown(*sim, frames.seconds, wall);
  if (have_results) print_results(*sim, results, stop_reason);
  int movie_code = kOk;
  if (o.movie && !spec.output.frames.empty()) {
    std::string msg;
    const std::string mp4 = out + "/" + spec.output.frames[0] + ".mp4";
    int rc = render::make_movie(out + "/frames", spec.output.frames[0], mp4, 20, &msg);
    std::fflush(stdout);
    if (rc != 0) {
      std::fprintf(stderr, "error: movie %s not written (exit %d): %s\n", mp4.c_str(), rc, msg.c_str());
      movie_code = kMovieFailed;
    } else {
      std::printf("%s\n", msg.c_str());
    }
  } else if (o.movie) {
    std::fprintf(stderr, "warning: --movie: the scene writes no frames (output.frames is empty), so no movie\n");
  }
  std::printf("%s: %s (%.2f s wall, %llu steps); outputs in %s/\n", spec.name.c_str(), status.c_str(), wall,
              (unsigned long long)sim->steps(), out.c_str());
  std::fflush(stdout);
  return code != kOk ? code : movie_code;
}

}  // namespace je::app
