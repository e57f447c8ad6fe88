// The study's output folder (rank 0): the lock, results.csv kept after every case (an earlier
// run's final rows are kept on restart), study.toml for provenance, summary.csv and plots.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <utility>

#include "app/study_plots.hpp"
#include "app/sweep_parts.hpp"
#include "sim/core/core.hpp"
#include "sim/io/files.hpp"

namespace je::app {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// [SECTION] Results store
// ---------------------------------------------------------------------------------------
CsvTable ResultStore::table() const {
  CsvTable t(columns);
  for (auto& [i, r] : rows) t.text_row(r);
  return t;
}

void ResultStore::add(int index, std::vector<std::string> row) {
  rows[index] = std::move(row);
  save();
  ++finished_now;
  if (quiet) return;
  const auto& r = rows[index];
  auto cell = [&](const std::string& name) {
    auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? std::string("?") : r[std::size_t(it - columns.begin())];
  };
  std::printf("[%d/%d] %s %s exit=%s %s=%s (%s s)\n", finished_now, to_run, cell("case_id").c_str(),
              cell("status").c_str(), cell("exit_code").c_str(), metric.c_str(), cell(metric).c_str(),
              cell("case_wall_time_s").c_str());
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Output folder
// ---------------------------------------------------------------------------------------
Prepared::Prepared(Prepared&& o) noexcept : lock_fd(o.lock_fd), pending(std::move(o.pending)) { o.lock_fd = -1; }
Prepared& Prepared::operator=(Prepared&& o) noexcept {
  std::swap(lock_fd, o.lock_fd);
  std::swap(pending, o.pending);
  return *this;
}
Prepared::~Prepared() {
  if (lock_fd >= 0) close(lock_fd);
}

Prepared prepare_output(const Study& s, const SweepOptions& opt, const std::string& out,
                        const std::vector<Case>& cases, ResultStore& store) {
  Prepared p;
  fs::create_directories(out);
  p.lock_fd = open((out + "/.sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (p.lock_fd < 0 || flock(p.lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(out, "--out", "another sweep is running in '" + out + "' (lock " + out +
                                       "/.sweep.lock held); wait for it or choose another --out");
  if (opt.force)
    for (const char* f : {"results.csv", "summary.csv", "cases", "logs", "plots"}) fs::remove_all(out + "/" + f);
  fs::create_directories(out + "/cases");
  fs::create_directories(out + "/logs");

  const std::string text = io::read_file(s.file);
  const std::string old_study = out + "/study.toml";
  if (fs::is_regular_file(old_study) && io::read_file(old_study) != text)
    std::fprintf(stderr, "jeterosion sweep: warning: %s differs from the study that wrote %s/results.csv; "
                 "finished cases with the same id are kept (use --force to run all again)\n", s.file.c_str(), out.c_str());
  io::write_file_atomic(old_study, text);

  std::map<std::string, int> index_of;
  for (auto& c : cases) index_of[c.id] = c.index;
  const CsvTable old_rows = CsvTable::read(out + "/results.csv");
  const int ci = old_rows.index("case_id"), si = old_rows.index("status"), ei = old_rows.index("exit_code");
  int kept = 0, dropped = 0;
  if (ci >= 0 && si >= 0 && ei >= 0) {
    for (std::size_t k = 0; k < old_rows.rows(); ++k) {
      const auto& r = old_rows.at(k);
      auto it = index_of.find(r[std::size_t(ci)]);
      if (it == index_of.end() || !case_is_final(r[std::size_t(si)], std::atoi(r[std::size_t(ei)].c_str()))) {
        ++dropped;
        continue;
      }
      std::vector<std::string> row;  // re-mapped by column name: a column added since reads nan
      for (auto& col : store.columns) {
        const int j = old_rows.index(col);
        row.push_back(j >= 0 ? r[std::size_t(j)] : "nan");
      }
      store.rows[it->second] = std::move(row);
      ++kept;
    }
  }
  store.save();
  for (auto& c : cases)
    if (!store.rows.count(c.index)) p.pending.push_back(c.index);
  if (kept && !opt.quiet)
    std::printf("jeterosion sweep: resuming: %d case(s) already finished%s\n", kept,
                dropped ? " (unfinished or failed ones are redone)" : "");  // how many run: sweep_main (--only)
  return p;
}

void finish_study(const Study& s, const std::string& out, const ResultStore& store, bool quiet) {
  CsvTable t = store.table();
  auto groups = aggregate(s, t);
  write_summary_csv(out + "/summary.csv", s, groups);
  std::vector<std::string> warnings;
  fs::create_directories(out + "/plots");
  int n = write_study_plots(out + "/plots", s, t, groups, &warnings);
  for (auto& w : warnings) std::fprintf(stderr, "jeterosion sweep: warning: %s\n", w.c_str());
  if (!quiet) std::printf("jeterosion sweep: %s/results.csv, %s/summary.csv, %d plot(s) in %s/plots\n", out.c_str(),
                          out.c_str(), n, out.c_str());
}

}  // namespace je::app
