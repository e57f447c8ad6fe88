#pragma once
// [SECTION] `jeterosion run` / `check`: CLI -> scene -> Simulation -> outputs and frames.
// app/ owns files, output cadence and run names; sim/ never touches the file system for outputs.
#include <string>
#include <vector>

namespace je::app {

// Exit codes (README "Exit codes"): 0 done, 1 internal error, 2 bad input or refused by
// preflight, 3 numerical instability, 4 the run finished but its movie (--movie) could not be
// made, 130 interrupted (Ctrl-C; outputs written).
enum ExitCode { kOk = 0, kInternal = 1, kBadInput = 2, kUnstable = 3, kMovieFailed = 4, kInterrupted = 130 };

struct RunOptions {
  std::string scene;
  std::string out;                   // default out/<scene name>
  std::vector<std::string> overrides;
  int threads = 0;                   // 0: OpenMP default
  bool force = false;
  bool movie = false;
  bool quiet = false;
  bool check_only = false;           // `jeterosion check`
  std::string restart;               // --restart CHECKPOINT: continue that run
  bool checkpoints = true;           // RUNDIR/checkpoints/latest.jeck at every output
};

int run_main(const RunOptions& o);

// Shared by run and render: print "where: key: message" for InputError.
void print_input_error(const std::exception& e);

}  // namespace je::app
