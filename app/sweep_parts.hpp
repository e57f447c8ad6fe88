#pragma once
// [SECTION] The study driver's parts (private to app/sweep*.cpp): the case runner (child
// processes, at most --jobs at once), the output folder (lock, results store, summary and
// plots) and the MPI layer (cases dealt round-robin, rows sent to rank 0).
#include <signal.h>
#include <sys/types.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "app/sweep.hpp"

namespace je::app {

// SIGINT/SIGTERM request a stop for the guard's lifetime (then the old handlers come back).
struct SignalGuard {
  struct sigaction old_int {}, old_term {};
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};
bool stop_requested();

// [SECTION] Shared beds (sweep_beds.cpp)
// One generated bed that several pending cases would deposit alike (same dem::BedSpec, same
// threads): deposited once by `jeterosion bed` into `file`, then read by each of its cases through
// `set_key` (grains.bed for moving grains, obstacles.bed for a fixed bed).
struct BedGroup {
  std::string key;                     // the BedSpec in full precision (equal keys, equal beds)
  std::string name;                    // bed_seed1_D2mm_<hash>: file stem, log name
  std::string file;                    // absolute: OUT/beds/NAME.txt (written whole, then renamed)
  std::string set_key;                 // "grains.bed" or "obstacles.bed"
  std::vector<std::string> overrides;  // the first case's overrides: the `bed` child's --set
  std::vector<std::string> case_ids;   // the pending cases that read it, in case order
};
struct BedPlan {
  std::vector<BedGroup> groups;
  std::map<int, int> group_of;  // case index -> group, for the cases that share a bed
};
// Groups the pending cases by the bed they would generate; a bed is shared when two or more cases
// of the whole study read it (so one run now under --only leaves it for the others' later sweep).
// Throws je::InputError (a case's scene; the study loader has parsed each already).
BedPlan plan_shared_beds(const Study& study, const std::vector<Case>& cases, const std::vector<int>& pending,
                         const std::string& out, int threads);
// This rank's cases: a shared bed's cases stay on one rank, other cases are dealt round-robin.
std::vector<int> deal_to_rank(const std::vector<int>& pending, const BedPlan& plan, int rank, int size);

// [SECTION] Case runner (sweep_runner.cpp)
struct Runner {
  const Study& study;
  const SweepOptions& opt;
  std::string out, exe;
  std::vector<std::string> env;
  std::vector<std::string> columns;

  std::string case_dir(const Case& c) const { return out + "/cases/" + c.id; }
  // One finished case -> its results.csv row (columns order), from its summary.json.
  std::vector<std::string> make_row(const Case& c, int exit_code, double wall_s) const;
  // Runs `cases` with at most opt.jobs children at once; `done(case, row)` on each finish;
  // `poll()` between checks (MPI message pump on rank 0). Returns false if interrupted.
  // `beds` (may be null): the shared beds of these cases; each is deposited (a `bed` child,
  // counted against --jobs) before the first of its cases starts, unless OUT/beds has it from an
  // earlier sweep; a case whose bed failed deposits its own (and fails or not as it would alone).
  bool run(const std::vector<const Case*>& cases, const std::function<void(const Case&, std::vector<std::string>)>& done,
           const std::function<void()>& poll, const BedPlan* beds = nullptr);
};

// [SECTION] Output folder, rank 0 (sweep_output.cpp)
// Rank 0's results: rows by case index, rewritten to results.csv after each change.
struct ResultStore {
  std::string path;
  std::vector<std::string> columns;
  std::map<int, std::vector<std::string>> rows;
  int total = 0, finished_now = 0, to_run = 0;
  std::string metric;
  bool quiet = false;

  CsvTable table() const;
  void save() const { table().save(path); }
  void add(int index, std::vector<std::string> row);  // save, then one progress line
};

struct Prepared {
  int lock_fd = -1;  // flock on OUT/.sweep.lock: held (and closed) for the sweep's lifetime
  std::vector<int> pending;  // case indices to run, in case order
  Prepared() = default;
  Prepared(const Prepared&) = delete;
  Prepared& operator=(const Prepared&) = delete;
  Prepared(Prepared&& o) noexcept;
  Prepared& operator=(Prepared&& o) noexcept;
  ~Prepared();
};

// Lock, optional wipe, keep final rows of an earlier run. Throws InputError if in use.
Prepared prepare_output(const Study& s, const SweepOptions& opt, const std::string& out,
                        const std::vector<Case>& cases, ResultStore& store);
// summary.csv and plots/ from the finished rows.
void finish_study(const Study& s, const std::string& out, const ResultStore& store, bool quiet);

// [SECTION] MPI (sweep_mpi.cpp); without JE_HAVE_MPI, or without a launcher, one rank.
struct Mpi {
  bool on = false;
  int rank = 0, size = 1;
  Mpi();
  ~Mpi();
  Mpi(const Mpi&) = delete;
  Mpi& operator=(const Mpi&) = delete;
  int max_all(int v) const;              // maximum over the ranks
  void bcast(std::vector<int>& v) const;  // rank 0's v to every rank
  // Rank > 0: one finished case's row to rank 0; done: this rank has no more (false if interrupted).
  void send_row(int index, const std::vector<std::string>& row) const;
  void send_done(bool complete) const;
  // Rank 0: receives what has arrived; add(index, row) per row; returns the ranks that said
  // done since the last call, and clears *complete if one of them was interrupted.
  int receive(const std::function<void(int, std::vector<std::string>)>& add, bool* complete) const;
};

}  // namespace je::app
