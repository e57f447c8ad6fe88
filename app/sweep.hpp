#pragma once
// [SECTION] Parametric studies: `jeterosion sweep STUDY.toml` (paper Figs. 10 and 11).
//
// A study is a base scene plus a grid of `--set section.key=value` overrides; every point of
// the Cartesian product is one ordinary `jeterosion run` in its own child process and folder
// (OUT/cases/<case-id>). Running cases as child processes (not threads) means a case computes
// exactly what a single run computes, bit for bit, whether it ran alone, with --jobs N, or on an
// MPI rank; a crashing case cannot take the study down; and OMP_NUM_THREADS per case is exact.
//
// Files (all under OUT):
//   study.toml      copy of the study file (provenance)
//   results.csv     one row per finished case, in case order; fixed column set
//                   (case_id, grid keys, status, exit_code, kResultKeys, metric, case_wall_time_s)
//                   from each case's summary.json; rewritten atomically (tmp + rename) after
//                   each case, so a crash loses nothing.
//   summary.csv     mean and sample standard deviation (n-1) over seeds per group_by group.
//   plots/critical_velocity.png, plots/onset_locations.png (render module; skipped with a
//                   warning when no OpenGL context can be created).
//   cases/<id>/     the run's own output; logs/<id>.log its stdout + stderr.
// Restart: cases already in results.csv with status ok, or failed with exit 2 (bad input) or
// 3 (instability), are kept; every other case goes on from its last checkpoint
// (cases/<id>/checkpoints/latest.jeck, `run --restart`, log appended) or, without one or when
// `run` refuses it (exit 2), is (re)run from a clean folder.
// Part of a study: --only KEY=V1,V2 runs the matching cases only; the others keep their ids and
// wait for a later sweep in the same folder (SweepOptions::only).
// Shared beds: cases that would generate the same bed read one deposited once into OUT/beds/
// by a `jeterosion bed` child (sweep_beds.cpp, SweepOptions::share_beds).
// Cost of the driver itself: one fork/exec per case and a CSV rewrite per finished case
// (microseconds against runs of seconds to hours).
#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "sim/io/files.hpp"

namespace je::app {

using io::CsvTable;  // results.csv, summary.csv: the one table type (sim/io/files.hpp)

struct SweepOptions {
  std::string study_file;
  std::string out_dir;        // default: out/<study name> (relative to the working directory)
  int jobs = 1;               // cases run at once on this machine (per MPI rank under mpirun)
  int threads_per_case = 1;   // OMP_NUM_THREADS and --threads of each case
  bool force = false;         // discard earlier results in out_dir and run every case again
  std::string exe;            // jeterosion binary that runs the cases; default /proc/self/exe
  bool quiet = false;         // no per-case progress lines
  double progress_every = 60; // seconds between status lines of the running cases (0: none)
  bool status = false;        // print where the study in out_dir stands and run nothing
  // Run only the cases whose value on each named grid axis is one of those listed
  // ("grains.mean_diameter=2e-3,3e-3"; every entry must hold). The study stays whole: case ids,
  // results.csv, summary and plots are those of the full grid; the cases left out are run by a
  // later sweep without --only (or with other values) in the same --out.
  std::vector<std::string> only;
  // Cases that would deposit the same generated bed (same seed, size and deposition law) read
  // one deposited once into OUT/beds/ by a `jeterosion bed` child (same bits as depositing it
  // in each case); false (--no-shared-beds): every case deposits its own, as before.
  bool share_beds = true;
};

// Runs the whole study. Exit codes: 0 every case ok, 1 some case failed (recorded in
// results.csv with its exit code), 2 bad study input or out_dir in use (nothing written),
// 130 interrupted (finished cases are kept; run again to resume).
// Under `mpirun -n N` (detected from OMPI_COMM_WORLD_SIZE before MPI_Init, builds with
// JE_HAVE_MPI only) cases are dealt round-robin to the ranks (a shared bed's cases to one rank);
// rank 0 writes every file.
int sweep_main(const SweepOptions& opt);


// ---- study model (public for tests) ----

struct GridAxis {
  std::string key;                  // "grains.mean_diameter"
  std::vector<std::string> values;  // TOML text passed to --set ("0.002", "\"bgk\"", "1")
  int line = 0;                     // line of the key in the study file
};

struct Study {
  std::string file;        // study file as given
  std::string name;        // [study] name: a word, names the default output folder
  std::string base_scene;  // path of the base scene, resolved against the study's folder
  std::string metric;      // result key aggregated, e.g. onset.inlet_velocity_m_per_s
  std::vector<std::string> group_by;   // grid keys forming a group; seeds are averaged over
  std::vector<GridAxis> grid;          // in file order; the first key varies slowest
  std::vector<std::string> fixed_set;  // [set] overrides "section.key=value", file order
};

struct Case {
  int index = 0;
  std::string id;  // c003_grains.mean_diameter=0.002_scene.seed=1 (sanitised, deterministic)
  std::vector<std::string> values;  // one per Study::grid axis (TOML text)
};

// Parse + validate (every case's overrides are checked against the base scene with the scene
// parser, so a typo in a grid key fails here, before anything is written).
// Throws je::InputError{"file:line", key, message}.
Study load_study(const std::string& path);
Study parse_study_text(const std::string& text, const std::string& file_name,
                       const std::string& base_dir, bool check_scene = true);

std::vector<Case> expand_cases(const Study& s);            // Cartesian product, fixed order
// `sweep --only`: per case, whether it is selected (all true for no entries). Each entry is
// KEY=V1,V2,... with KEY a grid key and every V one of its values, compared as numbers where
// both read as numbers (1e-3 = 0.001), else as labels. Throws je::InputError{"--only", key, ...}.
std::vector<bool> select_cases(const Study& s, const std::vector<Case>& cases, const std::vector<std::string>& only);
std::vector<std::string> case_overrides(const Study& s, const Case& c);  // fixed set, then grid
std::string grid_value_label(const std::string& toml_text);  // "\"bgk\"" -> bgk

// Result keys always given a column (absent from a run's summary.json: "nan").
extern const std::vector<std::string> kResultKeys;
std::vector<std::string> result_columns(const Study& s);

// One status line of a running case from RUNDIR/progress.json (`run` writes it at every
// output): "running ID: t = 4.2 / 60 s simulated (7.0 %), inlet 0.321 m/s, leading grain 2435
// at 63 % of the onset threshold, 1234 s wall" (inlet and leader where the run has them);
// empty when the case has written none yet (or it cannot be read). `wall_s`: the case's wall
// time so far as the sweep counts it (this launch); < 0: the file's own (its run's process).
std::string progress_line(const std::string& id, const std::string& run_dir, double wall_s);

// A finished run's results, read from its summary.json (nlohmann-json), as flat text by key:
// "status" ("done" for every normal end, exit code 0; otherwise summary.json's status),
// "exit_code", "wall_time_s", "steps", "threads", "simulated_time_s", and every flat scalar of
// summary.json "scalars" ("onset.time_s", ...; null: "nan"). {} if the file is missing or
// not JSON (a case killed before it wrote its summary).
std::map<std::string, std::string> read_run_results(const std::string& run_dir);

// `sweep --status`: one line per case of the study in `out` (finished: its status and metric;
// started: its progress line; else not started) and whether a sweep holds the folder now.
// Reads only; returns the lines (the caller prints them).
std::vector<std::string> study_status(const Study& s, const std::vector<Case>& cases, const std::string& out);

// True when a finished case need not run again (status ok, or failed with exit 2 or 3).
bool case_is_final(const std::string& status, int exit_code);

// Child processes of a study or a tradeoff ladder. child_environment: ours, minus MPI launcher
// variables, with OMP_NUM_THREADS = threads. spawn: fork + exec with stdin from /dev/null,
// stdout and stderr to log_path (appended to with append_log: a resumed case keeps its first
// part), default SIGINT/SIGTERM, and the child killed when we die.
std::vector<std::string> child_environment(int threads);
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::vector<std::string>& env,
            const std::string& log_path, bool append_log = false);

}  // namespace je::app
