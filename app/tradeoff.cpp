// `jeterosion tradeoff [SCENE]`: what accuracy costs in time on the user's own scene.
// [SECTION] Variants  [SECTION] Runner  [SECTION] Results  [SECTION] Outputs
//
// Every variant is one ordinary `jeterosion run` in a child process (the same code path, bit
// for bit, as a run by hand; a crashing variant cannot take the ladder down; OMP_NUM_THREADS
// per case is exact), in OUT/cases/<id>, its log in OUT/logs/<id>.log. Frames, snapshots and
// VTK output are switched off in the cases (their cost is not the physics' cost; series and
// the end-of-run analysis stay). A generated bed is built once (`jeterosion bed`, in process)
// into OUT/bed.txt and every variant reads it (grains.bed or obstacles.bed), so all levels
// simulate the same grains. Without SCENE the Schaefer & Turek (1996) 2D-1 cylinder
// (assets/scenes/cylinder_benchmark.toml) is run with the collision model, wall scheme and
// precision varied, as the earlier fixed benchmark did.
// Cost of the driver: one fork/exec per variant, a few file reads; the runs dominate.
#include <fcntl.h>
#include <omp.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/commands.hpp"
#include "app/cost_model.hpp"
#include "app/run.hpp"
#include "app/sweep.hpp"
#include "app/tradeoff_ladder.hpp"
#include "render/plot.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace je::app {

using namespace tradeoff;

namespace {

// The cylinder benchmark's scene: next to the working directory, or in the source tree the
// binary was built from (build/.. or the binary's folder's parent).
std::string find_cylinder_scene() {
  const char* rel = "assets/scenes/cylinder_benchmark.toml";
  if (fs::exists(rel)) return rel;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path p = exe.parent_path(); !ec && !p.empty() && p != p.root_path(); p = p.parent_path())
    if (fs::exists(p / rel)) return (p / rel).string();
  throw InputError(rel, "SCENE", "no scene given and the cylinder benchmark scene was not found (looked in the working "
                                 "directory and above the binary); pass the scene: jeterosion tradeoff SCENE");
}

std::string fmt(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// memory_bytes.total from a summary.json (NaN when the file or the value is missing)
double summary_memory_total(const std::string& path) {
  try {
    return io::number_at(io::read_json(path), "/memory_bytes/total");
  } catch (const std::exception&) {
    return kNaN;
  }
}

// ---------------------------------------------------------------------------------------
// [SECTION] Runner: --jobs children at a time, rusage of each (peak resident memory).
// ---------------------------------------------------------------------------------------
struct Child {
  pid_t pid = -1;
  std::size_t variant = 0;
};

// The study runner's child process (app/sweep.hpp): the cases die with the ladder.
pid_t spawn_case(const std::string& exe, const std::vector<std::string>& args, int threads, const std::string& log) {
  return spawn(exe, args, child_environment(threads), log);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] main
// ---------------------------------------------------------------------------------------
int tradeoff_main(const TradeoffOptions& opt) {
  TradeoffOptions o = opt;
  const bool cylinder = o.scene.empty();
  if (cylinder) {
    o.scene = find_cylinder_scene();
    if (o.vary.empty()) o.vary = {"fluid.collision=bgk,trt", "coupling.wall=simple", "fluid.precision=float"};
  }
  // ---- validate everything before anything is written ----
  auto spec = scene::load_scene(o.scene, o.overrides);
  std::vector<Vary> vary;
  for (auto& a : o.vary) {
    vary.push_back(parse_vary(a));
    for (auto& val : vary.back().values) {
      auto ov = o.overrides;
      ov.push_back(vary.back().key + "=" + val);
      scene::load_scene(o.scene, ov);  // validation only: InputError names the key, as --set does
    }
  }
  if (o.jobs < 1) throw InputError("--jobs", "--jobs", "must be >= 1");
  const std::string out = o.out.empty() ? "out/tradeoff_" + spec.name : o.out;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec)) {
    if (!o.force)
      throw InputError(out, "--out", "output folder '" + out + "' exists and is not empty; pass --force to replace it");
    fs::remove_all(out, ec);
  }
  fs::create_directories(fs::path(out) / "cases");
  fs::create_directories(fs::path(out) / "logs");
  fs::create_directories(fs::path(out) / "plots");
  const std::string scene_abs = fs::absolute(o.scene).string();

  // ---- the bed, once ----
  std::vector<std::string> common = o.overrides;
  using scene::Effect;
  const bool gen_grains = spec.has(Effect::Grains) && spec.grains.bed_file.empty() && spec.grains.list.empty() &&
                          spec.grains.mean_diameter > 0;
  const bool gen_fixed = !spec.has(Effect::Grains) && spec.has(Effect::Obstacles) && spec.obstacles.empty() &&
                         spec.obstacle_bed.empty() && spec.grains.mean_diameter > 0;
  std::string bed_note = "scene's own disks";
  if (gen_grains || gen_fixed) {
    BedOptions b;
    b.scene = o.scene;
    b.out = fs::absolute(fs::path(out) / "bed.txt").string();
    b.overrides = o.overrides;
    b.threads = 0;
    b.force = true;
    int rc = bed_main(b);
    if (rc != 0) return rc;
    common.push_back(std::string(gen_grains ? "grains.bed" : "obstacles.bed") + "=\"" + b.out + "\"");
    spec = scene::load_scene(o.scene, common);
    bed_note = "generated once into " + b.out + ", read by every variant";
  }
  std::vector<double> grain_r, obstacle_r;
  if (spec.has(Effect::Grains)) grain_r = sim::load_grains(spec).r;
  if (spec.has(Effect::Obstacles)) obstacle_r = sim::load_fixed_disks(spec).r;
  const auto ref = reference_length(spec, grain_r, obstacle_r);
  // the cases' outputs: no frames, snapshots or VTK (their cost is not the physics' cost)
  for (const char* k : {"output.frames=[]", "output.snapshots=false", "output.vtk=false"}) common.push_back(k);

  // ---- variants ----
  const double base = ref.length / spec.dx;
  std::vector<double> cells = o.cells;
  if (cells.empty()) cells = default_ladder(base, o.levels > 0 ? o.levels : (o.quick ? 3 : 4));
  std::sort(cells.begin(), cells.end());
  std::vector<Variant> v;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    Variant x;
    x.dx = snapped_dx(spec.lx, spec.ly, ref.length / cells[k]);
    x.cells_per_length = ref.length / x.dx;
    if (!v.empty() && std::abs(x.dx - v.back().dx) <= 1e-9 * x.dx) {
      std::printf("  level %.3g cells per %s gives the same cell size as the previous level: left out\n", cells[k],
                  ref.what.c_str());
      continue;
    }
    x.value = fmt(x.cells_per_length, "%.3g");
    x.id = sanitise("L" + std::to_string(v.size()) + "_cells" + x.value);
    x.overrides = common;
    x.overrides.push_back("domain.dx=" + fmt(x.dx, "%.10g"));
    v.push_back(x);
  }
  const Variant level0 = v.front();
  for (auto& vy : vary)
    for (auto& val : vy.values) {
      Variant x = level0;
      x.knob = vy.key;
      x.value = grid_value_label(val);
      x.id = sanitise("vary_" + vy.key + "=" + x.value);
      x.overrides.push_back(vy.key + "=" + val);
      v.push_back(x);
    }
  const int hw = std::max(1, omp_get_num_procs());
  const int threads = o.threads > 0 ? o.threads : std::max(1, hw / o.jobs);
  for (auto& x : v) {
    try {
      x.predicted_wall_s = predict_scene_cost(scene::load_scene(o.scene, x.overrides), threads).wall_s;
    } catch (const std::exception&) {
    }
  }
  std::printf("tradeoff: %s (%s), %zu variants, resolution in cells per %s (%.4g m); bed: %s\n", spec.name.c_str(),
              o.scene.c_str(), v.size(), ref.what.c_str(), ref.length, bed_note.c_str());
  std::printf("  %d case(s) at a time, %d thread(s) each%s\n", o.jobs, threads,
              o.jobs > 1 ? " (cases share the machine: wall times are load-disturbed)" : "");

  // ---- run ----
  std::string exe = o.exe.empty() ? "/proc/self/exe" : o.exe;
  if (exe == "/proc/self/exe") {
    std::error_code e2;
    auto p = fs::read_symlink("/proc/self/exe", e2);
    if (!e2) exe = p.string();
  }
  std::vector<Child> running;
  std::size_t next = 0, done = 0;
  auto start = [&](std::size_t i) {
    auto& x = v[i];
    std::vector<std::string> args = {"run", scene_abs, "--out", (fs::path(out) / "cases" / x.id).string(), "--force",
                                     "--quiet", "--threads", std::to_string(threads)};
    for (auto& s : x.overrides) {
      args.push_back("--set");
      args.push_back(s);
    }
    std::printf("  start %-34s predicted %.3g s\n", x.id.c_str(), x.predicted_wall_s);
    std::fflush(stdout);
    running.push_back({spawn_case(exe, args, threads, (fs::path(out) / "logs" / (x.id + ".log")).string()), i});
  };
  while (done < v.size()) {
    while (running.size() < std::size_t(o.jobs) && next < v.size()) start(next++);
    int st = 0;
    struct rusage ru {};
    pid_t p = wait4(-1, &st, 0, &ru);
    if (p < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t k = 0; k < running.size(); ++k)
      if (running[k].pid == p) {
        auto& x = v[running[k].variant];
        x.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        x.peak_rss_bytes = double(ru.ru_maxrss) * 1024.0;
        x.cpu_s = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        const std::string dir = (fs::path(out) / "cases" / x.id).string();
        auto res = read_run_results(dir);
        x.status = res.count("status") ? res["status"] : "failed";
        if (x.exit_code == 0 && x.status != "done") x.exit_code = 1;
        for (auto& [key, val] : res) {
          if (key == "status") continue;
          char* end = nullptr;
          double d = std::strtod(val.c_str(), &end);
          if (end != val.c_str()) x.values[key] = d;
        }
        x.wall_s = x.metric("wall_time_s");
        x.steps = x.metric("steps");
        x.memory_bytes = summary_memory_total(dir + "/summary.json");
        std::printf("  done  %-34s exit %d, %.3g s wall, %.3g s CPU, %.0f steps\n", x.id.c_str(), x.exit_code, x.wall_s,
                    x.cpu_s, x.steps);
        std::fflush(stdout);
        running.erase(running.begin() + long(k));
        ++done;
        break;
      }
  }

  // ---- results ----
  std::vector<std::string> keys;
  for (auto& x : v)
    for (auto& [k, val] : x.values) keys.push_back(k);
  const auto metrics = metrics_for(keys);
  const auto an = analyse(v, metrics);
  const auto rec = recommend(v, metrics, an);

  // terminal table
  std::printf("\n%-10s %-26s %9s %10s %9s %9s %8s", "knob", "value", "cells/L", "dx (mm)", "wall (s)", "pred (s)",
              "steps");
  for (auto& m : metrics) std::printf(" | %s", m.key.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < v.size(); ++i) {
    auto& x = v[i];
    std::printf("%-10.10s %-26.26s %9.3g %10.4g %9.3g %9.3g %8.0f", x.knob == "resolution" ? "resolution" : "vary",
                (x.knob == "resolution" ? x.value : x.knob + "=" + x.value).c_str(), x.cells_per_length, x.dx * 1e3,
                x.wall_s, x.predicted_wall_s, x.steps);
    if (x.exit_code != 0) {
      std::printf("  %s (exit %d; log: %s/logs/%s.log)\n", x.status.c_str(), x.exit_code, out.c_str(), x.id.c_str());
      continue;
    }
    for (auto& m : metrics) {
      double val = x.metric(m.key);
      if (m.kind == ErrorKind::Categorical) {
        auto it = an.agrees[i].find(m.key);
        std::printf(" | %.0f %s", val, it == an.agrees[i].end() ? "" : it->second ? "(same)" : "(differs)");
      } else if (m.kind == ErrorKind::Info) {
        std::printf(" | %.4g", val);
      } else {
        auto it = an.err[i].find(m.key);
        std::printf(" | %.5g (%.2g%%)", val, it == an.err[i].end() ? kNaN : it->second);
      }
    }
    std::printf("%s\n", i == an.reference ? "  <- reference (finest)" : "");
  }
  std::printf("\nRichardson extrapolation from the three finest levels (observed order p):\n");
  for (auto& m : metrics) {
    auto it = an.rich.find(m.key);
    if (it == an.rich.end()) continue;
    if (it->second.ok)
      std::printf("  %-32s p = %.3g, extrapolated %.6g\n", m.key.c_str(), it->second.order, it->second.extrapolated);
    else
      std::printf("  %-32s none: %s\n", m.key.c_str(), it->second.note.c_str());
  }
  std::printf("\nRecommendation: cheapest variant within the tolerance of the finest level (%% relative; x/H, "
              "lambda/b, c_L: absolute x 100; ids: same grain)\n");
  for (auto& r : rec)
    std::printf("  %-32s within %4.0f%%: %s\n", r.metric.c_str(), r.tolerance_pct,
                r.variant < 0 ? "none finished"
                              : (v[r.variant].knob + "=" + v[r.variant].value + " (" + fmt(r.wall_s, "%.3g") +
                                 " s wall, error " + fmt(r.error_pct, "%.2g") + " %)")
                                    .c_str());

  // ---- tradeoff.csv ----
  std::vector<std::string> head = {"variant", "knob", "value", "cells_per_reference_length", "dx_m", "exit_code",
                                   "wall_time_s", "predicted_wall_time_s", "cpu_time_s", "steps", "memory_bytes",
                                   "peak_rss_bytes"};
  for (auto& m : metrics) {
    head.push_back(m.column);
    if (m.kind == ErrorKind::Categorical) head.push_back(m.column + "_agrees_with_finest");
    if (m.kind == ErrorKind::Relative || m.kind == ErrorKind::Absolute) {
      const char* u = m.kind == ErrorKind::Relative ? "_err_rel_pct" : "_err_abs_x100";
      head.push_back(m.column + u);
      head.push_back(m.column + u + "_vs_richardson");
    }
  }
  CsvTable csv(head);
  auto num = [](double d) { return std::isfinite(d) ? fmt(d, "%.9g") : std::string("nan"); };
  for (std::size_t i = 0; i < v.size(); ++i) {
    auto& x = v[i];
    std::vector<std::string> row = {x.id,          x.knob,         x.value,          num(x.cells_per_length),
                                    num(x.dx),     std::to_string(x.exit_code), num(x.wall_s),
                                    num(x.predicted_wall_s), num(x.cpu_s), num(x.steps), num(x.memory_bytes), num(x.peak_rss_bytes)};
    for (auto& m : metrics) {
      row.push_back(num(x.metric(m.key)));
      if (m.kind == ErrorKind::Categorical) {
        auto it = an.agrees[i].find(m.key);
        row.push_back(it == an.agrees[i].end() ? "nan" : std::to_string(it->second));
      }
      if (m.kind == ErrorKind::Relative || m.kind == ErrorKind::Absolute) {
        auto e = an.err[i].find(m.key);
        auto er = an.err_rich[i].find(m.key);
        row.push_back(num(e == an.err[i].end() ? kNaN : e->second));
        row.push_back(num(er == an.err_rich[i].end() ? kNaN : er->second));
      }
    }
    csv.text_row(row);
  }
  csv.save(out + "/tradeoff.csv");

  // ---- summary.json ----
  io::Json j = io::Json::object();
  j["scene"] = o.scene;
  j["scene_name"] = spec.name;
  j["overrides"] = o.overrides;
  j["reference_length"]["what"] = ref.what;
  j["reference_length"]["m"] = ref.length;
  j["bed"] = bed_note;
  j["threads_per_case"] = threads;
  j["jobs"] = o.jobs;
  j["error_rule"] = "relative |v - v_finest| / |v_finest| in %; positions (x/H, lambda/b) and c_L: |v - v_finest| x 100; "
                    "ids: agreement";
  io::Json jv = io::Json::array();
  for (std::size_t i = 0; i < v.size(); ++i) {
    auto& x = v[i];
    io::Json e = io::Json::object();
    e["id"] = x.id;
    e["knob"] = x.knob;
    e["value"] = x.value;
    e["cells_per_reference_length"] = x.cells_per_length;
    e["dx_m"] = x.dx;
    e["overrides"] = x.overrides;
    e["exit_code"] = x.exit_code;
    e["status"] = x.status;
    e["wall_time_s"] = x.wall_s;
    e["predicted_wall_time_s"] = x.predicted_wall_s;
    e["cpu_time_s"] = x.cpu_s;
    e["steps"] = x.steps;
    e["memory_bytes"] = x.memory_bytes;
    e["peak_rss_bytes"] = x.peak_rss_bytes;
    e["reference"] = i == an.reference;
    io::Json r = io::Json::object();
    for (auto& m : metrics) {
      io::Json me = io::Json::object();
      me["value"] = x.metric(m.key);
      if (auto it = an.err[i].find(m.key); it != an.err[i].end()) me["error_pct"] = it->second;
      if (auto it = an.err_rich[i].find(m.key); it != an.err_rich[i].end()) me["error_vs_richardson_pct"] = it->second;
      if (auto it = an.agrees[i].find(m.key); it != an.agrees[i].end()) me["agrees_with_finest"] = it->second == 1;
      r[m.key] = me;
    }
    e["results"] = r;
    jv.push_back(e);
  }
  j["variants"] = jv;
  io::Json jr = io::Json::object();
  for (auto& [k, r] : an.rich) {
    jr[k]["ok"] = r.ok;
    jr[k]["observed_order"] = r.order;
    jr[k]["extrapolated"] = r.extrapolated;
    if (!r.ok) jr[k]["why_not"] = r.note;
  }
  j["richardson"] = jr;
  io::Json jrec = io::Json::array();
  for (auto& r : rec) {
    io::Json e = io::Json::object();
    e["metric"] = r.metric;
    e["tolerance_pct"] = r.tolerance_pct;
    e["variant"] = r.variant < 0 ? io::Json() : io::Json(v[r.variant].id);
    e["setting"] = r.variant < 0 ? io::Json() : io::Json(v[r.variant].knob + "=" + v[r.variant].value);
    e["wall_time_s"] = r.wall_s;
    e["error_pct"] = r.error_pct;
    jrec.push_back(e);
  }
  j["recommendation"] = jrec;
  io::write_file_atomic(out + "/summary.json", io::to_text(j));
  if (!o.json.empty()) io::write_file_atomic(o.json, io::to_text(j));

  // ---- Pareto plot: error vs wall time, log-log, one series per knob, one panel per metric ----
  try {
    render::Figure f;
    const std::uint32_t colours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0x17becf};
    const render::PlotSeries::Marker marks[] = {render::PlotSeries::Circle, render::PlotSeries::Square,
                                                render::PlotSeries::Triangle, render::PlotSeries::Diamond,
                                                render::PlotSeries::Cross};
    for (auto& m : metrics) {
      if (m.kind != ErrorKind::Relative && m.kind != ErrorKind::Absolute) continue;
      render::Plot p;
      p.title = m.label + ": error against the finest level";
      p.xlabel = "wall time (s)";
      p.ylabel = m.kind == ErrorKind::Relative ? "relative error (%)" : "absolute error x 100 (-)";
      p.logx = p.logy = true;
      std::vector<std::string> knobs = {"resolution"};
      for (auto& vy : vary) knobs.push_back(vy.key);
      for (std::size_t kk = 0; kk < knobs.size(); ++kk) {
        render::PlotSeries s;
        s.name = knobs[kk];
        s.style = kk == 0 ? render::PlotSeries::LineMarkers : render::PlotSeries::Markers;
        s.rgb = colours[kk % 7];
        s.marker = marks[kk % 5];
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (v[i].knob != knobs[kk] || v[i].exit_code != 0 || i == an.reference) continue;
          auto it = an.err[i].find(m.key);
          if (it == an.err[i].end() || !std::isfinite(it->second) || !(v[i].wall_s > 0)) continue;
          s.x.push_back(v[i].wall_s);
          s.y.push_back(std::max(1e-4, it->second));  // an exact match is drawn at 1e-4 %
        }
        if (!s.x.empty()) p.series.push_back(s);
      }
      bool any = false;  // a metric identical on every variant (a constant inlet) gets no panel
      for (auto& s : p.series)
        for (double y : s.y) any = any || y > 1e-4;
      if (!p.series.empty() && any) f.panels.push_back(p);
      if (f.panels.size() == 4) break;
    }
    if (!f.panels.empty()) {
      f.h = 350 * int(f.panels.size());
      render::save_figure(f, out + "/plots/pareto.png");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: plot not written: %s\n", e.what());
  }
  std::printf("\ntable: %s/tradeoff.csv, summary: %s/summary.json, plot: %s/plots/pareto.png\n", out.c_str(),
              out.c_str(), out.c_str());
  for (auto& x : v)
    if (x.exit_code != 0) return kInternal;
  return kOk;
}

}  // namespace je::app
