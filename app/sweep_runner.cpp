// The study's case runner: each case is one `jeterosion run` child process in its own folder
// (fork + exec), at most --jobs at once; a finished case's row is read from its summary.json.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

#include "app/run.hpp"
#include "app/sweep_parts.hpp"
#include "sim/io/json.hpp"

extern char** environ;

namespace je::app {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// [SECTION] Stop requests
// ---------------------------------------------------------------------------------------
namespace {
volatile sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }
}  // namespace

SignalGuard::SignalGuard() {
  g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}
SignalGuard::~SignalGuard() {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}
bool stop_requested() { return g_stop != 0; }

// ---------------------------------------------------------------------------------------
// [SECTION] A run's results from its summary.json
// ---------------------------------------------------------------------------------------
namespace {
std::string json_cell(const io::Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) return "nan";
    char b[40];  // a whole number (steps written as a double) in full, others with 9 digits
    std::snprintf(b, sizeof b, d == std::floor(d) && std::abs(d) < 1e15 ? "%.0f" : "%.9g", d);
    return b;
  }
  return "nan";  // null (a non-finite number), or a structure where a scalar was expected
}
}  // namespace

std::map<std::string, std::string> read_run_results(const std::string& run_dir) {
  std::map<std::string, std::string> m;
  const std::string path = run_dir + "/summary.json";
  if (!fs::is_regular_file(path)) return m;
  io::Json j;
  try {
    j = io::read_json(path);
  } catch (const std::exception&) {
    return m;
  }
  if (!j.is_object()) return m;
  const int code = j.contains("exit_code") && j["exit_code"].is_number() ? j["exit_code"].get<int>() : -1;
  if (j.contains("status")) m["status"] = code == 0 ? std::string("done") : json_cell(j["status"]);
  if (code >= 0) m["exit_code"] = std::to_string(code);
  auto put = [&](const char* key, const char* pointer) {
    const io::Json::json_pointer p(pointer);
    if (j.contains(p)) m[key] = json_cell(j.at(p));
  };
  put("wall_time_s", "/timing/wall_s");
  put("steps", "/timing/steps");
  put("threads", "/timing/threads");
  put("simulated_time_s", "/simulated_time_s");
  if (j.contains("scalars") && j["scalars"].is_object())
    for (auto& [k, v] : j["scalars"].items()) m[k] = json_cell(v);
  return m;
}

std::string progress_line(const std::string& id, const std::string& run_dir, double wall_s) {
  const std::string path = run_dir + "/progress.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "";
  io::Json j;
  try {
    j = io::read_json(path);
  } catch (const std::exception&) {
    return "";
  }
  const double t = io::number_at(j, "/simulated_time_s"), d = io::number_at(j, "/duration_s");
  if (!std::isfinite(t) || !std::isfinite(d) || d <= 0) return "";
  char b[512];
  int n = std::snprintf(b, sizeof b, "running %s: t = %.4g / %.4g s simulated (%.1f %%)", id.c_str(), t, d,
                        100 * t / d);
  const double u = io::number_at(j, "/inlet_velocity_m_per_s");
  if (std::isfinite(u) && n > 0 && n < int(sizeof b))
    n += std::snprintf(b + n, sizeof b - std::size_t(n), ", inlet %.4g m/s", u);
  const double lp = io::number_at(j, "/onset_leader_progress"), lg = io::number_at(j, "/onset_leader_grain_id");
  if (std::isfinite(lp) && std::isfinite(lg) && n > 0 && n < int(sizeof b))
    n += lp >= 1 ? std::snprintf(b + n, sizeof b - std::size_t(n), ", leading grain %.0f past the onset threshold", lg)
                 : std::snprintf(b + n, sizeof b - std::size_t(n), ", leading grain %.0f at %.0f %% of the onset threshold",
                                 lg, 100 * lp);
  if (wall_s < 0) wall_s = io::number_at(j, "/wall_s");
  if (std::isfinite(wall_s) && n > 0 && n < int(sizeof b))
    std::snprintf(b + n, sizeof b - std::size_t(n), ", %.0f s wall", wall_s);
  return b;
}

std::vector<std::string> study_status(const Study& s, const std::vector<Case>& cases, const std::string& out) {
  std::vector<std::string> lines;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) {
    lines.push_back("study '" + s.name + "': no study folder at " + out + " (nothing run yet)");
    return lines;
  }
  std::map<std::string, std::vector<std::string>> rows;  // case id -> results.csv row
  CsvTable t;
  if (fs::is_regular_file(out + "/results.csv", ec)) {
    try {
      t = CsvTable::read(out + "/results.csv");
      for (auto& r : t.cells())
        if (!r.empty()) rows[r[0]] = r;
    } catch (const std::exception&) {
    }
  }
  auto col = [&](const std::vector<std::string>& r, const std::string& name) -> std::string {
    const int i = t.index(name);
    return i >= 0 && std::size_t(i) < r.size() ? r[std::size_t(i)] : "";
  };
  int finished = 0, started = 0;
  std::vector<std::string> body;
  for (const Case& c : cases) {
    const auto it = rows.find(c.id);
    if (it != rows.end() && case_is_final(col(it->second, "status"), std::atoi(col(it->second, "exit_code").c_str()))) {
      ++finished;
      body.push_back("  " + c.id + ": " + col(it->second, "status") + ", " + s.metric + " = " + col(it->second, s.metric));
      continue;
    }
    const std::string dir = out + "/cases/" + c.id;
    std::string line = progress_line(c.id, dir, -1);
    if (!line.empty()) {
      ++started;
      line = line.substr(std::string("running ").size());  // running or stopped: said below
      if (fs::is_regular_file(dir + "/checkpoints/latest.jeck", ec)) line += " (checkpoint to resume from)";
      body.push_back("  " + line);
    } else {
      body.push_back("  " + c.id + ": not started");
    }
  }
  // A sweep holds OUT/.sweep.lock (flock) while it runs (prepare_output).
  bool busy = false;
  const int fd = open((out + "/.sweep.lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    busy = flock(fd, LOCK_EX | LOCK_NB) != 0;
    close(fd);
  }
  char head[512];
  std::snprintf(head, sizeof head, "study '%s' in %s: %zu case(s), %d finished, %d started, %zu not started; %s",
                s.name.c_str(), out.c_str(), cases.size(), finished, started, cases.size() - finished - started,
                busy                              ? "a sweep is running on it now"
                : finished == int(cases.size()) ? "all finished"
                                                  : "no sweep running (the same command without --status resumes)");
  lines.push_back(head);
  for (auto& b : body) lines.push_back(b);
  // Shared beds (sweep_beds.cpp): deposited (OUT/beds/*.txt, times in beds.csv) or started (a
  // .part file: depositing now if a sweep is running, else redone by the next sweep).
  if (fs::is_directory(out + "/beds", ec)) {
    std::vector<std::string> done, part;
    for (auto& e : fs::directory_iterator(out + "/beds", ec)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 4 && n.compare(n.size() - 4, 4, ".txt") == 0) done.push_back(n.substr(0, n.size() - 4));
      if (n.size() > 9 && n.compare(n.size() - 9, 9, ".txt.part") == 0) part.push_back(n.substr(0, n.size() - 9));
    }
    std::sort(done.begin(), done.end());
    std::sort(part.begin(), part.end());
    std::string l = "  shared beds in " + out + "/beds: " + std::to_string(done.size()) + " deposited";
    for (auto& n : done) l += (&n == &done.front() ? " (" : ", ") + n + (&n == &done.back() ? ")" : "");
    if (!part.empty()) l += "; " + std::to_string(part.size()) + (busy ? " depositing now" : " started, not finished");
    lines.push_back(l);
  }
  return lines;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Child processes
// ---------------------------------------------------------------------------------------
// Environment of a case: ours, minus MPI launcher variables (a case is a plain process, the
// same under mpirun as locally), with OMP_NUM_THREADS fixed.
std::vector<std::string> child_environment(int threads) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    std::string v(*e);
    if (v.rfind("OMP_NUM_THREADS=", 0) == 0 || v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 ||
        v.rfind("PMI_", 0) == 0)
      continue;
    env.push_back(v);
  }
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

// fork + exec (not posix_spawn) for PR_SET_PDEATHSIG: if the sweep dies (SIGKILL, node
// failure) its cases die with it, so a restarted sweep never races an orphaned run over the
// same case folder. Only async-signal-safe calls between fork and exec.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::vector<std::string>& env,
            const std::string& log_path, bool append_log) {
  std::vector<char*> argv, envp;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  std::fflush(nullptr);
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(137);
    int in = open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    int lg = open(log_path.c_str(), O_WRONLY | O_CREAT | (append_log ? O_APPEND : O_TRUNC), 0644);
    if (lg >= 0) { dup2(lg, 1); dup2(lg, 2); }
    struct sigaction sa {};
    sa.sa_handler = SIG_DFL;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    execve(exe.c_str(), argv.data(), envp.data());
    const char msg[] = "jeterosion: exec of the case binary failed\n";
    if (write(2, msg, sizeof msg - 1) < 0) {
      // stderr is gone: nothing left to tell, the exit code 127 still reports the failure
    }
    _exit(127);
  }
  return pid;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Scheduler
// ---------------------------------------------------------------------------------------
std::vector<std::string> Runner::make_row(const Case& c, int exit_code, double wall_s) const {
  // Also read for failed runs: an unstable run still reports steps and wall time. The folder
  // was emptied before launch, so the file is this run's own.
  auto res = read_run_results(case_dir(c));
  const bool ok = exit_code == 0 && !res.empty();
  std::vector<std::string> row;
  for (auto& col : columns) {
    if (col == "case_id") { row.push_back(c.id); continue; }
    if (col == "status") { row.push_back(ok ? "ok" : "failed"); continue; }
    if (col == "exit_code") { row.push_back(std::to_string(exit_code)); continue; }
    if (col == "case_wall_time_s") {
      char b[32];
      std::snprintf(b, sizeof b, "%.3f", wall_s);
      row.push_back(b);
      continue;
    }
    bool grid = false;
    for (std::size_t a = 0; a < study.grid.size(); ++a)
      if (study.grid[a].key == col) { row.push_back(grid_value_label(c.values[a])); grid = true; break; }
    if (grid) continue;
    auto it = res.find(col);
    row.push_back(it == res.end() ? "nan" : it->second);
  }
  return row;
}

namespace {
// The last "bed deposition:" progress line of a bed child's log ("" if none yet; the log holds
// a line every 10 s of the deposition, so reading it whole is cheap).
std::string last_bed_progress(const std::string& log) {
  std::string text;
  try {
    text = io::read_file(log);
  } catch (const std::exception&) {
    return "";
  }
  const std::size_t at = text.rfind("bed deposition:");
  if (at == std::string::npos) return "";
  return text.substr(at, text.find('\n', at) - at);
}

// A finished shared bed: one more row of OUT/beds/beds.csv.
void record_bed(const std::string& out, const BedGroup& g, int exit_code, double wall_s) {
  const std::string path = out + "/beds/beds.csv";
  CsvTable t = CsvTable::read(path);
  if (t.columns().empty()) t = CsvTable({"bed", "exit_code", "wall_time_s", "cases", "file"});
  std::string ids;
  for (const std::string& id : g.case_ids) ids += (ids.empty() ? "" : " ") + id;
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.3f", wall_s);
  t.text_row({g.name, std::to_string(exit_code), wall, ids, g.file});
  try {
    t.save(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jeterosion sweep: warning: cannot write %s: %s\n", path.c_str(), e.what());
  }
}
}  // namespace

bool Runner::run(const std::vector<const Case*>& cases,
                 const std::function<void(const Case&, std::vector<std::string>)>& done,
                 const std::function<void()>& poll, const BedPlan* beds) {
  // bed >= 0 with c == nullptr: the `bed` child depositing that shared bed
  struct Running { pid_t pid; const Case* c; int bed; std::chrono::steady_clock::time_point t0; bool resumed; };
  std::vector<Running> running;
  std::vector<const Case*> clean;  // resumes refused (checkpoint of another scene, damaged): rerun from scratch
  bool forwarded = false;
  const std::size_t jobs = std::size_t(std::max(1, opt.jobs));
  auto last_status = std::chrono::steady_clock::now();

  // The work list: each shared bed just before the first of its cases. An item starts when a
  // job is free and, for a case, its bed is ready (or failed): the earliest startable item
  // first, so a job waiting on a deposition takes the next bed or a case without one instead.
  enum BedState { kNotStarted, kDepositing, kReady, kFailed };
  const std::size_t n_beds = beds ? beds->groups.size() : 0;
  std::vector<BedState> bed_state(n_beds, kNotStarted);
  auto group_of = [&](const Case& c) {
    if (!beds) return -1;
    const auto it = beds->group_of.find(c.index);
    return it == beds->group_of.end() ? -1 : it->second;
  };
  struct Item { const Case* c; int bed; };
  std::vector<Item> items;
  {
    std::vector<char> listed(n_beds, 0);
    for (const Case* c : cases) {
      const int g = group_of(*c);
      if (g >= 0 && !listed[std::size_t(g)]) {
        listed[std::size_t(g)] = 1;
        items.push_back({nullptr, g});
      }
      items.push_back({c, g});
    }
  }
  std::vector<char> taken(items.size(), 0);
  std::size_t untaken = items.size();
  if (n_beds) {
    std::error_code ec;
    fs::create_directories(out + "/beds", ec);
  }

  auto start_case = [&](const Case& c, bool retry) {
    // A case killed mid-run (Ctrl-C, a node lost, a session's end) goes on from its last
    // checkpoint (`run --restart`, the same bits as a run never stopped: tests/app); a case
    // without one, or whose checkpoint `run` refuses, is redone from a clean folder.
    const std::string ck = case_dir(c) + "/checkpoints/latest.jeck";
    std::error_code ec;
    const bool resume = !retry && fs::is_regular_file(ck, ec);
    if (!resume) fs::remove_all(case_dir(c), ec);
    std::vector<std::string> args = {"run", study.base_scene, "--out", case_dir(c)};
    for (auto& o : case_overrides(study, c)) { args.push_back("--set"); args.push_back(o); }
    const int g = group_of(c);
    if (g >= 0 && bed_state[std::size_t(g)] == kReady) {  // last --set wins over the study's "grains.bed" = ""
      const BedGroup& b = beds->groups[std::size_t(g)];
      args.push_back("--set");
      args.push_back(b.set_key + (b.file.find('\'') == std::string::npos ? "='" + b.file + "'" : "=" + b.file));
    }
    args.insert(args.end(), {"--threads", std::to_string(opt.threads_per_case), "--quiet"});
    if (resume) args.insert(args.end(), {"--restart", ck});
    else args.push_back("--force");
    running.push_back({spawn(exe, args, env, out + "/logs/" + c.id + ".log", resume), &c, -1,
                       std::chrono::steady_clock::now(), resume});
  };
  auto start_bed = [&](int g) {  // no child when OUT/beds has it from an earlier sweep
    const BedGroup& b = beds->groups[std::size_t(g)];
    std::error_code ec;
    if (fs::is_regular_file(b.file, ec)) {
      bed_state[std::size_t(g)] = kReady;
      return;
    }
    std::vector<std::string> args = {"bed", study.base_scene, "--out", b.file + ".part", "--force"};
    for (auto& o : b.overrides) { args.push_back("--set"); args.push_back(o); }
    args.insert(args.end(), {"--threads", std::to_string(opt.threads_per_case)});
    bed_state[std::size_t(g)] = kDepositing;
    running.push_back({spawn(exe, args, env, out + "/logs/" + b.name + ".log", false), nullptr, g,
                       std::chrono::steady_clock::now(), false});
    if (!opt.quiet)
      std::printf("jeterosion sweep: depositing shared bed %s once for %zu case(s)\n", b.name.c_str(), b.case_ids.size());
  };

  while (((untaken > 0 || !clean.empty()) && !stop_requested()) || !running.empty()) {
    while (!stop_requested() && running.size() < jobs && (!clean.empty() || untaken > 0)) {
      if (!clean.empty()) {
        const Case* c = clean.back();
        clean.pop_back();
        start_case(*c, true);
        continue;
      }
      std::size_t i = 0;
      for (; i < items.size(); ++i) {
        if (taken[i]) continue;
        if (!items[i].c) break;  // a bed can always start
        const int g = items[i].bed;
        if (g < 0 || bed_state[std::size_t(g)] == kReady || bed_state[std::size_t(g)] == kFailed) break;
      }
      if (i == items.size()) break;  // every open case waits on a deposition that is running
      taken[i] = 1;
      --untaken;
      if (!items[i].c) start_bed(items[i].bed);
      else start_case(*items[i].c, false);
    }
    if (stop_requested() && !forwarded) {  // Ctrl-C reaches the children through the terminal; kill -INT does not
      for (auto& r : running) kill(r.pid, SIGINT);
      forwarded = true;
    }
    bool reaped = false;
    for (std::size_t i = 0; i < running.size();) {
      int st = 0;
      pid_t p = waitpid(running[i].pid, &st, WNOHANG);
      if (p == running[i].pid) {
        int code = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : 1;
        double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - running[i].t0).count();
        const Running r = running[i];
        running.erase(running.begin() + long(i));
        reaped = true;
        if (!r.c) {  // a shared bed
          const BedGroup& b = beds->groups[std::size_t(r.bed)];
          if (stop_requested() && code != 0) {  // interrupted: deposited again on restart
            bed_state[std::size_t(r.bed)] = kNotStarted;
            continue;
          }
          std::error_code ec;
          if (code == 0) {
            for (const char* ext : {"", ".surface.csv", ".elevation.csv"})
              fs::rename(b.file + ".part" + ext, b.file + ext, ec);
            if (!fs::is_regular_file(b.file, ec)) code = 1;
          }
          bed_state[std::size_t(r.bed)] = code == 0 ? kReady : kFailed;
          record_bed(out, b, code, wall);
          if (code == 0 && !opt.quiet)
            std::printf("jeterosion sweep: shared bed %s deposited in %.0f s -> %s\n", b.name.c_str(), wall, b.file.c_str());
          if (code != 0)
            std::fprintf(stderr, "jeterosion sweep: shared bed %s failed (exit %d, log %s/logs/%s.log): its %zu case(s) "
                         "deposit their own\n", b.name.c_str(), code, out.c_str(), b.name.c_str(), b.case_ids.size());
          continue;
        }
        const Case& c = *r.c;
        if (stop_requested() && code != 0) continue;  // interrupted: not a result; resumed on restart
        if (r.resumed && code == kBadInput) {  // the checkpoint was refused: the case starts again
          clean.push_back(&c);
          continue;
        }
        done(c, make_row(c, code, wall));
      } else {
        ++i;
      }
    }
    // where the running cases stand (multi-hour cases say nothing else until they end)
    const auto now = std::chrono::steady_clock::now();
    if (!opt.quiet && opt.progress_every > 0 && !running.empty() &&
        std::chrono::duration<double>(now - last_status).count() >= opt.progress_every) {
      last_status = now;
      for (const auto& r : running) {
        const double wall = std::chrono::duration<double>(now - r.t0).count();
        if (!r.c) {
          const BedGroup& b = beds->groups[std::size_t(r.bed)];
          const std::string line = last_bed_progress(out + "/logs/" + b.name + ".log");
          if (line.empty()) std::printf("  shared bed %s: starting, %.0f s wall\n", b.name.c_str(), wall);
          else std::printf("  shared bed %s: %s\n", b.name.c_str(), line.c_str());  // the line has its wall time
          continue;
        }
        const std::string line = progress_line(r.c->id, case_dir(*r.c), wall);
        if (!line.empty()) std::printf("  %s%s\n", line.c_str(), r.resumed ? " (resumed from its checkpoint)" : "");
      }
      std::fflush(stdout);
    }
    if (poll) poll();
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return !stop_requested();
}

}  // namespace je::app
