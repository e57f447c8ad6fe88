// `jeterosion run --restart` end to end: a run stopped at t1 (1 thread) and continued from its
// checkpoint (2 threads) leaves the same series, snapshots, ParaView files and results as the
// straight run (2 threads); a checkpoint of another scene is refused with exit 2 and the run
// folder is left as it was.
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
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
int jeterosion(const std::string& args) {
  const int rc = std::system((std::string(JE_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST_CASE("run --restart continues a run to the same bits as the straight run", "[cli]") {
  const fs::path tmp = fs::temp_directory_path() / ("je_restart_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  const std::string scene = std::string(JE_SOURCE_DIR) + "/assets/scenes/erosion_onset.toml --quiet" +
                            " --set domain.size=[0.04,0.025] --set inlet.center=0.02 --set grains.bed_height=0.012"
                            " --set grains.settle_time=0.01 --set output.every=0.01 --set output.vtk=true"
                            " --set output.snapshots=true";
  const std::string a = (tmp / "straight").string(), b = (tmp / "restarted").string();
  REQUIRE(jeterosion("run " + scene + " --set scene.duration=0.05 --threads 2 --out " + a) == 0);
  REQUIRE(jeterosion("run " + scene + " --set scene.duration=0.03 --threads 1 --out " + b) == 0);
  const std::string ck = b + "/checkpoints/latest.jeck";
  REQUIRE(fs::is_regular_file(ck));
  // another scene: refused, nothing in the folder changes
  const std::string frames_before = slurp(b + "/frames/speed_00003.png");
  CHECK(jeterosion("run " + scene + " --set scene.duration=0.05 --set fluid.viscosity=6e-5 --restart " + ck) == 2);
  CHECK(slurp(b + "/frames/speed_00003.png") == frames_before);
  CHECK(fs::is_regular_file(b + "/frames/final_speed.png"));
  // the same scene, longer: goes on in the run folder
  REQUIRE(jeterosion("run " + scene + " --set scene.duration=0.05 --threads 2 --restart " + ck) == 0);
  int compared = 0;
  for (const char* sub : {"series", "snapshots", "vtk"})
    for (auto& e : fs::directory_iterator(fs::path(a) / sub)) {
      INFO(e.path());
      CHECK(slurp(e.path()) == slurp(fs::path(b) / sub / e.path().filename()));
      ++compared;
    }
  CHECK(compared > 10);
  CHECK(fs::is_regular_file(b + "/frames/speed_00005.png"));
  CHECK(!fs::exists(b + "/frames/speed_00006.png"));
  fs::remove_all(tmp);
}
