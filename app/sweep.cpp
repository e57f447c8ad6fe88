// Parametric studies: study file -> cases -> child processes -> results.csv -> summary + plots.
// [SECTION] Study file  [SECTION] Cases  [SECTION] Files  [SECTION] Child processes
// [SECTION] Scheduler  [SECTION] Output folder  [SECTION] MPI  [SECTION] sweep_main  [SECTION] CLI
#include "app/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <CLI/CLI.hpp>

#include "app/study_plots.hpp"
#include "sim/core/core.hpp"
#include "sim/scene/parse.hpp"

#ifdef JE_HAVE_MPI
#include <mpi.h>
#endif

extern char** environ;

namespace je::app {
namespace fs = std::filesystem;

// Result keys of the run contract (results.tsv) that always get a column, so that the column
// set of results.csv does not depend on which cases happened to finish first.
const std::vector<std::string> kResultKeys = {
    "onset.moved", "onset.time_s",      "onset.x_m", "onset.x_over_H", "onset.inlet_velocity_m_per_s",
    "onset.grain_id", "free_jet.exponent", "steps",     "wall_time_s"};

namespace {

// ---------------------------------------------------------------------------------------
// [SECTION] Study file
// ---------------------------------------------------------------------------------------
struct StudyCtx {
  std::string file;
  std::string where(const toml::node* n) const {
    if (n && n->source().begin.line > 0) return file + ":" + std::to_string(n->source().begin.line);
    return file;
  }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    throw InputError(where(n), key, msg);
  }
};

// TOML text of a value, as `--set key=TEXT` expects it (the scene parser reads it as TOML).
// Floats keep a '.' or exponent so that 2.0 stays a float; shortest round-trip digits.
std::string toml_text(const toml::node& n) {
  if (auto* f = n.as_floating_point()) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, f->get());
    std::string s(buf, r.ptr);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // n: inf / nan
    return s;
  }
  if (auto* i = n.as_integer()) return std::to_string(i->get());
  if (auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  std::ostringstream os;
  if (auto* s = n.as_string()) os << *s;        // quoted and escaped by toml++
  else if (auto* a = n.as_array()) os << *a;    // inline array, e.g. [ 0.1, 0.2 ]
  else throw std::logic_error("toml_text: unsupported node");
  return os.str();
}

bool valid_key(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find('.') == std::string::npos) return false;
  if (k.find("..") != std::string::npos) return false;
  return std::all_of(k.begin(), k.end(), [](char c) { return std::isalnum((unsigned char)c) || c == '_' || c == '.'; });
}

// Flattens [grid] / [set]: quoted dotted keys ("grains.mean_diameter" = ...) and nested tables
// (grains.mean_diameter = ... written without quotes) both give "grains.mean_diameter".
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table()) flatten(*sub, key, out);
    else out.emplace_back(key, &v);
  }
}

int line_of(const toml::node* n) { return n ? int(n->source().begin.line) : 0; }

std::vector<std::pair<std::string, const toml::node*>> flat_section(const toml::table& root, const char* name,
                                                                    const StudyCtx& c) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  auto* n = root.get(name);
  if (!n) return out;
  if (!n->is_table()) c.fail(n, name, std::string("'") + name + "' must be a table [" + name + "]");
  flatten(*n->as_table(), "", out);
  // File order, not toml++'s alphabetical order: the user decides which key varies slowest.
  std::stable_sort(out.begin(), out.end(),
                   [](auto& a, auto& b) { return line_of(a.second) < line_of(b.second); });
  for (auto& [k, v] : out)
    if (!valid_key(k))
      c.fail(v, k, "'" + k + "' is not a scene key: write \"section.key\" (e.g. \"fluid.viscosity\")");
  return out;
}

// Maps a scene-parser error raised by an override back to the study line that made it.
[[noreturn]] void rethrow_scene_error(const InputError& e, const Study& s, const Case* c,
                                      const std::map<std::string, int>& lines, int base_line) {
  std::string where = e.where, key = e.key;
  const std::string case_note = c ? " (case " + c->id + ")" : "";
  if (where.rfind("--set ", 0) == 0) {
    std::string path = where.substr(6, where.find('=') - 6);
    auto it = lines.find(path);
    throw InputError(s.file + ":" + std::to_string(it != lines.end() ? it->second : 0), key.empty() ? path : key,
                     std::string(e.what()) + case_note);
  }
  if (where == s.base_scene || where.empty())  // the base file itself could not be opened
    throw InputError(s.file + ":" + std::to_string(base_line), "study.base", std::string(e.what()));
  throw InputError(where, key, std::string("base scene: ") + e.what() + case_note);
}

}  // namespace

Study parse_study_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                       bool check_scene) {
  StudyCtx c{file_name};
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    throw InputError(file_name + ":" + std::to_string(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  const std::vector<std::string> sections = {"study", "grid", "set"};
  for (auto&& [k, v] : root) {
    std::string ks(k.str());
    if (std::find(sections.begin(), sections.end(), ks) == sections.end()) {
      std::string near = scene::nearest_key(ks, sections);
      c.fail(&v, ks, "unknown section '" + ks + "'" +
                         (near.empty() ? "; a study has [study], [grid] and [set]" : "; did you mean '" + near + "'?"));
    }
  }
  Study s;
  s.file = file_name;
  auto* st_node = root.get("study");
  if (!st_node || !st_node->is_table())
    c.fail(st_node, "study", "missing [study] table (name, base, metric, group_by)");
  const toml::table& st = *st_node->as_table();
  const std::vector<std::string> keys = {"name", "base", "metric", "group_by", "description"};
  for (auto&& [k, v] : st) {
    std::string ks(k.str());
    if (std::find(keys.begin(), keys.end(), ks) == keys.end()) {
      std::string near = scene::nearest_key(ks, keys);
      c.fail(&v, "study." + ks, "unknown key 'study." + ks + "'" +
                                    (near.empty() ? "; valid keys: name, base, metric, group_by, description"
                                                  : "; did you mean 'study." + near + "'?"));
    }
  }
  auto str = [&](const char* k) {
    auto* n = st.get(k);
    if (!n) c.fail(st_node, std::string("study.") + k, std::string("missing required value 'study.") + k + "'");
    if (!n->is_string()) c.fail(n, std::string("study.") + k, std::string("'study.") + k + "' must be a string");
    return n->value<std::string>().value();
  };
  s.name = str("name");
  if (s.name.empty() || s.name.find_first_of("/\\ \t") != std::string::npos)
    c.fail(st.get("name"), "study.name", "'study.name' must be a non-empty word without spaces or slashes (it names the output folder)");
  const std::string base = str("base");
  const int base_line = line_of(st.get("base"));
  fs::path bp(base);
  s.base_scene = (bp.is_absolute() ? bp : fs::absolute(fs::path(base_dir) / bp)).lexically_normal().string();
  s.metric = str("metric");
  if (s.metric.empty() || s.metric.find_first_of(" \t,") != std::string::npos)
    c.fail(st.get("metric"), "study.metric", "'study.metric' must be a result key such as \"onset.inlet_velocity_m_per_s\"");

  std::map<std::string, int> lines;  // key -> study line, for error messages
  for (auto& [k, v] : flat_section(root, "grid", c)) {
    GridAxis ax{k, {}, line_of(v)};
    auto* a = v->as_array();
    if (!a || a->empty())
      c.fail(v, k, "grid entry '" + k + "' must be a non-empty list of values, e.g. \"" + k + "\" = [1, 2]");
    std::set<std::string> seen;
    for (auto& e : *a) {
      if (e.is_table() || e.is_date_time() || e.is_date() || e.is_time())
        c.fail(&e, k, "grid values of '" + k + "' must be numbers, strings, booleans or lists");
      std::string t = toml_text(e);
      if (!seen.insert(t).second) c.fail(&e, k, "grid value " + t + " appears twice in '" + k + "'");
      ax.values.push_back(t);
    }
    lines[k] = ax.line;
    s.grid.push_back(std::move(ax));
  }
  if (s.grid.empty()) c.fail(root.get("grid"), "grid", "missing or empty [grid]: a study varies at least one key, e.g. \"scene.seed\" = [1, 2, 3]");
  for (auto& [k, v] : flat_section(root, "set", c)) {
    if (lines.count(k)) c.fail(v, k, "'" + k + "' is both in [set] and in [grid]; keep one");
    if (v->is_date_time() || v->is_date() || v->is_time()) c.fail(v, k, "unsupported value type for '" + k + "'");
    s.fixed_set.push_back(k + "=" + toml_text(*v));
    lines[k] = line_of(v);
  }
  if (auto* g = st.get("group_by")) {
    auto* a = g->as_array();
    if (!a) c.fail(g, "study.group_by", "'study.group_by' must be a list of grid keys, e.g. [\"grains.mean_diameter\"]");
    for (auto& e : *a) {
      if (!e.is_string()) c.fail(&e, "study.group_by", "'study.group_by' entries must be strings (grid keys)");
      std::string k = e.value<std::string>().value();
      bool in_grid = std::any_of(s.grid.begin(), s.grid.end(), [&](auto& ax) { return ax.key == k; });
      if (!in_grid) {
        std::vector<std::string> gk;
        for (auto& ax : s.grid) gk.push_back(ax.key);
        std::string near = scene::nearest_key(k, gk);
        c.fail(&e, "study.group_by", "group_by key '" + k + "' is not a [grid] key" +
                                         (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      if (std::find(s.group_by.begin(), s.group_by.end(), k) != s.group_by.end())
        c.fail(&e, "study.group_by", "'" + k + "' appears twice in 'study.group_by'");
      s.group_by.push_back(k);
    }
  } else {
    for (auto& ax : s.grid)
      if (ax.key != "scene.seed") s.group_by.push_back(ax.key);
  }

  if (check_scene) {
    // Every case through the scene parser: bad values (negative viscosity, a typo in a key)
    // are reported now, with the study line, instead of as exit code 2 of case 17 later.
    try {
      scene::load_scene(s.base_scene, s.fixed_set);
    } catch (const InputError& e) {
      rethrow_scene_error(e, s, nullptr, lines, base_line);
    }
    for (auto& cs : expand_cases(s)) {
      try {
        scene::load_scene(s.base_scene, case_overrides(s, cs));
      } catch (const InputError& e) {
        rethrow_scene_error(e, s, &cs, lines, base_line);
      }
    }
  }
  return s;
}

Study load_study(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open study file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  fs::path dir = fs::path(path).parent_path();
  return parse_study_text(ss.str(), path, dir.empty() ? "." : dir.string(), true);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Cases
// ---------------------------------------------------------------------------------------
std::string grid_value_label(const std::string& t) {
  if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front()) return t.substr(1, t.size() - 2);
  return t;
}

namespace {
std::string sanitise(const std::string& s) {
  std::string o;
  for (char ch : s) {
    bool ok = std::isalnum((unsigned char)ch) || ch == '.' || ch == '-' || ch == '+' || ch == '=' || ch == '_';
    o += ok ? ch : '-';
  }
  return o;
}
}  // namespace

std::vector<Case> expand_cases(const Study& s) {
  std::size_t n = 1;
  for (auto& ax : s.grid) n *= ax.values.size();
  const int width = std::max<int>(3, int(std::to_string(n ? n - 1 : 0).size()));
  std::vector<Case> out;
  out.reserve(n);
  std::vector<std::size_t> idx(s.grid.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    // Mixed-radix counter, last axis fastest: nested loops in file order.
    std::size_t r = k;
    for (std::size_t a = s.grid.size(); a-- > 0;) {
      idx[a] = r % s.grid[a].values.size();
      r /= s.grid[a].values.size();
    }
    Case c;
    c.index = int(k);
    std::string num = std::to_string(k);
    c.id = "c" + std::string(std::size_t(width) - std::min<std::size_t>(width, num.size()), '0') + num;
    for (std::size_t a = 0; a < s.grid.size(); ++a) {
      c.values.push_back(s.grid[a].values[idx[a]]);
      c.id += "_" + sanitise(s.grid[a].key + "=" + grid_value_label(c.values.back()));
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> case_overrides(const Study& s, const Case& c) {
  std::vector<std::string> o = s.fixed_set;
  for (std::size_t a = 0; a < s.grid.size(); ++a) o.push_back(s.grid[a].key + "=" + c.values[a]);
  return o;
}

bool case_is_final(const std::string& status, int exit_code) {
  return status == "ok" || (status == "failed" && (exit_code == 2 || exit_code == 3));
}

// ---------------------------------------------------------------------------------------
// [SECTION] Files
// ---------------------------------------------------------------------------------------
std::vector<std::string> result_columns(const Study& s) {
  std::vector<std::string> cols = {"case_id"};
  for (auto& ax : s.grid) cols.push_back(ax.key);
  cols.push_back("status");
  cols.push_back("exit_code");
  for (auto& k : kResultKeys) cols.push_back(k);
  if (std::find(kResultKeys.begin(), kResultKeys.end(), s.metric) == kResultKeys.end()) cols.push_back(s.metric);
  cols.push_back("case_wall_time_s");  // measured by the driver (also for failed cases)
  return cols;
}

namespace {
std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}
}  // namespace

std::map<std::string, std::string> read_results_tsv(const std::string& path) {
  std::map<std::string, std::string> m;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    auto tab = line.find('\t');
    if (tab == std::string::npos) tab = line.find_first_of(" =");  // tolerate "key value" / key=value
    if (tab == std::string::npos) continue;
    std::string k = trim(line.substr(0, tab)), v = trim(line.substr(tab + 1));
    if (k.empty() || k == "key") continue;  // optional header line
    if (v.empty()) v = "nan";
    m[k] = v;
  }
  return m;
}

int CsvTable::column(const std::string& name) const {
  auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : int(it - header.begin());
}

namespace {
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char ch = line[i];
    if (q) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') { cur += '"'; ++i; }
      else if (ch == '"') q = false;
      else cur += ch;
    } else if (ch == '"') q = true;
    else if (ch == ',') { out.push_back(cur); cur.clear(); }
    else if (ch != '\r') cur += ch;
  }
  out.push_back(cur);
  return out;
}
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}
}  // namespace

CsvTable read_csv(const std::string& path) {
  CsvTable t;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return t;
  t.header = split_csv_line(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto r = split_csv_line(line);
    r.resize(t.header.size());  // a short (torn) line cannot occur after tmp+rename; tolerate anyway
    t.rows.push_back(std::move(r));
  }
  return t;
}

void write_csv_atomic(const std::string& path, const CsvTable& t) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error("cannot write '" + tmp + "'");
    auto line = [&](const std::vector<std::string>& r) {
      for (std::size_t i = 0; i < r.size(); ++i) o << (i ? "," : "") << csv_cell(r[i]);
      o << '\n';
    };
    line(t.header);
    for (auto& r : t.rows) line(r);
    o.flush();
    if (!o) throw std::runtime_error("write failed: '" + tmp + "'");
  }
  fs::rename(tmp, path);  // atomic on POSIX: readers see the old or the new file, never half
}

namespace {

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    o << text;
  }
  fs::rename(tmp, path);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Child processes
// ---------------------------------------------------------------------------------------
volatile sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

struct SignalGuard {  // SIGINT/SIGTERM set g_stop for the sweep's lifetime, then restored
  struct sigaction old_int {}, old_term {};
  SignalGuard() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

}  // namespace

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
            const std::string& log_path) {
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
    int lg = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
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

namespace {

// ---------------------------------------------------------------------------------------
// [SECTION] Scheduler
// ---------------------------------------------------------------------------------------
struct Runner {
  const Study& study;
  const SweepOptions& opt;
  std::string out, exe;
  std::vector<std::string> env;
  std::vector<std::string> columns;

  std::string case_dir(const Case& c) const { return out + "/cases/" + c.id; }

  // One finished case -> its results.csv row (columns order).
  std::vector<std::string> make_row(const Case& c, int exit_code, double wall_s) const {
    // Also read for failed runs: an unstable run still reports steps and wall time. The folder
    // was emptied before launch, so the file is this run's own.
    auto res = read_results_tsv(case_dir(c) + "/results.tsv");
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

  // Runs `cases` with at most opt.jobs children at once; `done(case, row)` on each finish;
  // `poll()` between checks (MPI message pump on rank 0). Returns false if interrupted.
  bool run(const std::vector<const Case*>& cases, const std::function<void(const Case&, std::vector<std::string>)>& done,
           const std::function<void()>& poll) {
    struct Running { pid_t pid; const Case* c; std::chrono::steady_clock::time_point t0; };
    std::vector<Running> running;
    std::size_t next = 0;
    bool forwarded = false;
    const std::size_t jobs = std::size_t(std::max(1, opt.jobs));
    while ((next < cases.size() && !g_stop) || !running.empty()) {
      while (!g_stop && running.size() < jobs && next < cases.size()) {
        const Case& c = *cases[next++];
        std::error_code ec;
        fs::remove_all(case_dir(c), ec);  // a case killed mid-run is redone from a clean folder
        std::vector<std::string> args = {"run", study.base_scene, "--out", case_dir(c)};
        for (auto& o : case_overrides(study, c)) { args.push_back("--set"); args.push_back(o); }
        args.insert(args.end(), {"--threads", std::to_string(opt.threads_per_case), "--force", "--quiet"});
        running.push_back({spawn(exe, args, env, out + "/logs/" + c.id + ".log"), &c, std::chrono::steady_clock::now()});
      }
      if (g_stop && !forwarded) {  // Ctrl-C reaches the children through the terminal; kill -INT does not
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
          const Case& c = *running[i].c;
          running.erase(running.begin() + long(i));
          reaped = true;
          if (g_stop && code != 0) continue;  // interrupted: not a result; redone on restart
          done(c, make_row(c, code, wall));
        } else {
          ++i;
        }
      }
      if (poll) poll();
      if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return !g_stop;
  }
};

// Rank 0's results: rows by case index, rewritten to results.csv after each change.
struct ResultStore {
  std::string path;
  std::vector<std::string> columns;
  std::map<int, std::vector<std::string>> rows;
  int total = 0, finished_now = 0, to_run = 0;
  std::string metric;
  bool quiet = false;

  CsvTable table() const {
    CsvTable t{columns, {}};
    for (auto& [i, r] : rows) t.rows.push_back(r);
    return t;
  }
  void save() const { write_csv_atomic(path, table()); }
  void add(int index, std::vector<std::string> row) {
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
};

std::string join_cells(int index, const std::vector<std::string>& row) {
  std::string s = std::to_string(index);
  for (auto& c : row) s += '\x1f' + c;
  return s;
}
std::pair<int, std::vector<std::string>> split_cells(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : s) {
    if (ch == '\x1f') { parts.push_back(cur); cur.clear(); }
    else cur += ch;
  }
  parts.push_back(cur);
  int index = std::atoi(parts[0].c_str());
  parts.erase(parts.begin());
  return {index, parts};
}

// ---------------------------------------------------------------------------------------
// [SECTION] Output folder (rank 0)
// ---------------------------------------------------------------------------------------
struct Prepared {
  int lock_fd = -1;  // flock on OUT/.sweep.lock: held (and closed) for the sweep's lifetime
  Prepared() = default;
  Prepared(const Prepared&) = delete;
  Prepared& operator=(const Prepared&) = delete;
  Prepared(Prepared&& o) noexcept : lock_fd(o.lock_fd), pending(std::move(o.pending)) { o.lock_fd = -1; }
  Prepared& operator=(Prepared&& o) noexcept {
    std::swap(lock_fd, o.lock_fd);
    std::swap(pending, o.pending);
    return *this;
  }
  ~Prepared() {
    if (lock_fd >= 0) close(lock_fd);
  }
  std::vector<int> pending;  // case indices to run, in case order
};

// Lock, optional wipe, keep final rows of an earlier run. Throws InputError if in use.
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

  std::ifstream sin(s.file, std::ios::binary);
  std::stringstream text;
  text << sin.rdbuf();
  std::ifstream old(out + "/study.toml", std::ios::binary);
  if (old) {
    std::stringstream o;
    o << old.rdbuf();
    if (o.str() != text.str())
      std::fprintf(stderr, "jeterosion sweep: warning: %s differs from the study that wrote %s/results.csv; "
                   "finished cases with the same id are kept (use --force to run all again)\n", s.file.c_str(), out.c_str());
  }
  write_text_atomic(out + "/study.toml", text.str());

  std::map<std::string, int> index_of;
  for (auto& c : cases) index_of[c.id] = c.index;
  CsvTable old_rows = read_csv(out + "/results.csv");
  const int ci = old_rows.column("case_id"), si = old_rows.column("status"), ei = old_rows.column("exit_code");
  int kept = 0, dropped = 0;
  if (ci >= 0 && si >= 0 && ei >= 0) {
    for (auto& r : old_rows.rows) {
      auto it = index_of.find(r[std::size_t(ci)]);
      if (it == index_of.end() || !case_is_final(r[std::size_t(si)], std::atoi(r[std::size_t(ei)].c_str()))) {
        ++dropped;
        continue;
      }
      std::vector<std::string> row;  // re-mapped by column name: a column added since reads nan
      for (auto& col : store.columns) {
        int j = old_rows.column(col);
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
    std::printf("jeterosion sweep: resuming: %d case(s) already finished, %zu to run%s\n", kept, p.pending.size(),
                dropped ? " (unfinished or failed ones are redone)" : "");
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

// ---------------------------------------------------------------------------------------
// [SECTION] MPI
// ---------------------------------------------------------------------------------------
struct Mpi {
  bool on = false;
  int rank = 0, size = 1;
#ifdef JE_HAVE_MPI
  Mpi() {
    // Launcher variables, checked before MPI_Init, so a plain run never needs mpirun.
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited) MPI_Init(nullptr, nullptr);
    on = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~Mpi() {
    if (on) MPI_Finalize();
  }
  int max_all(int v) const {
    int r = v;
    if (on) MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return r;
  }
  void bcast(std::vector<int>& v) const {
    if (!on) return;
    int n = int(v.size());
    MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    v.resize(std::size_t(n));
    if (n) MPI_Bcast(v.data(), n, MPI_INT, 0, MPI_COMM_WORLD);
  }
#else
  int max_all(int v) const { return v; }
  void bcast(std::vector<int>&) const {}
#endif
};

constexpr int kTagRow = 1, kTagDone = 2;

}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] sweep_main
// ---------------------------------------------------------------------------------------
int sweep_main(const SweepOptions& opt) {
  Mpi mpi;
  const bool root = mpi.rank == 0;

  Study study;
  std::vector<Case> cases;
  int bad = 0;
  try {
    if (opt.jobs < 1) throw InputError("--jobs", "--jobs", "--jobs must be >= 1");
    if (opt.threads_per_case < 1) throw InputError("--threads", "--threads", "--threads must be >= 1");
    study = load_study(opt.study_file);
    cases = expand_cases(study);
  } catch (const InputError& e) {
    if (root || !mpi.on) std::fprintf(stderr, "%s: %s: %s\n", e.where.c_str(), e.key.empty() ? "-" : e.key.c_str(), e.what());
    else std::fprintf(stderr, "[rank %d] %s: %s: %s\n", mpi.rank, e.where.c_str(), e.key.c_str(), e.what());
    bad = 1;
  }
  if (mpi.max_all(bad)) return 2;

  const std::string out = opt.out_dir.empty() ? "out/" + study.name : opt.out_dir;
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
  store.to_run = int(pending.size());
  if (root && !opt.quiet)
    std::printf("jeterosion sweep: study '%s': %zu case(s), %zu to run, %d job(s)%s, %d thread(s) per case\n",
                study.name.c_str(), cases.size(), pending.size(), opt.jobs,
                mpi.on ? (" on each of " + std::to_string(mpi.size) + " MPI ranks").c_str() : "", opt.threads_per_case);

  // Round-robin over ranks: the same pending list on every rank, no dispatcher round trips.
  std::vector<const Case*> mine;
  for (std::size_t k = 0; k < pending.size(); ++k)
    if (int(k % std::size_t(mpi.size)) == mpi.rank) mine.push_back(&cases[std::size_t(pending[k])]);

  bool complete = true;
  try {
    if (root) {
      int workers_left = mpi.on ? mpi.size - 1 : 0;
      std::function<void()> pump = [&] {
#ifdef JE_HAVE_MPI
        while (mpi.on && workers_left > 0) {
          int flag = 0;
          MPI_Status st;
          MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
          if (!flag) break;
          int n = 0;
          MPI_Get_count(&st, MPI_CHAR, &n);
          std::string buf(std::size_t(n), '\0');
          MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          if (st.MPI_TAG == kTagDone) {
            --workers_left;
            if (buf == "interrupted") complete = false;
          } else {
            auto [i, row] = split_cells(buf);
            store.add(i, std::move(row));
          }
        }
#endif
      };
      complete = runner.run(mine, [&](const Case& c, std::vector<std::string> row) { store.add(c.index, std::move(row)); },
                            pump) && complete;
      while (workers_left > 0) {
        pump();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    } else {
#ifdef JE_HAVE_MPI
      bool ok = runner.run(mine, [&](const Case& c, std::vector<std::string> row) {
        std::string b = join_cells(c.index, row);
        MPI_Send(b.data(), int(b.size()), MPI_CHAR, 0, kTagRow, MPI_COMM_WORLD);
      }, nullptr);
      std::string d = ok ? "done" : "interrupted";
      MPI_Send(d.data(), int(d.size()), MPI_CHAR, 0, kTagDone, MPI_COMM_WORLD);
#endif
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jeterosion sweep: internal error: %s\n", e.what());
    return 1;
  }

  if (!complete || g_stop) {
    std::fprintf(stderr, "jeterosion sweep: interrupted: %zu of %zu case(s) finished; run the same command again to resume\n",
                 store.rows.size(), cases.size());
    return 130;
  }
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

// ---------------------------------------------------------------------------------------
// [SECTION] CLI
// ---------------------------------------------------------------------------------------
CLI::App* add_sweep_command(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "Run a parametric study (grid of --set overrides over a base scene)");
  cmd->add_option("study", opt->study_file, "Study file (TOML: [study], [grid], [set])")->required();
  cmd->add_option("--out", opt->out_dir, "Output folder (default out/<study name>)");
  cmd->add_option("--jobs,-j", opt->jobs, "Cases run at once (per MPI rank under mpirun)")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", opt->threads_per_case, "OpenMP threads per case")->check(CLI::PositiveNumber);
  cmd->add_flag("--force", opt->force, "Discard earlier results in the output folder and run every case again");
  cmd->add_option("--exe", opt->exe, "jeterosion binary that runs the cases (default: this one)");
  cmd->add_flag("--quiet", opt->quiet, "No per-case progress lines");
  cmd->callback([opt, exit_code] {
    int rc = sweep_main(*opt);
    if (exit_code) *exit_code = rc;
  });
  return cmd;
}

}  // namespace je::app
