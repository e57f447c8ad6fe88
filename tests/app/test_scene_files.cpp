// The scene a run writes into its folder, and the scene keys a lower layer's refusal is named by,
// end to end through the jeterosion binary.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kBin = JE_BINARY;
const std::string kScenes = std::string(JE_SOURCE_DIR) + "/assets/scenes/";

fs::path scratch(const std::string& name) {
  auto p = fs::temp_directory_path() / ("je_scenefiles_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int run(const std::string& args, const fs::path& log) {
  const int rc = std::system((kBin + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// results.tsv without the wall time (the only line that may differ between two equal runs)
std::string results_without_wall_time(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("wall_time_s", 0) != 0) out += line + "\n";
  return out;
}

// free_jet_ci.toml with `line` put into its [fluid] block; returns the file and the line number
std::pair<fs::path, int> fluid_scene_with(const fs::path& dir, const std::string& line) {
  std::istringstream in(slurp(kScenes + "free_jet_ci.toml"));
  std::string out;
  int n = 0, at = 0;
  for (std::string l; std::getline(in, l);) {
    out += l + "\n";
    ++n;
    if (l == "[fluid]") {
      out += line + "\n";
      at = ++n;
    }
  }
  REQUIRE(at > 0);
  const fs::path p = dir / "scene.toml";
  std::ofstream(p) << out;
  return {p, at};
}

}  // namespace

TEST_CASE("run RUNDIR/scene.toml repeats the run with the same series bits and results", "[integration]") {
  const fs::path d = scratch("repeat");
  // overrides go into the written scene: the second run is given none
  const std::string sets = " --set scene.duration=0.03 --set output.every=0.01 --set fluid.collision=trt";
  REQUIRE(run("run " + kScenes + "free_jet_ci.toml" + sets + " --threads 2 --quiet --out " + (d / "a").string(),
              d / "a.log") == 0);
  REQUIRE(fs::exists(d / "a" / "scene.toml"));
  CHECK(slurp(d / "a" / "scene.toml").find("collision = \"trt\"") != std::string::npos);
  REQUIRE(run("run " + (d / "a" / "scene.toml").string() + " --threads 2 --quiet --out " + (d / "b").string(),
              d / "b.log") == 0);
  int series = 0;
  for (auto& e : fs::directory_iterator(d / "a" / "series")) {
    INFO(e.path().filename().string());
    CHECK(slurp(e.path()) == slurp(d / "b" / "series" / e.path().filename()));
    ++series;
  }
  CHECK(series >= 3);
  CHECK(results_without_wall_time(d / "a" / "results.tsv") == results_without_wall_time(d / "b" / "results.tsv"));
  // and the scene written by the second run is the first one's (past the header naming its source)
  const std::string a = slurp(d / "a" / "scene.toml"), b = slurp(d / "b" / "scene.toml");
  CHECK(a.substr(a.find("\n[")) == b.substr(b.find("\n[")));
  fs::remove_all(d);
}

// The collision layer (lbm/collision.cpp) refuses MRT rates outside (0, 2); the parser takes
// (0, 2], so a rate of exactly 2 reaches it. The message names the scene key and its line, not
// the lattice parameter alone, and the run writes nothing.
TEST_CASE("an MRT rate the collision layer refuses is named by its scene key and line", "[integration]") {
  struct Case {
    const char* line;
    const char* key;
    const char* param;
  };
  for (const Case& c : {Case{"s_e = 2.0", "fluid.s_e", "mrt.s_e"}, Case{"s_eps = 2.0", "fluid.s_eps", "mrt.s_eps"},
                        Case{"s_q = 2.0\nmrt_magic_sq = false", "fluid.s_q", "mrt.s_q"}}) {
    INFO(c.line);
    const fs::path d = scratch("rate");
    // the scene's own mrt_magic_sq = true line comes later in the block: drop it for the s_q case
    auto [file, line] = fluid_scene_with(d, c.line);
    if (std::string(c.key) == "fluid.s_q") {
      std::string t = slurp(file);
      t.erase(t.find("mrt_magic_sq = true"), t.find('\n', t.find("mrt_magic_sq = true")) - t.find("mrt_magic_sq = true") + 1);
      std::ofstream(file) << t;
    }
    const fs::path out = d / "out";
    CHECK(run("run " + file.string() + " --quiet --out " + out.string(), d / "log") == 2);
    const std::string err = slurp(d / "log");
    CHECK(err.find(file.string() + ":" + std::to_string(line) + ": " + c.key + ": ") != std::string::npos);
    CHECK(err.find(std::string("lbm parameter ") + c.param) != std::string::npos);
    CHECK(!fs::exists(out));
    fs::remove_all(d);
  }
}
