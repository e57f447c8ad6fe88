// Issue 12 at the command line: `check` and `run` refuse the same scene with the same message
// (fluid.s_e = 2 was accepted by check and refused by run), and a run that goes unstable with
// grains lighter than the fluid names the grains as the failed part in summary.json.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const std::string kBin = JE_BINARY;
const std::string kScenes = std::string(JE_SOURCE_DIR) + "/assets/scenes/";

std::string base(const std::string& name) {
  return (fs::temp_directory_path() / ("je_stab_" + name + "_" + std::to_string(::getpid()))).string();
}

// exit code; stderr into *err
int run(const std::string& args, std::string* err, const std::string& env = "") {
  static int calls = 0;
  const std::string log = base("log" + std::to_string(calls++));
  const int rc = std::system((env + " " + kBin + " " + args + " > /dev/null 2> " + log).c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  *err = ss.str();
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string error_line(const std::string& err) {
  const auto at = err.find("error: ");
  return at == std::string::npos ? "" : err.substr(at, err.find('\n', at) - at);
}

}  // namespace

TEST_CASE("check and run refuse fluid.s_e = 2 with the same message, run writes nothing", "[unit]") {
  const std::string out = base("se");
  fs::remove_all(out);
  std::string e_check, e_run;
  const std::string scene = kScenes + "erosion_onset.toml --set fluid.s_e=2.0";
  CHECK(run("check " + scene, &e_check) == 2);
  CHECK(run("run " + scene + " --out " + out, &e_run) == 2);
  INFO(e_check << "\n" << e_run);
  CHECK(error_line(e_check).find("fluid.s_e: relaxation rate must lie in (0, 2)") != std::string::npos);
  CHECK(error_line(e_check) == error_line(e_run));
  CHECK(!fs::exists(out));
}

TEST_CASE("a light grain that goes unstable: summary.json names the grains as the failed part", "[unit]") {
  // one grain of 50 kg/m^3 (0.059 of the fluid) rising in a closed box: refused by preflight
  // (grains.density); with the refusal lifted by the map's measurement switch it fails within
  // 16 LBM steps, and the diagnosis is the grains', with the grain's id
  const std::string dir = base("light");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = dir + "/light.toml";
  std::ofstream(scene)
      << "[scene]\nname = \"light\"\neffects = [\"fluid\", \"grains\", \"gravity\", \"coupling\"]\nduration = 0.01\n"
         "[domain]\nsize = [0.0184, 0.0276]\ndx = 4.6e-4\n"
         "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 10.0\n"
         "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
         "[grains]\ndensity = 50.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
         "[[grain]]\ncenter = [0.0092, 0.008]\nradius = 1.5e-3\n"
         "[gravity]\ng = [0.0, -9.81]\n";
  std::string err;
  CHECK(run("run " + scene + " --out " + dir + "/refused", &err) == 2);
  CHECK(err.find("grains.density") != std::string::npos);
  CHECK(!fs::exists(dir + "/refused"));
  REQUIRE(run("run " + scene + " --quiet --threads 1 --out " + dir + "/run", &err, "JETEROSION_STABILITY_MAP=1") == 3);
  std::ifstream f(dir + "/run/summary.json");
  const auto j = nlohmann::json::parse(f);
  INFO(j.dump(1));
  CHECK(j["status"] == "unstable");
  CHECK(j["failed_part"] == "grains");
  CHECK(j["stop_reason"] == "numerical instability (grains)");
  const std::string d = j["diagnosis"];
  CHECK(d.find("grain 0 (lighter than the fluid: grains.density / fluid.density = 0.059") == 0);
  fs::remove_all(dir);
}

TEST_CASE("a fluid failure in a bed pore names the pore, its two grains and the knobs", "[slow]") {
  // Found by the sensitivity study (docs/paper_comparison.md): the reduced critical-velocity scene
  // at 6.5 cells per D with grains.hydraulic_radius_factor = 1.0 and seed 2 went unstable at
  // t = 0.43 s (non-positive density in the bed), and the diagnosis blamed the grid Reynolds
  // number and the Mach number only. Whatever the mechanism, the failed cell's geometry is known:
  // the diagnosis must name it.
  const std::string dir = base("pore");
  fs::remove_all(dir);
  std::string err;
  const int rc = run("run " + kScenes +
                         "critical_velocity.toml --set grains.hydraulic_radius_factor=1.0 --set scene.seed=2 "
                         "--set scene.duration=0.6 --quiet --no-checkpoints --threads 2 --out " + dir,
                     &err);
  REQUIRE(rc == 3);  // measured: unstable at t = 0.43 s
  std::ifstream f(dir + "/summary.json");
  const auto j = nlohmann::json::parse(f);
  INFO(j.dump(1));
  CHECK(j["failed_part"] == "fluid");
  const std::string d = j["diagnosis"];
  CHECK(d.find("The failed cell lies in a pore of the bed") != std::string::npos);
  CHECK(d.find("grains.hydraulic_radius_factor = 1") != std::string::npos);
  fs::remove_all(dir);
}
