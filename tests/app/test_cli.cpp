// The jeterosion command line end to end: exit codes, refusals that write nothing, the free-jet
// reduced validation, the fixed-bed reduced run, summary.json, and re-rendering from snapshots.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
const std::string kBin = JE_BINARY;
const std::string kScenes = std::string(JE_SOURCE_DIR) + "/assets/scenes/";

int run(const std::string& args, std::string* err = nullptr) {
  // one log per call: ctest runs these test cases in parallel processes
  static int calls = 0;
  std::string log = (fs::temp_directory_path() /
                     ("je_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log"))
                        .string();
  int rc = std::system((kBin + " " + args + " > " + log + " 2>&1").c_str());
  if (err) {
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string tmpdir(const std::string& name) {
  auto p = fs::temp_directory_path() / ("je_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::map<std::string, double> read_tsv(const std::string& path) {
  std::map<std::string, double> m;
  std::ifstream f(path);
  std::string k, v;
  while (f >> k >> v) m[k] = std::atof(v.c_str());
  return m;
}
}  // namespace

TEST_CASE("version and help flags print and exit 0", "[integration]") {
  std::string out;
  CHECK(run("--version", &out) == 0);
  CHECK(out.find("jeterosion") != std::string::npos);
  CHECK(run("run --help", &out) == 0);
  CHECK(out.find("Exit codes") != std::string::npos);
}

TEST_CASE("bad input exits 2 with one precise message and writes nothing", "[integration]") {
  std::string out = tmpdir("bad");
  std::string err;
  CHECK(run("run " + kScenes + "free_jet_ci.toml --out " + out + " --set fluid.viscosty=1e-5", &err) == 2);
  CHECK(err.find("did you mean 'fluid.viscosity'") != std::string::npos);
  CHECK(!fs::exists(out));
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set fluid.viscosity=-1", &err) == 2);
  CHECK(err.find("fluid.viscosity") != std::string::npos);
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set inlet.center=0.07", &err) == 2);
  CHECK(err.find("outside the side") != std::string::npos);
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set scene.effects=[\\\"fluid\\\",\\\"grain\\\"]", &err) == 2);
  CHECK(err.find("unknown effect") != std::string::npos);
  CHECK(run("check /nonexistent/scene.toml", &err) == 2);
}

TEST_CASE("check prints tau = 0.565 and 2 sub-cycles for the paper's Table 1 values", "[integration]") {
  std::string err;
  CHECK(run("check " + kScenes + "erosion_onset_paper.toml", &err) == 0);
  CHECK(err.find("0.565217") != std::string::npos);
  CHECK(err.find("DEM sub-cycles per LBM step                             2") != std::string::npos);
}

TEST_CASE("tau = 0.501 with BGK is refused with a useful message", "[integration]") {
  // nu = 0.001/3 * c * dx gives tau = 0.501 at c = 10 m/s, dx = 4.6e-4 m
  std::string err;
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set fluid.collision=bgk --set fluid.viscosity=1.5333e-6", &err) == 2);
  CHECK(err.find("grid Reynolds") != std::string::npos);
  CHECK(err.find("refine domain.dx") != std::string::npos);
}

TEST_CASE("an existing output folder is refused without --force and kept", "[integration]") {
  std::string out = tmpdir("exists");
  fs::create_directories(out);
  { std::ofstream(out + "/keep.txt") << "mine"; }
  CHECK(run("run " + kScenes + "grain_pile.toml --out " + out + " --quiet") == 2);
  CHECK(fs::exists(out + "/keep.txt"));
  CHECK(run("run " + kScenes + "grain_pile.toml --out " + out + " --quiet --force") == 0);
  CHECK(!fs::exists(out + "/keep.txt"));
  CHECK(fs::exists(out + "/summary.json"));
  CHECK(fs::exists(out + "/series/energy.csv"));
}

TEST_CASE("reduced free jet: decay exponent within 10 % of -1/3 (Bickley 1937)", "[validation]") {
  // Reference: laminar plane jet, u_m ~ (h + lambda)^(-1/3) (validation.md section 5; paper eqs. 2-5).
  // Tolerance 10 % on the exponent (issue #3), collapse residual below 0.1 of u_m on the sech^2 law.
  std::string out = tmpdir("free_jet");
  REQUIRE(run("run " + kScenes + "free_jet_ci.toml --out " + out + " --quiet") == 0);
  auto r = read_tsv(out + "/results.tsv");
  REQUIRE(r.count("free_jet.exponent"));
  CHECK(std::abs(r["free_jet.exponent"] + 1.0 / 3.0) < 0.1 / 3.0);
  CHECK(r["free_jet.collapse_rms"] < 0.1);
  for (auto f : {"summary.json", "series/centreline.csv", "series/profiles.csv", "series/halfwidth.csv",
                 "plots/free_jet_centreline.png", "plots/free_jet_profiles.png", "plots/free_jet_collapse.png",
                 "plots/time_breakdown.png", "frames/speed_00000.png"})
    CHECK(fs::exists(out + "/" + f));
  std::ifstream js(out + "/summary.json");
  std::string first;
  std::getline(js, first);
  CHECK(first == "{");
}

TEST_CASE("reduced jet on a fixed bed runs and writes profiles and per-grain hot spots", "[integration]") {
  std::string out = tmpdir("fixed_bed");
  REQUIRE(run("run " + kScenes + "jet_fixed_bed_ci.toml --out " + out + " --quiet --set output.snapshots=true") == 0);
  for (auto f : {"series/surface_profiles.csv", "series/grain_hot_spots.csv", "series/surface_elevation_fixed.csv",
                 "series/impinging_centreline.csv", "plots/surface_profiles.png", "plots/grain_hot_spots.png"})
    CHECK(fs::exists(out + "/" + f));
  // re-render from the snapshots without simulating again
  std::string frames = out + "/rerender";
  CHECK(run("render " + out + " --field speed --out " + frames) == 0);
  CHECK(fs::exists(frames + "/speed_00000.png"));
  CHECK(fs::exists(frames + "/speed_00002.png"));  // t = 0, 0.15, 0.3 s
}

TEST_CASE("render of a folder without snapshots is a clear error", "[integration]") {
  std::string out = tmpdir("nosnap");
  fs::create_directories(out);
  std::string err;
  CHECK(run("render " + out, &err) == 2);
  CHECK(err.find("snapshots") != std::string::npos);
}
