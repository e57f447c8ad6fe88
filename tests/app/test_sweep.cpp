// Study driver (jeterosion sweep): parsing, case expansion, results files, restart, MPI.
// Most tests drive sweep_main against a stand-in case binary (a shell script honouring the run
// contract: summary.json, exit codes) so that they test the driver alone, fast and
// deterministically; one test runs the real `jeterosion run` on a tiny dry-grain scene.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "app/study_plots.hpp"
#include "app/sweep.hpp"
#include "sim/core/core.hpp"
#include "sim/io/json.hpp"

namespace fs = std::filesystem;
using namespace je::app;

namespace {

const std::string kStudies = std::string(JE_SOURCE_DIR) + "/assets/studies";

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("je_sweep_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream o(p, std::ios::binary);
  o << text;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Stand-in for `jeterosion run`: metric = restitution + 0.01 * seed, x/H = 0.1 * seed,
// exit 3 (instability) for restitution 0.9; appends its case folder to OUT/runs.log so a test
// can count how often each case ran. JE_FAKE_SLEEP sets its duration.
fs::path fake_runner(const fs::path& dir) {
  fs::path p = dir / "fake_run.sh";
  write(p, R"SH(#!/bin/sh
out=""; sets=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift;;
    --set) sets="$sets $2"; shift;;
  esac
  shift
done
echo "$out" >> "$(dirname "$(dirname "$out")")/runs.log"
r=$(echo "$sets" | tr ' ' '\n' | sed -n 's/^grains.restitution=//p')
s=$(echo "$sets" | tr ' ' '\n' | sed -n 's/^scene.seed=//p')
sleep "${JE_FAKE_SLEEP:-0.05}"
mkdir -p "$out"
if [ "$r" = "0.9" ]; then
  printf '{"status": "unstable", "exit_code": 3, "timing": {"steps": 7.0}, "scalars": {}}\n' > "$out/summary.json"; exit 3
fi
awk -v r="$r" -v s="$s" -v t="$OMP_NUM_THREADS" 'BEGIN {
  printf "{\"status\": \"done\", \"exit_code\": 0, \"timing\": {\"wall_s\": 0.05, \"steps\": 100.0, \"threads\": %s},\n", t
  printf " \"scalars\": {\"onset.moved\": 1.0, \"onset.inlet_velocity_m_per_s\": %.6g, \"onset.x_over_H\": %.6g}}\n", r + 0.01 * s, 0.1 * s }' > "$out/summary.json"
)SH");
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

std::string tiny_study(const std::string& restitutions, const std::string& seeds) {
  return "[study]\nname = \"t\"\nbase = \"" + kStudies + "/tiny_scene.toml\"\n"
         "metric = \"onset.inlet_velocity_m_per_s\"\n\n[grid]\n\"grains.restitution\" = [" + restitutions +
         "]\n\"scene.seed\" = [" + seeds + "]\n\n[set]\n\"grains.friction\" = 0.4\n";
}

std::map<std::string, std::vector<std::string>> rows_by_id(const CsvTable& t) {
  std::map<std::string, std::vector<std::string>> m;
  for (auto& r : t.cells()) m[r[0]] = r;
  return m;
}

std::string cell(const CsvTable& t, const std::vector<std::string>& r, const std::string& col) {
  int c = t.index(col);
  return c >= 0 ? r[std::size_t(c)] : "<missing column>";
}

bool binary_supports(const std::string& sub) {
  std::string cmd = std::string(JE_BINARY) + " " + sub + " --help > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace

TEST_CASE("study file expands to the Cartesian product in file order with stable ids", "[unit]") {
  const std::string text =
      "[study]\nname = \"s\"\nbase = \"../scenes/x.toml\"\nmetric = \"onset.inlet_velocity_m_per_s\"\n"
      "[grid]\n\"grains.mean_diameter\" = [1e-3, 2e-3]\n\"fluid.viscosity\" = [4e-5, 5e-5]\n"
      "\"scene.seed\" = [1, 2, 3]\nfluid.collision = [\"bgk\", \"mrt\"]\n"
      "[set]\n\"domain.dx\" = 2.0\n\"inlet.velocity\" = 0.6\n";
  Study s = parse_study_text(text, "s.toml", "/base/studies", false);
  REQUIRE(s.grid.size() == 4);
  CHECK(s.grid[0].key == "grains.mean_diameter");  // file order, not alphabetical
  CHECK(s.grid[3].key == "fluid.collision");        // unquoted dotted key = nested table, flattened
  CHECK(s.grid[2].line == 8);
  CHECK(s.base_scene == "/base/scenes/x.toml");
  // default group_by: every grid key except the seed
  CHECK(s.group_by == std::vector<std::string>{"grains.mean_diameter", "fluid.viscosity", "fluid.collision"});
  CHECK(s.fixed_set == std::vector<std::string>{"domain.dx=2.0", "inlet.velocity=0.6"});  // 2.0 stays a float

  auto cases = expand_cases(s);
  REQUIRE(cases.size() == 2u * 2u * 3u * 2u);
  CHECK(cases[0].id == "c000_grains.mean_diameter=0.001_fluid.viscosity=4e-05_scene.seed=1_fluid.collision=bgk");
  CHECK(cases[1].id == "c001_grains.mean_diameter=0.001_fluid.viscosity=4e-05_scene.seed=1_fluid.collision=mrt");
  CHECK(cases[23].id == "c023_grains.mean_diameter=0.002_fluid.viscosity=5e-05_scene.seed=3_fluid.collision=mrt");
  auto ov = case_overrides(s, cases[5]);
  CHECK(ov == std::vector<std::string>{"domain.dx=2.0", "inlet.velocity=0.6", "grains.mean_diameter=0.001",
                                       "fluid.viscosity=4e-05", "scene.seed=3", "fluid.collision='mrt'"});
  // ids are unique and a second expansion is identical (restart relies on it)
  auto again = expand_cases(s);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CHECK(again[i].id == cases[i].id);
    ids.insert(cases[i].id);
  }
  CHECK(ids.size() == cases.size());
  auto cols = result_columns(s);
  CHECK(cols.front() == "case_id");
  CHECK(std::count(cols.begin(), cols.end(), "onset.inlet_velocity_m_per_s") == 1);  // metric not doubled
}

TEST_CASE("bad study input names file, line and key", "[unit]") {
  struct Bad { std::string text, where, key, words; };
  const std::string head = "[study]\nname = \"s\"\nbase = \"x.toml\"\nmetric = \"m.x\"\n";
  std::vector<Bad> bad = {
      {head + "[grid]\n\"scene.seed\" = []\n", "b.toml:6", "scene.seed", "non-empty list"},
      {head + "[grid]\n\"scene.seed\" = [1, 1]\n", "b.toml:6", "scene.seed", "appears twice"},
      {head + "[grid]\nseed = [1, 2]\n", "b.toml:6", "seed", "section.key"},
      {head + "[grid]\n\"scene.seed\" = 3\n", "b.toml:6", "scene.seed", "list"},
      {head + "[grdi]\n\"scene.seed\" = [1]\n", "b.toml:5", "grdi", "did you mean 'grid'"},
      {head + "group_by = [\"fluid.viscosty\"]\n[grid]\n\"fluid.viscosity\" = [1e-5]\n", "b.toml:5", "study.group_by",
       "did you mean 'fluid.viscosity'"},
      {"[study]\nname = \"s\"\nmetric = \"m.x\"\n[grid]\n\"scene.seed\" = [1]\n", "b.toml:1", "study.base", "missing"},
      {head + "[grid]\n\"scene.seed\" = [1]\n[set]\n\"scene.seed\" = 2\n", "b.toml:8", "scene.seed", "both"},
      {head + "[grid]\n", "b.toml:5", "grid", "empty"},
      {"[study\nname = 1\n", "b.toml:1", "", "syntax"},
  };
  for (auto& b : bad) {
    INFO(b.text);
    try {
      parse_study_text(b.text, "b.toml", ".", false);
      FAIL("no error");
    } catch (const je::InputError& e) {
      CHECK(e.where == b.where);
      CHECK(e.key == b.key);
      CHECK_THAT(e.what(), Catch::Contains(b.words));
    }
  }
}

TEST_CASE("sweep --only selects cases by grid values, and bad entries name the key", "[unit]") {
  const Study s = parse_study_text(tiny_study("0.3, 0.6", "1, 2, 3") + "", "t.toml", ".", false);
  const auto cases = expand_cases(s);  // restitution slowest: c000-c002 at 0.3, c003-c005 at 0.6
  REQUIRE(cases.size() == 6);
  auto picked = [&](const std::vector<std::string>& only) {
    const auto keep = select_cases(s, cases, only);
    REQUIRE(keep.size() == cases.size());
    std::string ids;
    for (std::size_t k = 0; k < keep.size(); ++k)
      if (keep[k]) ids += std::to_string(k);
    return ids;
  };
  CHECK(picked({}) == "012345");
  CHECK(picked({"scene.seed=1,3"}) == "0235");
  CHECK(picked({"grains.restitution=0.60"}) == "345");        // compared as numbers
  CHECK(picked({"grains.restitution=6e-1", "scene.seed=2"}) == "4");  // every entry must hold
  CHECK(picked({"scene.seed= 2 , 3"}) == "1245");              // blanks around values ignored
  struct Bad { std::string entry, key, words; };
  for (const Bad& b : std::vector<Bad>{{"scene.sed=1", "scene.sed", "not a grid key"},
                                       {"grains.friction=0.4", "grains.friction", "its grid keys: grains.restitution, scene.seed"},
                                       {"scene.seed=4", "scene.seed", "its values: 1, 2, 3"},
                                       {"scene.seed=1,", "scene.seed", "empty value"},
                                       {"scene.seed", "scene.seed", "KEY=V1,V2"},
                                       {"=1", "=1", "KEY=V1,V2"}}) {
    INFO(b.entry);
    try {
      select_cases(s, cases, {b.entry});
      FAIL("no error");
    } catch (const je::InputError& e) {
      CHECK(e.where == "--only");
      CHECK(e.key == b.key);
      CHECK_THAT(e.what(), Catch::Contains(b.words));
    }
  }
}

TEST_CASE("sweep --only runs the selected cases, and a later sweep without it runs the rest", "[integration]") {
  fs::path d = fresh_dir("only");
  write(d / "study.toml", tiny_study("0.3, 0.6", "1, 2"));
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = (d / "out").string();
  o.jobs = 2;
  o.exe = fake_runner(d).string();
  o.quiet = true;
  o.only = {"scene.seed=2"};
  CHECK(sweep_main(o) == 0);
  CsvTable t = CsvTable::read((d / "out/results.csv").string());
  REQUIRE(t.rows() == 2);
  CHECK(t.at(0)[0] == "c001_grains.restitution=0.3_scene.seed=2");  // ids of the full grid
  CHECK(t.at(1)[0] == "c003_grains.restitution=0.6_scene.seed=2");
  CHECK(fs::is_regular_file(d / "out/summary.csv"));  // summary of what has finished
  const std::string log1 = slurp(d / "out/runs.log");
  CHECK(std::count(log1.begin(), log1.end(), '\n') == 2);

  // --force with --only would discard the cases --only leaves out: refused, nothing touched.
  o.force = true;
  CHECK(sweep_main(o) == 2);
  CHECK(CsvTable::read((d / "out/results.csv").string()).rows() == 2);
  o.force = false;
  // A bad entry: exit 2, nothing run.
  o.only = {"scene.seed=7"};
  CHECK(sweep_main(o) == 2);
  CHECK(slurp(d / "out/runs.log") == log1);

  o.only.clear();  // the rest: only the two cases not run yet
  CHECK(sweep_main(o) == 0);
  t = CsvTable::read((d / "out/results.csv").string());
  REQUIRE(t.rows() == 4);
  std::map<std::string, int> runs;
  std::istringstream log(slurp(d / "out/runs.log"));
  for (std::string line; std::getline(log, line);) ++runs[fs::path(line).filename().string()];
  CHECK(runs.size() == 4);
  for (auto& [id, n] : runs) {
    INFO(id);
    CHECK(n == 1);
  }
  fs::remove_all(d);
}

TEST_CASE("grid values are checked against the base scene before anything runs", "[unit]") {
  // A typo in a grid key and an out-of-range value: both found at parse time, with the study line.
  std::string typo = tiny_study("0.3", "1");
  typo.replace(typo.find("\"grains.restitution\""), 20, "\"grains.restitutin\"");
  try {
    parse_study_text(typo, "typo.toml", ".", true);
    FAIL("no error");
  } catch (const je::InputError& e) {
    CHECK(e.where == "typo.toml:7");
    CHECK_THAT(e.what(), Catch::Contains("did you mean") && Catch::Contains("restitution"));
  }
  try {
    parse_study_text(tiny_study("0.3, 1.5", "1"), "range.toml", ".", true);  // e_n must be <= 1
    FAIL("no error");
  } catch (const je::InputError& e) {
    CHECK(e.where == "range.toml:7");
    CHECK_THAT(e.what(), Catch::Contains("out of range") && Catch::Contains("c001"));
  }
  // The shipped CI study parses and validates against its scene.
  Study s = load_study(kStudies + "/tiny_ci.toml");
  CHECK(expand_cases(s).size() == 4);
}

TEST_CASE("every shipped study parses, against its base scene when that scene exists", "[unit]") {
  int n = 0;
  for (auto& e : fs::directory_iterator(kStudies)) {
    if (e.path().extension() != ".toml" || e.path().filename() == "tiny_scene.toml") continue;
    INFO(e.path().string());
    Study s = parse_study_text(slurp(e.path()), e.path().string(), kStudies, false);
    CHECK(!expand_cases(s).empty());
    if (fs::exists(s.base_scene)) CHECK_NOTHROW(load_study(e.path().string()));
    else WARN("base scene " + s.base_scene + " missing: " + e.path().filename().string() + " checked without it");
    ++n;
  }
  CHECK(n >= 5);
  // The paper studies: 4 sizes x 2 viscosities x 3 seeds (target paper Sec. 4.1/4.2).
  Study p = parse_study_text(slurp(kStudies + "/paper_critical_velocity.toml"), "p", kStudies, false);
  CHECK(expand_cases(p).size() == 24);
  CHECK(p.group_by == std::vector<std::string>{"grains.mean_diameter", "fluid.viscosity"});
}

TEST_CASE("sample statistics and tolerant readers", "[unit]") {
  // mean and sample sd (n - 1) of {1, 2, 3, 4}: 2.5 and sqrt(5/3) = 1.2909944; NaN skipped
  MeanSd m = mean_sd({1, 2, std::nan(""), 3, 4});
  CHECK(m.n == 4);
  CHECK(m.mean == Approx(2.5).epsilon(1e-15));
  CHECK(m.sd == Approx(1.2909944487).epsilon(1e-9));
  CHECK(std::isnan(mean_sd({0.5}).sd));
  CHECK(std::isnan(mean_sd({}).mean));

  fs::path d = fresh_dir("readers");
  // a run's summary.json (as `jeterosion run` writes it: null for NaN, whole doubles with ".0")
  write(d / "summary.json", R"({"status": "steady", "exit_code": 0, "timing": {"wall_s": 1.5, "steps": 120.0,
    "threads": 2}, "simulated_time_s": 0.25, "scalars": {"onset.moved": 1.0, "onset.time_s": 0.8,
    "onset.x_m": null, "steady.reached": 1.0}})");
  auto r = read_run_results(d.string());
  CHECK(r.at("status") == "done");  // every normal end (exit 0); summary.json's status says which
  CHECK(r.at("exit_code") == "0");
  CHECK(r.at("steps") == "120");
  CHECK(r.at("threads") == "2");
  CHECK(r.at("wall_time_s") == "1.5");
  CHECK(r.at("simulated_time_s") == "0.25");
  CHECK(r.at("onset.moved") == "1");
  CHECK(r.at("onset.time_s") == "0.8");
  CHECK(r.at("onset.x_m") == "nan");  // null: no value
  CHECK(read_run_results((d / "none").string()).empty());
  fs::create_directories(d / "torn");
  write(d / "torn" / "summary.json", "{\"status\": \"do");
  CHECK(read_run_results((d / "torn").string()).empty());  // a case killed while writing: no row data

  CsvTable t({"a", "b"});
  t.text_row({"x,y", "say \"hi\""});
  t.text_row({"1", ""});
  t.save((d / "t.csv").string());
  CsvTable u = CsvTable::read((d / "t.csv").string());
  CHECK(u.columns() == t.columns());
  CHECK(u.cells() == t.cells());
  CHECK_FALSE(fs::exists(d / "t.csv.tmp"));
  CHECK(case_is_final("ok", 0));
  CHECK(case_is_final("failed", 3));
  CHECK(case_is_final("failed", 2));
  CHECK_FALSE(case_is_final("failed", 1));
  CHECK_FALSE(case_is_final("failed", 137));
  fs::remove_all(d);
}

namespace {
// A study of 1, 2 and 3 mm grains at the paper's cell size (dx = 0.23 mm: 4.35, 8.70 and 13.04
// cells per mean diameter) on the shipped reduced onset scene, and its results.csv as the sweep
// writes it, without running anything: every case ok, metric 0.4 m/s + 10 D + 0.01 seed.
Study resolution_study(const std::string& metric) {
  const std::string text = "[study]\nname = \"r\"\nbase = \"../scenes/erosion_onset.toml\"\nmetric = \"" + metric +
                           "\"\ngroup_by = [\"grains.mean_diameter\"]\n\n[grid]\n"
                           "\"grains.mean_diameter\" = [1e-3, 2e-3, 3e-3]\n\"scene.seed\" = [1, 2]\n\n"
                           "[set]\n\"domain.dx\" = 2.3e-4\n";
  return parse_study_text(text, "r.toml", kStudies, true);
}
CsvTable synthetic_results(const Study& s) {
  CsvTable t(result_columns(s));
  for (auto& c : expand_cases(s)) {
    std::vector<std::string> row;
    const double d = std::stod(c.values[0]), seed = std::stod(c.values[1]);
    for (auto& col : t.columns()) {
      auto ax = std::find_if(s.grid.begin(), s.grid.end(), [&](auto& a) { return a.key == col; });
      if (col == "case_id") row.push_back(c.id);
      else if (ax != s.grid.end()) row.push_back(grid_value_label(c.values[std::size_t(ax - s.grid.begin())]));
      else if (col == "status") row.push_back("ok");
      else if (col == "exit_code") row.push_back("0");
      else if (col == s.metric) row.push_back(std::to_string(0.4 + 10 * d + 0.01 * seed));
      else row.push_back("nan");
    }
    t.text_row(std::move(row));
  }
  return t;
}
}  // namespace

TEST_CASE("summary.csv: cells per mean diameter and the resolution error of each group (issue 15)", "[unit]") {
  using Q = je::units::QuotedResolutionError;
  const Study s = resolution_study("onset.inlet_velocity_m_per_s");
  CsvTable results = synthetic_results(s);
  // a row of an older study (no case of this one): its group's resolution is unknown
  std::vector<std::string> stray(results.columns().size(), "nan");
  stray[std::size_t(results.index("case_id"))] = "c999_old";
  stray[std::size_t(results.index("grains.mean_diameter"))] = "0.005";
  stray[std::size_t(results.index("status"))] = "ok";
  results.text_row(stray);
  const auto groups = aggregate(s, results);
  REQUIRE(groups.size() == 4);
  fs::path d = fresh_dir("resolution");
  write_summary_csv((d / "summary.csv").string(), s, groups);
  CsvTable t = CsvTable::read((d / "summary.csv").string());
  REQUIRE(t.rows() == 4);
  for (const char* col : {"cells per mean diameter (-)", "resolution error (%)", "resolution error kind (-)",
                          "resolution error source (-)"})
    CHECK(t.index(col) >= 0);
  auto num = [&](std::size_t r, const char* col) { return std::stod(cell(t, t.at(r), col)); };
  // cells per mean diameter: D / dx of each case's scene (summary.csv keeps 9 digits)
  const double dx = 2.3e-4;
  CHECK(num(0, "cells per mean diameter (-)") == Approx(1e-3 / dx).epsilon(1e-8));
  CHECK(num(1, "cells per mean diameter (-)") == Approx(2e-3 / dx).epsilon(1e-8));
  CHECK(num(2, "cells per mean diameter (-)") == Approx(3e-3 / dx).epsilon(1e-8));
  CHECK(cell(t, t.at(3), "cells per mean diameter (-)") == "nan");
  CHECK(cell(t, t.at(3), "resolution error kind (-)") == "unknown resolution");
  // the critical-velocity ladder's picks at those resolutions: 1 mm coarser than its coarsest
  // level, 2 mm measured, 3 mm at its finest level (an upper bound)
  const auto pick = [](double cells) { return je::units::quoted_resolution_error(je::units::Ladder::CriticalVelocity, cells); };
  CHECK(pick(1e-3 / dx).kind == Q::Unmeasured);
  CHECK(cell(t, t.at(0), "resolution error kind (-)") == "unmeasured");
  CHECK(cell(t, t.at(0), "resolution error (%)") == "nan");
  CHECK(pick(2e-3 / dx).kind == Q::Measured);
  CHECK(cell(t, t.at(1), "resolution error kind (-)") == "measured");
  CHECK(num(1, "resolution error (%)") == Approx(pick(2e-3 / dx).pct));
  CHECK(pick(3e-3 / dx).kind == Q::Bound);
  CHECK(cell(t, t.at(2), "resolution error kind (-)") == "upper bound");
  CHECK(num(2, "resolution error (%)") == Approx(pick(3e-3 / dx).pct));
  CHECK(cell(t, t.at(1), "resolution error source (-)").find("critical inlet velocity ladder") == 0);

  // the onset study's metric (x/H) quotes the onset-time ladder: measured at 1 mm already
  const Study o = resolution_study("onset.x_over_H");
  const auto og = aggregate(o, synthetic_results(o));
  REQUIRE(og.size() == 3);
  CHECK(og[0].resolution.kind == Q::Measured);
  CHECK(og[0].resolution.pct ==
        je::units::quoted_resolution_error(je::units::Ladder::OnsetTime, 1e-3 / dx).pct);
  // a metric no ladder measured: no figure, said so
  const Study f = resolution_study("free_jet.exponent");
  write_summary_csv((d / "f.csv").string(), f, aggregate(f, synthetic_results(f)));
  CsvTable ft = CsvTable::read((d / "f.csv").string());
  CHECK(cell(ft, ft.at(0), "resolution error kind (-)") == "no ladder");
  CHECK(cell(ft, ft.at(0), "resolution error (%)") == "nan");
  fs::remove_all(d);
}

TEST_CASE("local parallel study: one row per case, failures recorded, statistics per group", "[integration]") {
  fs::path d = fresh_dir("jobs");
  write(d / "study.toml", tiny_study("0.3, 0.6, 0.9", "1, 2"));
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = (d / "out").string();
  o.jobs = 2;
  o.threads_per_case = 3;
  o.exe = fake_runner(d).string();
  o.quiet = true;
  CHECK(sweep_main(o) == 1);  // the two restitution-0.9 cases end with exit 3

  CsvTable t = CsvTable::read((d / "out/results.csv").string());
  REQUIRE(t.rows() == 6);
  for (std::size_t i = 0; i < t.rows(); ++i) CHECK(t.at(i)[0].rfind("c00" + std::to_string(i), 0) == 0);
  auto rows = rows_by_id(t);
  auto& r0 = rows.at("c000_grains.restitution=0.3_scene.seed=1");
  CHECK(cell(t, r0, "status") == "ok");
  CHECK(cell(t, r0, "onset.inlet_velocity_m_per_s") == "0.31");
  CHECK(cell(t, r0, "onset.time_s") == "nan");  // fixed column absent from this summary.json
  auto& r5 = rows.at("c005_grains.restitution=0.9_scene.seed=2");
  CHECK(cell(t, r5, "status") == "failed");
  CHECK(cell(t, r5, "exit_code") == "3");
  CHECK(cell(t, r5, "steps") == "7");
  CHECK(slurp(d / "out/cases/c000_grains.restitution=0.3_scene.seed=1/summary.json").find("\"threads\": 3") !=
        std::string::npos);  // OMP_NUM_THREADS = threads per case

  // summary.csv: group e = 0.3: metric {0.31, 0.32}: mean 0.315, sd 0.0070711; x/H {0.1, 0.2}
  CsvTable s = CsvTable::read((d / "out/summary.csv").string());
  REQUIRE(s.rows() == 3);
  CHECK(s.columns()[0] == "grains.restitution (-)");
  CHECK(s.index("onset.inlet_velocity_m_per_s mean (m/s)") >= 0);
  auto& g0 = s.at(0);
  CHECK(g0[0] == "0.3");
  CHECK(std::stod(cell(s, g0, "onset.inlet_velocity_m_per_s mean (m/s)")) == Approx(0.315).epsilon(1e-9));
  CHECK(std::stod(cell(s, g0, "onset.inlet_velocity_m_per_s sd (m/s)")) == Approx(0.00707106781).epsilon(1e-6));
  CHECK(std::stod(cell(s, g0, "onset.x_over_H mean (-)")) == Approx(0.15).epsilon(1e-9));
  CHECK(cell(s, s.at(2), "ok") == "0");

  // A second start finds everything final (ok, or failed with exit 3) and runs nothing.
  const std::string log_before = slurp(d / "out/runs.log");
  CHECK(std::count(log_before.begin(), log_before.end(), '\n') == 6);
  CHECK(sweep_main(o) == 1);
  CHECK(slurp(d / "out/runs.log") == log_before);
  fs::remove_all(d);
}

TEST_CASE("a study killed with SIGKILL resumes without redoing finished cases", "[integration]") {
  fs::path d = fresh_dir("kill");
  write(d / "study.toml", tiny_study("0.3, 0.6", "1, 2, 3"));
  const fs::path out = d / "out";
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = out.string();
  o.jobs = 1;
  o.exe = fake_runner(d).string();
  o.quiet = true;
  setenv("JE_FAKE_SLEEP", "0.4", 1);

  // The sweep in a child process, killed once its first case is in results.csv.
  pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) _exit(sweep_main(o));
  std::size_t rows_at_kill = 0;
  for (int k = 0; k < 400; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    rows_at_kill = CsvTable::read((out / "results.csv").string()).rows();
    if (rows_at_kill >= 1) break;
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(rows_at_kill >= 1);
  CsvTable before = CsvTable::read((out / "results.csv").string());
  REQUIRE(before.rows() >= 1);
  REQUIRE(before.rows() < 6);
  std::map<std::string, fs::file_time_type> mtime;
  for (auto& r : before.cells()) mtime[r[0]] = fs::last_write_time(out / "cases" / r[0] / "summary.json");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // an orphaned case would write now

  setenv("JE_FAKE_SLEEP", "0.02", 1);
  CHECK(sweep_main(o) == 0);
  unsetenv("JE_FAKE_SLEEP");
  CsvTable after = CsvTable::read((out / "results.csv").string());
  REQUIRE(after.rows() == 6);
  auto rows = rows_by_id(after);
  CHECK(rows.size() == 6);  // each case exactly once
  for (auto& [id, r] : rows) CHECK(cell(after, r, "status") == "ok");
  for (auto& [id, t] : mtime) {
    INFO(id);
    CHECK(fs::last_write_time(out / "cases" / id / "summary.json") == t);  // not redone
  }
  // runs.log: every finished case ran once; only the case running at the kill ran twice
  std::map<std::string, int> runs;
  std::istringstream log(slurp(out / "runs.log"));
  for (std::string line; std::getline(log, line);) ++runs[fs::path(line).filename().string()];
  int twice = 0;
  for (auto& [id, n] : runs) {
    INFO(id);
    CHECK(n <= 2);
    if (mtime.count(id)) CHECK(n == 1);
    twice += n == 2;
  }
  CHECK(runs.size() == 6);
  CHECK(twice <= 1);
  fs::remove_all(d);
}

TEST_CASE("bad study on the command line: exit code 2 and nothing written", "[integration]") {
  fs::path d = fresh_dir("bad");
  write(d / "study.toml", tiny_study("0.3, 7.0", "1"));  // restitution 7 is out of range
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = (d / "out").string();
  o.exe = fake_runner(d).string();
  o.quiet = true;
  CHECK(sweep_main(o) == 2);
  CHECK_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST_CASE("tiny real study with --jobs 2 runs every case with jeterosion run", "[integration]") {
  if (!binary_supports("run")) {
    WARN("skipped: " JE_BINARY " has no working 'run' subcommand yet");
    return;
  }
  fs::path d = fresh_dir("real");
  SweepOptions o;
  o.study_file = kStudies + "/tiny_ci.toml";
  o.out_dir = (d / "out").string();
  o.jobs = 2;
  o.exe = JE_BINARY;
  o.quiet = true;
  const int rc = sweep_main(o);
  CsvTable t = CsvTable::read((d / "out/results.csv").string());
  INFO(slurp(d / "out/logs" / (t.rows() == 0 ? std::string("x") : t.at(0)[0] + ".log")));
  CHECK(rc == 0);
  REQUIRE(t.rows() == 4);
  for (auto& r : t.cells()) {
    CHECK(cell(t, r, "status") == "ok");
    CHECK(std::stod(cell(t, r, "steps")) > 0);
    // progress.json (the status lines' source) holds the run's last state: its end
    const fs::path rd = d / "out/cases" / r[0];
    const je::io::Json p = je::io::read_json((rd / "progress.json").string());
    const je::io::Json sum = je::io::read_json((rd / "summary.json").string());
    CHECK(je::io::number_at(p, "/simulated_time_s") == je::io::number_at(sum, "/simulated_time_s"));
    CHECK(je::io::number_at(p, "/steps") == std::stod(cell(t, r, "steps")));
    // the leading onset candidate: past the threshold once a grain has moved
    if (cell(t, r, "onset.moved") == "1") CHECK(je::io::number_at(p, "/onset_leader_progress") >= 1.0);
    const std::string line = progress_line(r[0], rd.string(), 12.0);
    CHECK(line.find("running " + r[0] + ": t = ") == 0);
    CHECK(line.find(" s simulated (100.0 %)") != std::string::npos);
    CHECK(line.find(", 12 s wall") != std::string::npos);
  }
  CHECK(fs::exists(d / "out/summary.csv"));
  fs::remove_all(d);
}

TEST_CASE("sweep --status: each case finished, started (its progress) or not started, reads only", "[unit]") {
  fs::path d = fresh_dir("status");
  write(d / "study.toml", tiny_study("0.3, 0.6", "1"));
  const Study s = parse_study_text(slurp(d / "study.toml"), "study.toml", d.string(), false);
  const auto cases = expand_cases(s);
  REQUIRE(cases.size() == 2);
  const fs::path out = d / "out";
  CHECK(study_status(s, cases, out.string()).at(0).find("no study folder") != std::string::npos);
  fs::create_directories(out / "cases" / cases[1].id / "checkpoints");
  write(out / "results.csv", "case_id,status,exit_code," + s.metric + "\n" + cases[0].id + ",ok,0,0.25\n");
  write(out / "cases" / cases[1].id / "progress.json", R"({"simulated_time_s": 0.01, "duration_s": 0.04, "wall_s": 3.0})");
  write(out / "cases" / cases[1].id / "checkpoints" / "latest.jeck", "x");
  auto lines = study_status(s, cases, out.string());
  REQUIRE(lines.size() == 3);
  CHECK(lines[0].find("2 case(s), 1 finished, 1 started, 0 not started; no sweep running") != std::string::npos);
  CHECK(lines[1] == "  " + cases[0].id + ": ok, " + s.metric + " = 0.25");
  CHECK(lines[2] == "  " + cases[1].id + ": t = 0.01 / 0.04 s simulated (25.0 %), 3 s wall (checkpoint to resume from)");
  // a sweep holding the folder's lock is reported
  const int fd = open((out / ".sweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(flock(fd, LOCK_EX | LOCK_NB) == 0);
  CHECK(study_status(s, cases, out.string()).at(0).find("a sweep is running on it now") != std::string::npos);
  close(fd);
  fs::remove_all(out / "cases");
  CHECK(study_status(s, cases, out.string()).at(2) == "  " + cases[1].id + ": not started");
  fs::remove_all(d);
}

TEST_CASE("a running case's status line comes from its progress.json, none without one", "[unit]") {
  fs::path d = fresh_dir("progress");
  CHECK(progress_line("c000", d.string(), 5).empty());  // nothing written yet
  write(d / "progress.json", R"({"simulated_time_s": 4.2, "duration_s": 60.0, "steps": 1000,
    "wall_s": 30.0, "inlet_velocity_m_per_s": 0.321, "restarted": false})");
  CHECK(progress_line("c000", d.string(), 1234.4) ==
        "running c000: t = 4.2 / 60 s simulated (7.0 %), inlet 0.321 m/s, 1234 s wall");
  write(d / "progress.json", R"({"simulated_time_s": 4.2, "duration_s": 60.0, "inlet_velocity_m_per_s": 0.321,
    "onset_leader_grain_id": 2435, "onset_leader_progress": 0.634})");
  CHECK(progress_line("c000", d.string(), 7) == "running c000: t = 4.2 / 60 s simulated (7.0 %), inlet 0.321 m/s, "
                                                 "leading grain 2435 at 63 % of the onset threshold, 7 s wall");
  write(d / "progress.json", R"({"simulated_time_s": 5.0, "duration_s": 60.0, "onset_leader_grain_id": 7,
    "onset_leader_progress": 1.2})");
  CHECK(progress_line("c000", d.string(), 7) ==
        "running c000: t = 5 / 60 s simulated (8.3 %), leading grain 7 past the onset threshold, 7 s wall");
  write(d / "progress.json", R"({"simulated_time_s": 0.5, "duration_s": 2.0})");  // no inlet
  CHECK(progress_line("c001", d.string(), 0) == "running c001: t = 0.5 / 2 s simulated (25.0 %), 0 s wall");
  write(d / "progress.json", R"({"simulated_time_s": 0.5, "dur)");  // torn: no line, no throw
  CHECK(progress_line("c002", d.string(), 0).empty());
  fs::remove_all(d);
}

// Rows without the wall-time columns (they differ from run to run), sorted (order aside).
std::vector<std::vector<std::string>> strip_wall_time(const CsvTable& t) {
  std::vector<std::vector<std::string>> rows;
  for (auto r : t.cells()) {
    for (std::size_t c = t.columns().size(); c-- > 0;)
      if (t.columns()[c].find("wall_time") != std::string::npos) r.erase(r.begin() + long(c));
    rows.push_back(r);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// Shared beds: the four cases of a 2 restitutions x 2 seeds study on the generated small bed
// (restitution is not an input of the deposition, dem::BedSpec) need two beds, each deposited
// once by a `bed` child into OUT/beds; every case reads its seed's bed. Reference: the same study
// with --no-shared-beds, where each case deposits its own: results.csv the same in every column
// but the wall times (bed_io writes positions in %.17g, so the cases start from the same bits).
TEST_CASE("sweep deposits a bed shared by cases once, and their rows equal those of cases that deposit their own",
          "[integration]") {
  if (!binary_supports("run") || !binary_supports("bed")) {
    WARN("skipped: " JE_BINARY " has no working 'run' or 'bed' subcommand");
    return;
  }
  fs::path d = fresh_dir("shared_beds");
  write(d / "study.toml", "[study]\nname = \"sb\"\nbase = \"" + std::string(JE_SOURCE_DIR) +
                              "/assets/scenes/bed_small.toml\"\nmetric = \"grains.max_speed_m_per_s\"\n\n[grid]\n"
                              "\"scene.seed\" = [1, 2]\n\"grains.restitution\" = [0.3, 0.6]\n\n[set]\n"
                              "\"scene.duration\" = 0.03\n");
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = (d / "shared").string();
  o.jobs = 2;
  o.exe = JE_BINARY;
  o.quiet = true;
  REQUIRE(sweep_main(o) == 0);
  SweepOptions own = o;
  own.out_dir = (d / "own").string();
  own.share_beds = false;
  REQUIRE(sweep_main(own) == 0);

  const CsvTable a = CsvTable::read((d / "shared/results.csv").string());
  const CsvTable b = CsvTable::read((d / "own/results.csv").string());
  REQUIRE(a.rows() == 4);
  CHECK(a.columns() == b.columns());
  CHECK(strip_wall_time(a) == strip_wall_time(b));
  for (auto& r : a.cells()) CHECK(cell(a, r, "grains.max_speed_m_per_s") != "nan");

  // two beds, one row each in beds.csv (exit 0, the two cases of its seed), no part files left
  std::vector<std::string> beds;
  for (auto& e : fs::directory_iterator(d / "shared/beds"))
    if (e.path().extension() == ".txt") beds.push_back(e.path().filename().string());
  std::sort(beds.begin(), beds.end());
  REQUIRE(beds.size() == 2);
  CHECK(beds[0].rfind("bed_seed1_D3mm_", 0) == 0);
  CHECK(beds[1].rfind("bed_seed2_D3mm_", 0) == 0);
  const CsvTable idx = CsvTable::read((d / "shared/beds/beds.csv").string());
  REQUIRE(idx.rows() == 2);
  for (auto& r : idx.cells()) {
    CHECK(cell(idx, r, "exit_code") == "0");
    const std::string cs = cell(idx, r, "cases");
    CHECK(std::count(cs.begin(), cs.end(), ' ') == 1);  // two case ids
  }
  // each case ran on its seed's bed file (its resolved scene names it); without sharing on none
  for (auto& r : a.cells()) {
    const std::string id = r[0];
    INFO(id);
    const std::string seed = cell(a, r, "scene.seed");
    const std::string sc = slurp(d / "shared/cases" / id / "scene.toml");
    CHECK(sc.find("/beds/bed_seed" + seed + "_D3mm_") != std::string::npos);
    CHECK(slurp(d / "own/cases" / id / "scene.toml").find("/beds/") == std::string::npos);
    // full precision (results.csv keeps 9 digits): summary.json's scalars, bit for bit
    const auto js = je::io::read_json((d / "shared/cases" / id / "summary.json").string());
    const auto jo = je::io::read_json((d / "own/cases" / id / "summary.json").string());
    CHECK(js.at("scalars").dump() == jo.at("scalars").dump());
    CHECK(js.at("timing").at("steps") == jo.at("timing").at("steps"));
  }
  CHECK_FALSE(fs::exists(d / "own/beds"));
  {  // --status names them
    Study st = load_study(o.study_file);
    const auto lines = study_status(st, expand_cases(st), o.out_dir);
    REQUIRE_FALSE(lines.empty());
    CHECK_THAT(lines.back(), Catch::Contains("2 deposited (bed_seed1_D3mm_"));
  }

  // A later sweep in the same folder, the two seed-1 cases removed (rows and folders), reuses
  // the seed-1 bed already in OUT/beds: no new deposition, the same rows.
  {
    CsvTable t(a.columns());
    for (auto& r : a.cells()) {
      if (cell(a, r, "scene.seed") == "1") fs::remove_all(d / "shared/cases" / r[0]);
      else t.text_row(r);
    }
    REQUIRE(t.rows() == 2);
    t.save((d / "shared/results.csv").string());
  }
  REQUIRE(sweep_main(o) == 0);
  CHECK(CsvTable::read((d / "shared/beds/beds.csv").string()).rows() == 2);
  CHECK(strip_wall_time(CsvTable::read((d / "shared/results.csv").string())) == strip_wall_time(b));
  // --only one restitution: one case per bed now, but the study has two per bed, so the beds go
  // to OUT/beds all the same, and the sweep of the rest reuses them.
  SweepOptions part = o;
  part.out_dir = (d / "part").string();
  part.only = {"grains.restitution=0.3"};
  REQUIRE(sweep_main(part) == 0);
  CHECK(CsvTable::read((d / "part/beds/beds.csv").string()).rows() == 2);
  part.only.clear();
  REQUIRE(sweep_main(part) == 0);
  CHECK(CsvTable::read((d / "part/beds/beds.csv").string()).rows() == 2);
  CHECK(strip_wall_time(CsvTable::read((d / "part/results.csv").string())) == strip_wall_time(b));
  for (auto& r : a.cells())
    if (cell(a, r, "scene.seed") == "1")
      CHECK(slurp(d / "shared/cases" / r[0] / "scene.toml").find("/beds/bed_seed1_D3mm_") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("a case interrupted mid-run goes on from its checkpoint: the row of a straight run", "[integration]") {
  if (!binary_supports("run")) {
    WARN("skipped: " JE_BINARY " has no working 'run' subcommand yet");
    return;
  }
  fs::path d = fresh_dir("resume");
  const std::string base = kStudies + "/tiny_scene.toml";
  write(d / "study.toml", tiny_study("0.3", "1"));  // one case: restitution 0.3, seed 1, friction 0.4
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.jobs = 1;
  o.exe = JE_BINARY;
  o.quiet = true;
  o.out_dir = (d / "straight").string();
  REQUIRE(sweep_main(o) == 0);
  const CsvTable a = CsvTable::read((d / "straight/results.csv").string());
  REQUIRE(a.rows() == 1);
  const std::string id = a.at(0)[0];

  // The folder a case killed at half its duration leaves: its run's checkpoints (scene.duration
  // may differ between a checkpoint and its restart) and no row in results.csv.
  auto interrupted = [&](const std::string& out, const std::string& friction) {
    const fs::path cdir = fs::path(out) / "cases" / id;
    fs::create_directories(cdir.parent_path());
    const std::string cmd = std::string(JE_BINARY) + " run " + base + " --out " + cdir.string() +
                            " --set grains.restitution=0.3 --set scene.seed=1 --set grains.friction=" + friction +
                            " --set scene.duration=0.025 --threads 1 --quiet > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    REQUIRE(fs::exists(cdir / "checkpoints/latest.jeck"));
  };
  SECTION("the same scene: resumed from the checkpoint, same row as the straight run") {
    o.out_dir = (d / "resumed").string();
    interrupted(o.out_dir, "0.4");
    REQUIRE(sweep_main(o) == 0);
    const CsvTable b = CsvTable::read((d / "resumed/results.csv").string());
    const std::string log = slurp(d / "resumed/logs" / (id + ".log"));
    INFO(log);
    CHECK(log.find("restart: from ") != std::string::npos);
    CHECK(strip_wall_time(a) == strip_wall_time(b));
  }
  SECTION("a checkpoint of another scene: run refuses it, the case starts again from scratch") {
    o.out_dir = (d / "refused").string();
    interrupted(o.out_dir, "0.5");  // the study sets 0.4
    REQUIRE(sweep_main(o) == 0);
    const CsvTable b = CsvTable::read((d / "refused/results.csv").string());
    const std::string log = slurp(d / "refused/logs" / (id + ".log"));
    INFO(log);
    CHECK(log.find("restart: from ") == std::string::npos);  // the clean rerun's log
    CHECK(strip_wall_time(a) == strip_wall_time(b));
  }
  fs::remove_all(d);
}

// Runs `study` under mpirun -n 2 (the hidden worker below on each rank) into out; "" if fine,
// else the reason (for SKIP / FAIL messages).
std::string run_under_mpi(const std::string& study, const fs::path& out, const std::string& exe,
                          const fs::path& log) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string cmd = "JE_SWEEP_STUDY=" + study + " JE_SWEEP_OUT=" + out.string() + " JE_SWEEP_EXE=" + exe +
                          " mpirun --oversubscribe --allow-run-as-root -n 2 " + self + " '[.mpi_worker]' > " +
                          log.string() + " 2>&1";
  return std::system(cmd.c_str()) == 0 ? "" : "mpirun failed";
}

// Hidden worker: `mpirun -n 2 test_app "[.mpi_worker]"` runs sweep_main on every rank with the
// study, folder and case binary named in the environment (mpirun passes it to local ranks).
TEST_CASE("mpi worker (started by the MPI test)", "[.mpi_worker]") {
  const char* study = std::getenv("JE_SWEEP_STUDY");
  const char* out = std::getenv("JE_SWEEP_OUT");
  const char* exe = std::getenv("JE_SWEEP_EXE");
  REQUIRE(study);
  REQUIRE(out);
  REQUIRE(exe);
  SweepOptions o;
  o.study_file = study;
  o.out_dir = out;
  o.exe = exe;
  o.quiet = true;
  CHECK(sweep_main(o) == 0);
}

TEST_CASE("the same study under mpirun -n 2 gives the same results.csv as locally", "[integration]") {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    WARN("skipped: mpirun not found");
    return;
  }
#ifndef JE_HAVE_MPI
  WARN("skipped: built without MPI (JE_HAVE_MPI undefined)");
  return;
#endif
  fs::path d = fresh_dir("mpi");
  write(d / "study.toml", tiny_study("0.3, 0.6", "1, 2, 3"));
  const std::string exe = fake_runner(d).string();
  SweepOptions o;
  o.study_file = (d / "study.toml").string();
  o.out_dir = (d / "local").string();
  o.exe = exe;
  o.quiet = true;
  REQUIRE(sweep_main(o) == 0);

  const std::string err = run_under_mpi(o.study_file, d / "mpi", exe, d / "mpi.txt");
  INFO(slurp(d / "mpi.txt"));
  REQUIRE(err.empty());
  CsvTable local = CsvTable::read((d / "local/results.csv").string());
  CsvTable mpi = CsvTable::read((d / "mpi/results.csv").string());
  CHECK(local.columns() == mpi.columns());
  REQUIRE(local.rows() == 6);
  CHECK(strip_wall_time(local) == strip_wall_time(mpi));
  CHECK(fs::exists(d / "mpi/summary.csv"));
  fs::remove_all(d);
}

// The shipped quick studies, for real (jeterosion run per case), locally with --jobs 2 and under
// mpirun -n 2: every case finishes and both give the same results.csv, bit for bit in every
// column but the wall time (same binary, same scene, same seed, 1 thread per case: the
// determinism standard). Minutes each; the figures the README reports come from these studies.
// with_mpi = false runs the local half only (the critical-velocity study: its mpirun half would
// add ~2 min to CI for a check quick_onset already makes with the same code path); `only` runs
// part of the study (`sweep --only`), `rows` cases of it.
static void quick_study_both_ways(const std::string& name, bool with_mpi = true,
                                  const std::vector<std::string>& only = {}, std::size_t rows = 8) {
  if (!binary_supports("run")) {
    WARN("skipped: " JE_BINARY " has no working 'run' subcommand");
    return;
  }
  // kept in the test's working directory (build/studies/NAME): the study's plots and tables
  fs::path d = fs::absolute(fs::path("studies") / name);
  fs::remove_all(d);
  fs::create_directories(d);
  SweepOptions o;
  o.study_file = kStudies + "/" + name + ".toml";
  o.out_dir = (d / "local").string();
  o.jobs = 2;
  o.exe = JE_BINARY;
  o.quiet = true;
  o.only = only;
  CHECK(sweep_main(o) == 0);
  CsvTable local = CsvTable::read((d / "local/results.csv").string());
  REQUIRE(local.rows() == rows);
  for (auto& r : local.cells()) CHECK(cell(local, r, "status") == "ok");
  CHECK(fs::exists(d / "local/summary.csv"));
  if (!with_mpi) return;
  bool mpi = std::system("command -v mpirun > /dev/null 2>&1") == 0;
#ifndef JE_HAVE_MPI
  mpi = false;
#endif
  if (!mpi) {
    WARN("MPI half skipped: mpirun not found or built without MPI");
    return;
  }
  const std::string err = run_under_mpi(o.study_file, d / "mpi", JE_BINARY, d / "mpi.txt");
  INFO(slurp(d / "mpi.txt"));
  REQUIRE(err.empty());
  CsvTable m = CsvTable::read((d / "mpi/results.csv").string());
  CHECK(local.columns() == m.columns());
  CHECK(strip_wall_time(local) == strip_wall_time(m));
}

TEST_CASE("quick_onset study: --jobs 2 and mpirun -n 2 give the same results.csv", "[integration][studies]") {
  quick_study_both_ways("quick_onset");
}

// Seed 1 only (4 of the 8 cases, the 2 sizes x 2 viscosities): the seed-2 half runs the same code
// on other beds and cost ~90 s of the CI budget (the whole study took 185 s of a 246 s Release
// ctest); the README's figures of this study come from whole runs of it (`jeterosion sweep`).
TEST_CASE("quick_critical_velocity study, seed 1: every case finishes with --jobs 2", "[integration][studies]") {
  quick_study_both_ways("quick_critical_velocity", /*with_mpi=*/false, {"scene.seed=1"}, 4);
}
