// `jeterosion sweep`: study file -> cases -> child processes -> results.csv -> summary + plots.
// The parts: study.cpp (study file, cases), sweep_runner.cpp (child processes, scheduler, a
// case's results), sweep_output.cpp (output folder, results store, summary), sweep_mpi.cpp,
// sweep_beds.cpp (beds several cases share, deposited once).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>


#include "app/sweep_parts.hpp"
#include "sim/core/core.hpp"

namespace je::app {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// [SECTION] sweep_main
// ---------------------------------------------------------------------------------------
int sweep_main(const SweepOptions& opt) {
  Mpi mpi;
  const bool root = mpi.rank == 0;

  Study study;
  std::vector<Case> cases;
  std::vector<bool> selected;
  int bad = 0;
  try {
    if (opt.jobs < 1) throw InputError("--jobs", "--jobs", "--jobs must be >= 1");
    if (opt.threads_per_case < 1) throw InputError("--threads", "--threads", "--threads must be >= 1");
    study = load_study(opt.study_file);
    cases = expand_cases(study);
    selected = select_cases(study, cases, opt.only);
    if (opt.force && !opt.only.empty())
      throw InputError("--force", "--force",
                       "--force discards the results of every case of the study, also those --only leaves out; "
                       "to redo some cases, remove their rows from results.csv (or their folders) and resume");
  } catch (const InputError& e) {
    if (root || !mpi.on) std::fprintf(stderr, "%s: %s: %s\n", e.where.c_str(), e.key.empty() ? "-" : e.key.c_str(), e.what());
    else std::fprintf(stderr, "[rank %d] %s: %s: %s\n", mpi.rank, e.where.c_str(), e.key.c_str(), e.what());
    bad = 1;
  }
  if (mpi.max_all(bad)) return 2;

  const std::string out = opt.out_dir.empty() ? "out/" + study.name : opt.out_dir;
  if (opt.status) {  // read only: no lock, nothing written
    if (root)
      for (auto& l : study_status(study, cases, out)) std::printf("%s\n", l.c_str());
    return 0;
  }
  std::string exe = opt.exe.empty() ? fs::read_symlink("/proc/self/exe").string() : opt.exe;
  if (!opt.exe.empty() && access(exe.c_str(), X_OK) != 0) {
    if (root) std::fprintf(stderr, "--exe: -: '%s' is not an executable file\n", exe.c_str());
    return 2;
  }
  SignalGuard signals;
  Runner runner{study, opt, out, exe, child_environment(opt.threads_per_case), result_columns(study)};
  ResultStore store{out + "/results.csv", runner.columns, {}, int(cases.size()), 0, 0, study.metric, opt.quiet};

  std::vector<int> pending;
  Prepared prep;
  int fail = 0;
  if (root) {
    try {
      prep = prepare_output(study, opt, out, cases, store);
      pending = prep.pending;
    } catch (const InputError& e) {
      std::fprintf(stderr, "%s: %s: %s\n", e.where.c_str(), e.key.c_str(), e.what());
      fail = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "jeterosion sweep: cannot prepare '%s': %s\n", out.c_str(), e.what());
      fail = 1;
    }
  }
  if (int f = mpi.max_all(fail)) return f;
  mpi.bcast(pending);
  // --only: the unfinished cases it leaves out wait for a later sweep (same list on every rank).
  std::size_t left_out = 0;
  {
    std::size_t kept = 0;
    for (const int k : pending)
      if (selected[std::size_t(k)]) pending[kept++] = k;
    left_out = pending.size() - kept;
    pending.resize(kept);
  }
  store.to_run = int(pending.size());
  if (root && !opt.quiet) {
    std::printf("jeterosion sweep: study '%s': %zu case(s), %zu to run, %d job(s)%s, %d thread(s) per case\n",
                study.name.c_str(), cases.size(), pending.size(), opt.jobs,
                mpi.on ? (" on each of " + std::to_string(mpi.size) + " MPI ranks").c_str() : "", opt.threads_per_case);
    if (left_out)
      std::printf("jeterosion sweep: --only leaves %zu unfinished case(s) for later\n", left_out);
  }

  // Shared beds (sweep_beds.cpp): the cases that would deposit the same bed read one deposited
  // once. Every rank plans alike from the same pending list (the same scene files).
  BedPlan beds;
  if (opt.share_beds) {
    int plan_fail = 0;
    try {
      beds = plan_shared_beds(study, cases, pending, out, opt.threads_per_case);
    } catch (const InputError& e) {  // the study loader has parsed every case's scene already
      if (root) std::fprintf(stderr, "%s: %s: %s\n", e.where.c_str(), e.key.c_str(), e.what());
      plan_fail = 2;
    }
    if (int f = mpi.max_all(plan_fail)) return f;
    if (root && !opt.quiet && !beds.groups.empty()) {
      std::size_t n = 0;
      for (auto& g : beds.groups) n += g.case_ids.size();
      std::printf("jeterosion sweep: %zu generated bed(s) shared by %zu case(s), deposited once each into %s/beds "
                  "(--no-shared-beds: each case deposits its own)\n", beds.groups.size(), n, out.c_str());
    }
  }
  // Dealt over ranks: the same pending list on every rank, no dispatcher round trips; a shared
  // bed's cases on one rank, every other case round-robin.
  std::vector<const Case*> mine;
  for (const int k : deal_to_rank(pending, beds, mpi.rank, mpi.size)) mine.push_back(&cases[std::size_t(k)]);

  bool complete = true;
  try {
    if (root) {
      int workers_left = mpi.on ? mpi.size - 1 : 0;
      auto add = [&](int index, std::vector<std::string> row) { store.add(index, std::move(row)); };
      std::function<void()> pump = [&] {
        if (workers_left > 0) workers_left -= mpi.receive(add, &complete);
      };
      complete = runner.run(mine, [&](const Case& c, std::vector<std::string> row) { add(c.index, std::move(row)); },
                            pump, &beds) && complete;
      while (workers_left > 0) {
        pump();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    } else {
      const bool ok = runner.run(mine, [&](const Case& c, std::vector<std::string> row) { mpi.send_row(c.index, row); },
                                 nullptr, &beds);
      mpi.send_done(ok);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jeterosion sweep: internal error: %s\n", e.what());
    return 1;
  }

  if (!complete || stop_requested()) {
    std::fprintf(stderr, "jeterosion sweep: interrupted: %zu of %zu case(s) finished; run the same command again to resume\n",
                 store.rows.size(), cases.size());
    return 130;
  }
  if (left_out && root && !opt.quiet)
    std::printf("jeterosion sweep: %zu case(s) left out by --only are not run yet; the same command without --only "
                "runs them (finished cases are kept)\n", left_out);
  int failed = 0;
  const int si = int(std::find(store.columns.begin(), store.columns.end(), "status") - store.columns.begin());
  for (auto& [i, r] : store.rows) failed += r[std::size_t(si)] != "ok";
  try {
    finish_study(study, out, store, opt.quiet);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jeterosion sweep: summary failed: %s\n", e.what());
    return 1;
  }
  if (failed) {
    std::fprintf(stderr, "jeterosion sweep: %d of %zu case(s) failed (see status/exit_code in %s/results.csv and %s/logs)\n",
                 failed, cases.size(), out.c_str(), out.c_str());
    return 1;
  }
  return 0;
}

}  // namespace je::app
