// `jeterosion run` and `jeterosion check`.
// [SECTION] main loop (its parts: run_parts.hpp)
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
#include "app/run_parts.hpp"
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
}  // namespace

using namespace run_parts;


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
  std::optional<io::VtkSeries> vtk;
  LoopState restored;  // --restart: the output loop's counters at the checkpoint
  bool in_place = false;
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
      const double grains = print_grain_count(spec);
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
      print_checkpoint_estimate(spec, pre, grains);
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
    // --restart RUNDIR/checkpoints/X.jeck goes on in RUNDIR (unless --out names another folder)
    const std::string rundir = o.restart.empty() ? "" : restart_folder(o.restart);
    out = !o.out.empty() ? o.out : !rundir.empty() ? rundir : "out/" + spec.name;
    std::error_code ec;
    in_place = !rundir.empty() && std::filesystem::equivalent(out, rundir, ec);
    if (!in_place) validate_out(out, o.force);
    try {
      sim = std::make_unique<sim::Simulation>(spec, o.quiet ? dem::BedProgressFn{} : bed_progress_printer());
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
    // refused (exit 2, nothing written) when it is another scene's, damaged or unreadable
    const std::string loop_bytes = o.restart.empty() ? "" : sim->read_checkpoint(o.restart);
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
    if (!in_place) prepare_out(out, o.force, o.scene);
    io::write_file_atomic(out + "/scene.toml", scene::write_scene(spec));  // the resolved scene: `run` it again
    if (!o.restart.empty()) {
      restored.load(loop_bytes, o.restart, vtk, out + "/vtk");
      if (in_place) drop_outputs_from(out, restored.frame_index);
      std::printf("restart: from %s at t = %.6g s (step %llu); outputs go on in %s/ from frame %d\n", o.restart.c_str(),
                  sim->time(), (unsigned long long)sim->steps(), out.c_str(), restored.frame_index);
    }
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
  const bool restarted = !o.restart.empty();
  // RUNDIR/progress.json at every output: where a run without a terminal (a study's case,
  // --quiet, a batch job) stands; `jeterosion sweep` prints it for its running cases.
  auto write_progress = [&]() {
    io::Json p = io::Json::object();
    p["simulated_time_s"] = sim->time();
    p["duration_s"] = spec.duration;
    p["steps"] = sim->steps();
    p["wall_s"] = now_s() - t0;
    if (!spec.inlets.empty()) p["inlet_velocity_m_per_s"] = sim->inlet_velocity();
    if (const auto l = sim->onset_leader(); l.progress >= 0) {  // how near the onset is
      p["onset_leader_grain_id"] = l.grain;
      p["onset_leader_progress"] = l.progress;
    }
    p["restarted"] = restarted;
    io::write_file_atomic(out + "/progress.json", io::to_text(p));
  };
  auto output = [&]() {
    if (spec.has(scene::Effect::Fluid)) sim->check_health();
    sim->sample_series();
    series_files.sync(out, sim->series());
    write_progress();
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
  Checkpoints checkpoints;
  checkpoints.enabled = o.checkpoints;
  if (restarted) {
    frames.index = restored.frame_index;
    frames.last_steps = restored.last_frame_steps;
    next_out = restored.next_out;
    have_last_good = restored.have_last_good;
    last_good_time = restored.last_good_time;
    onset_announced = restored.onset_announced;
    series_files.sync(out, sim->series());  // the series as at the checkpoint: no row twice, none lost
  }
  try {
    if (!restarted) {
      output();
      next_out = every;
    }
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
        bool good = false;  // last_good.jesnap (and last_good.jeck) written now
        if (spec.has(scene::Effect::Fluid) && sim->time() - last_good_time > 0.1 * spec.duration) {
          // output() has just passed the guard: this state is good
          io::write_snapshot(out + "/snapshots/last_good.jesnap", sim->view());
          have_last_good = true;
          last_good_time = sim->time();
          good = true;
        }
        const LoopState now{frames.index, frames.last_steps, next_out, have_last_good, last_good_time, onset_announced};
        checkpoints.write(*sim, out, now, vtk ? &*vtk : nullptr, good);
      }
      prog.update(*sim);
    }
    sim->check_health();
  } catch (const InstabilityError& e) {
    status = "unstable";
    code = kUnstable;
    // which part failed, fluid or grains (the fluid asked first; light grains named): diagnosis.cpp
    const auto d = sim->diagnose(e.what());
    failed_part = d.failed_part;
    diagnosis = d.text;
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
  write_progress();  // the last state, also after a stop between two outputs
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
  if (restarted) summary["restarted_from"] = o.restart;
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
  timing["checkpoint_s"] = checkpoints.seconds;
  timing["checkpoint_writes"] = checkpoints.writes;
  timing["checkpoint_bytes"] = double(checkpoints.bytes);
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
  if (!o.quiet && checkpoints.writes)
    std::printf("  %-24s %9.3f s  %5.1f %%  (%d writes of %s, RUNDIR/checkpoints/)\n", "output.checkpoint",
                checkpoints.seconds, wall > 0 ? 100 * checkpoints.seconds / wall : 0, checkpoints.writes,
                units::format_bytes(double(checkpoints.bytes)).c_str());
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