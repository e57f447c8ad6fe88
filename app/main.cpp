// jeterosion: command line. Subcommands are wired here; each lives in its own app/ file.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <thread>

#include "app/commands.hpp"
#include "app/run.hpp"
#include "app/sweep.hpp"
#include "sim/core/core.hpp"
#include "sim/scene/keys.hpp"

static const char* kExitCodes =
    "Exit codes: 0 done; 1 internal error; 2 bad input or refused by preflight (nothing written); "
    "3 numerical instability (diagnosis printed and in summary.json); 4 run finished but --movie failed "
    "(outputs written); 130 interrupted (Ctrl-C, outputs written).";

// --threads: 1 .. 4 x the hardware threads (at least 64): more only oversubscribes the cores, and
// OpenMP cannot create an unbounded team (100000 threads crashed the runtime).
static int max_threads() {
  const unsigned hw = std::thread::hardware_concurrency();
  return int(std::max(64u, 4 * std::max(1u, hw)));
}

static CLI::Validator thread_count() {
  const int hi = max_threads();
  return CLI::Validator(
      [hi](std::string& v) -> std::string {
        char* end = nullptr;
        long n = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end || n < 1 || n > hi)
          return "thread count must be an integer from 1 to " + std::to_string(hi) + " (4 x the " +
                 std::to_string(std::thread::hardware_concurrency()) + " hardware threads, at least 64), got '" + v + "'";
        return {};
      },
      "INT in [1, " + std::to_string(hi) + "]");
}

int main(int argc, char** argv) {
  // `jeterosion check SCENE | head -1`: a closed pipe is an error on write, not a signal death
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"jeterosion: 2D DEM-LBM simulator of erosion onset under an impinging jet.\n" + std::string(kExitCodes),
               "jeterosion"};
  app.set_version_flag("--version", std::string("jeterosion ") + JE_VERSION);
  app.require_subcommand(1);
  app.footer(kExitCodes);

  je::app::RunOptions run;
  auto* r = app.add_subcommand("run", "Run a scene; outputs go to --out (default out/<scene name>)");
  r->add_option("scene", run.scene, "scene file (TOML, SI units)")->required();
  r->add_option("--out", run.out, "output folder (refused if it exists and is not empty, unless --force)");
  r->add_option("--set", run.overrides, "override a scene key: section.key=value (repeatable)");
  r->add_option("--threads", run.threads, "OpenMP threads (default: all cores)")->check(thread_count());
  r->add_flag("--force", run.force, "replace an existing output folder");
  r->add_flag("--movie", run.movie, "assemble the frames into an MP4 with ffmpeg at the end");
  r->add_flag("--quiet", run.quiet, "no progress or tables");
  r->add_option("--restart", run.restart,
                 "continue a run from its checkpoint (RUNDIR/checkpoints/latest.jeck or last_good.jeck); the scene "
                 "and --set options must be the run's; outputs go on in RUNDIR unless --out names another folder");
  r->add_flag("--checkpoints,!--no-checkpoints", run.checkpoints,
              "write RUNDIR/checkpoints/latest.jeck at every output (default on)");
  r->footer(kExitCodes);

  je::app::RunOptions chk;
  chk.check_only = true;
  auto* c = app.add_subcommand("check", "Validate a scene and print the units table and step plan; run nothing");
  c->add_option("scene", chk.scene, "scene file")->required();
  c->add_option("--set", chk.overrides, "override a scene key: section.key=value (repeatable)");
  c->footer(kExitCodes);

  je::app::BenchOptions bench;
  auto* b = app.add_subcommand("bench", "Measure memory bandwidth, LBM MLUPS, DEM grain-steps/s, coupled-scene cost");
  b->add_option("--sizes", bench.sizes, "LBM box sizes (default 1000 2000)")->check(CLI::Range(8, 1000000));
  b->add_option("--seconds", bench.seconds, "seconds per measurement (default 1.5)")->check(CLI::Range(0.01, 3600.0));
  b->add_option("--json", bench.json, "also write the results as JSON to this file");
  b->add_flag("--quick", bench.quick, "small sizes, short runs (smoke test)");
  b->add_option("--only", bench.only, "lbm | dem | coupled | cost | all (default all; cost: calibrate the cost model)")
      ->check(CLI::IsMember({"lbm", "dem", "coupled", "cost", "all"}));

  je::app::BedOptions bed;
  auto* bd = app.add_subcommand("bed", "Build a random polydisperse bed by deposition and write a bed file");
  bd->add_option("scene", bed.scene, "scene with a [grains] generated-bed block")->required();
  bd->add_option("--out", bed.out, "bed file to write")->required();
  bd->add_option("--set", bed.overrides, "override a scene key (repeatable)");
  bd->add_option("--threads", bed.threads, "OpenMP threads")->check(thread_count());
  bd->add_flag("--force", bed.force, "overwrite an existing bed file");

  je::app::RenderOptions ren;
  auto* rd = app.add_subcommand("render", "Re-render frames from a run's snapshots without simulating again");
  rd->add_option("rundir", ren.rundir, "run folder with snapshots/")->required();
  rd->add_option("--field", ren.fields, "field(s) to render: speed pressure vorticity (default: the run's frames)");
  rd->add_option("--every", ren.every, "render every n-th snapshot (default 1)")->check(CLI::Range(1, 1000000));
  rd->add_option("--out", ren.out, "output folder for frames (default RUNDIR/frames)");

  je::app::MovieOptions mov;
  auto* mv = app.add_subcommand("movie", "Assemble a run's frames into an MP4 (needs ffmpeg)");
  mv->add_option("rundir", mov.rundir, "run folder")->required();
  mv->add_option("--field", mov.field, "field (default speed)");
  mv->add_option("--fps", mov.fps, "frames per second of the movie (default 20)")->check(CLI::Range(1, 240));
  mv->add_option("--out", mov.out, "the MP4 file to write (default RUNDIR/<field>.mp4)");

  je::app::SweepOptions sw;
  auto* s = app.add_subcommand("sweep", "Run a parametric study (local processes or MPI ranks)");
  s->add_option("study", sw.study_file, "study file (TOML)")->required();
  s->add_option("--out", sw.out_dir, "study folder (default out/<study name>)");
  s->add_option("--jobs", sw.jobs, "cases run in parallel (default 1)")->check(CLI::Range(1, 1024));
  s->add_option("--threads", sw.threads_per_case, "OpenMP threads per case (default 1)")->check(thread_count());
  s->add_flag("--force", sw.force, "start the study afresh (default: resume)");
  s->add_option("--progress-every", sw.progress_every,
                "seconds between status lines of the running cases, read from their progress.json "
                "(default 60; 0: none)")
      ->check(CLI::Range(0.0, 1e6));
  s->add_option("--only", sw.only,
                "run only the cases with these values of a grid key: KEY=V1,V2,... (repeatable; every one must "
                "hold); the others stay for a later sweep in the same --out");
  bool no_shared_beds = false;
  s->add_flag("--no-shared-beds", no_shared_beds,
              "every case deposits its own generated bed (default: cases that would deposit the same bed read one "
              "deposited once into OUT/beds/)");
  s->add_flag("--quiet", sw.quiet, "no per-case lines (finished cases, status of the running ones)");
  s->add_flag("--status", sw.status,
              "print where the study in --out stands (each case: finished, its progress, or not started) and run "
              "nothing");

  je::app::TradeoffOptions tr;
  auto* t = app.add_subcommand("tradeoff", "Accuracy versus time on a scene: a resolution ladder (cells per grain or "
                                           "obstacle diameter, or per nozzle width) plus --vary knobs; errors against "
                                           "the finest level and Richardson, Pareto plot, recommendation. Without "
                                           "SCENE: the cylinder benchmark (assets/scenes/cylinder_benchmark.toml)");
  t->add_option("scene", tr.scene, "scene file (default: the Schaefer-Turek cylinder benchmark)");
  t->add_option("--vary", tr.vary, "another knob: KEY=V1,V2,... run at the coarsest level (repeatable)");
  t->add_option("--set", tr.overrides, "override a scene key for every variant (repeatable)");
  t->add_option("--levels", tr.levels, "resolution levels, refined by sqrt(2) from the scene's dx (default 4)");
  t->add_option("--cells-per-d", tr.cells, "resolution levels as cells per reference length (overrides --levels)")
      ->delimiter(',');
  t->add_option("--jobs", tr.jobs, "cases run at once (default 1; more distorts the wall times)");
  t->add_option("--threads", tr.threads, "OpenMP threads per case (default cores / jobs)");
  t->add_option("--json", tr.json, "also write the summary JSON here");
  t->add_option("--out", tr.out, "output folder (default out/tradeoff_<scene name>)");
  t->add_flag("--force", tr.force, "replace an existing output folder");
  t->add_flag("--quick", tr.quick, "3 levels instead of 4");

  auto* ky = app.add_subcommand("keys", "Print the scene-file key reference (Markdown; README.md's \"Scene keys\" is "
                                       "this output, and tests/scene checks that they agree)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : je::app::kBadInput;
  }
  try {
    if (*r) return je::app::run_main(run);
    if (*c) return je::app::run_main(chk);
    if (*b) return je::app::bench_main(bench);
    if (*bd) return je::app::bed_main(bed);
    if (*rd) return je::app::render_main(ren);
    if (*mv) return je::app::movie_main(mov);
    if (*s) {
      if (sw.exe.empty()) sw.exe = "/proc/self/exe";
      sw.share_beds = !no_shared_beds;
      return je::app::sweep_main(sw);
    }
    if (*t) return je::app::tradeoff_main(tr);
    if (*ky) {
      std::fputs(je::scene::key_reference_markdown().c_str(), stdout);
      return 0;
    }
  } catch (const je::InputError& e) {
    je::app::print_input_error(e);
    return je::app::kBadInput;
  } catch (const je::InstabilityError& e) {
    std::fprintf(stderr, "error: numerical instability: %s\n", e.what());
    return je::app::kUnstable;
  } catch (const std::filesystem::filesystem_error& e) {
    // a path the user gave that cannot be read or written: bad input, not an internal error
    std::fprintf(stderr, "error: %s: %s\n", e.path1().string().c_str(), e.code().message().c_str());
    return je::app::kBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory: the run needs more memory than this machine gave it; coarsen "
                         "domain.dx or shrink domain.size (`jeterosion check SCENE` prints the estimate)\n");
    return je::app::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return je::app::kInternal;
  }
  return 0;
}
