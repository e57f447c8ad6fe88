// The jeterosion command line end to end: exit codes, refusals that write nothing, the free-jet
// reduced validation, the fixed-bed reduced run, summary.json, and re-rendering from snapshots.
#include <signal.h>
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

// A bed file's grains may press into the walls by the contact overlap of a settled bed (the
// deepest Table-1 1 mm bed: 11.7 % of R into the floor, as `jeterosion bed` deposits it), but a
// grain more than R/2 outside the box is a bed made for another domain: refused, exit 2, naming
// the file and grains.bed.
TEST_CASE("a bed file grain pressed into the floor by 12 % of R runs, one R/2 outside is refused", "[integration]") {
  const std::string dir = tmpdir("bedwall");
  fs::create_directories(dir);
  auto bed = [&](const std::string& name, double y) {
    const std::string p = dir + "/" + name;
    std::ofstream f(p);
    f << "# jeterosion bed v1\n# units: SI (m)\n# seed: 1\n# mean_diameter_m: 0.003\n# polydispersity: 1\n"
         "# width_m: 0.05\n# density_kg_m3: 2230\n# count: 2\n# columns: id x_m y_m r_m\n"
      << "0 0.01 " << y << " 0.0015\n1 0.03 0.0015 0.0015\n";
    return p;
  };
  std::string err;
  const std::string base = "run " + kScenes + "bed_small.toml --set scene.duration=0.001 --no-checkpoints --out ";
  CHECK(run(base + dir + "/in --set grains.bed=" + bed("pressed.bed", 0.0015 * 0.88), &err) == 0);
  INFO(err);
  CHECK(run(base + dir + "/out --set grains.bed=" + bed("outside.bed", 0.0015 * 0.45), &err) == 2);
  CHECK(err.find("outside.bed") != std::string::npos);
  CHECK(err.find("grains.bed") != std::string::npos);
  CHECK(err.find("lies outside the domain") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out/summary.json"));
  fs::remove_all(dir);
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
  // --force replaces only a run folder (one with the run marker): this one is the user's
  CHECK(run("run " + kScenes + "grain_pile.toml --out " + out + " --quiet --force") == 2);
  CHECK(fs::exists(out + "/keep.txt"));
  { std::ofstream(out + "/.jeterosion_run") << "marker"; }
  CHECK(run("run " + kScenes + "grain_pile.toml --out " + out + " --quiet --force") == 0);
  CHECK(!fs::exists(out + "/keep.txt"));
  CHECK(fs::exists(out + "/summary.json"));
  CHECK(fs::exists(out + "/series/energy.csv"));
}

TEST_CASE("reduced free jet: decay exponent within 10 % of -1/3 (Bickley 1937)", "[validation]") {
  // Reference: laminar plane jet, u_m ~ (h + lambda)^(-1/3) (docs/references.md section 5; paper eqs. 2-5).
  // Tolerance 10 % on the exponent (issue #3), collapse residual below 0.1 of u_m on the sech^2 law.
  std::string out = tmpdir("free_jet");
  std::string log;
  REQUIRE(run("run " + kScenes + "free_jet_ci.toml --out " + out + " --quiet", &log) == 0);
  auto r = read_tsv(out + "/results.tsv");
  REQUIRE(r.count("free_jet.exponent"));
  // the terminal shows the answer (issue 13 item 1) and a shipped scene runs without warnings (item 7)
  CHECK(log.find("free jet: centreline decay exponent -0.") != std::string::npos);
  CHECK(log.find(" +- 0.") != std::string::npos);
  CHECK(log.find("virtual origin lambda = ") != std::string::npos);
  CHECK(log.find("stop reason: reached scene.duration = 0.4 s") != std::string::npos);
  CHECK(log.find("warning") == std::string::npos);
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
  std::string log;
  REQUIRE(run("run " + kScenes + "jet_fixed_bed_ci.toml --out " + out + " --quiet --set output.snapshots=true", &log) == 0);
  // the results block names the bed's peaks with their units and places (issue 13 item 1)
  CHECK(log.find("bed: peak wall shear ") != std::string::npos);
  CHECK(log.find(" Pa at x/H = ") != std::string::npos);
  CHECK(log.find("bed: peak pressure ") != std::string::npos);
  // a shipped scene runs without warnings: its domain snapping to whole cells is a note (item 7)
  CHECK(log.find("warning") == std::string::npos);
  std::ifstream sj(out + "/summary.json");
  std::stringstream summary;
  summary << sj.rdbuf();
  const auto notes = summary.str().find("\"notes\": [");
  REQUIRE(notes != std::string::npos);
  CHECK(summary.str().find("domain snapped to whole cells", notes) != std::string::npos);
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

// ---- issue 12: hostile command lines and run folders (each case a tiny scene, a few seconds) ----
namespace {
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
// A 1 s grains-only scene (no lattice): the cheapest complete run.
const std::string kPile = kScenes + "grain_pile.toml --set scene.duration=0.02";
}  // namespace

TEST_CASE("run --threads outside 1..4x hardware threads exits 2, never a signal", "[integration]") {
  std::string err;
  for (const char* t : {"0", "-1", "100000", "abc"}) {
    CHECK(run("run " + kPile + " --out " + tmpdir("threads") + " --quiet --threads " + t, &err) == 2);
    CHECK(err.find("thread count must be an integer from 1 to") != std::string::npos);
  }
  CHECK(run("run " + kPile + " --out " + tmpdir("threads1") + " --quiet --threads 1") == 0);
}

TEST_CASE("run --force replaces only a folder with the run marker, a file or a foreign folder is kept", "[integration]") {
  std::string err;
  // a plain file
  std::string file = tmpdir("force_file");
  { std::ofstream(file) << "precious"; }
  CHECK(run("run " + kPile + " --out " + file + " --quiet --force", &err) == 2);
  CHECK(err.find("not a folder") != std::string::npos);
  CHECK(slurp(file) == "precious");
  // a folder this program did not write
  std::string foreign = tmpdir("force_foreign");
  fs::create_directories(foreign);
  { std::ofstream(foreign + "/thesis.tex") << "mine"; }
  CHECK(run("run " + kPile + " --out " + foreign + " --quiet --force", &err) == 2);
  CHECK(err.find(".jeterosion_run") != std::string::npos);
  CHECK(fs::exists(foreign + "/thesis.tex"));
  // a run folder: marker written at the start of every run, and --force replaces it
  std::string mine = tmpdir("force_mine");
  REQUIRE(run("run " + kPile + " --out " + mine + " --quiet") == 0);
  CHECK(fs::exists(mine + "/.jeterosion_run"));
  { std::ofstream(mine + "/stale.txt") << "old"; }
  CHECK(run("run " + kPile + " --out " + mine + " --quiet --force") == 0);
  CHECK(!fs::exists(mine + "/stale.txt"));
  CHECK(fs::exists(mine + "/.jeterosion_run"));
  fs::remove(file);
}

TEST_CASE("run --out below a plain file exits 2 with a message", "[integration]") {
  std::string file = tmpdir("out_parent");
  { std::ofstream(file) << "x"; }
  std::string err;
  CHECK(run("run " + kPile + " --out " + file + "/sub/run --quiet", &err) == 2);
  CHECK(err.find("is a plain file") != std::string::npos);
  CHECK(err.find("internal error") == std::string::npos);
  fs::remove(file);
}

TEST_CASE("non-finite domain size and a lattice too large for memory are refused by check (exit 2)", "[integration]") {
  std::string err;
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set 'domain.size=[0.06,nan]'", &err) == 2);
  CHECK(err.find("finite") != std::string::npos);
  CHECK(run("run " + kScenes + "free_jet_ci.toml --out " + tmpdir("inf") + " --set 'domain.size=[inf,0.05]'", &err) == 2);
  // 1.2e8 cells x 181 bytes = 22 GB; 3e11 cells cannot even be addressed
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set domain.dx=1e-7", &err) == 2);
  CHECK(err.find("coarsen domain.dx") != std::string::npos);
  CHECK(run("check " + kScenes + "free_jet_ci.toml", &err) == 0);
  CHECK(err.find("memory estimate:") != std::string::npos);
}

TEST_CASE("a directory as the scene is named as such (exit 2)", "[integration]") {
  std::string err;
  CHECK(run("check " + kScenes, &err) == 2);
  CHECK(err.find("is a directory") != std::string::npos);
}

TEST_CASE("series are on disk as the run goes: a SIGKILLed run keeps them, render falls back to last_good", "[integration]") {
  // free_jet_ci for 0.3 s simulated (a few seconds wall); killed after its first outputs
  std::string out = tmpdir("killed");
  const std::string cmd = kBin + " run " + kScenes + "free_jet_ci.toml --out " + out +
                          " --quiet --threads 1 --set scene.duration=2 --set output.every=0.01 "
                          "--set 'output.series=[\"inlet\"]' --set 'output.frames=[]' > /dev/null 2>&1";
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), (char*)nullptr);
    ::_exit(127);
  }
  // wait until the series has at least 3 data rows (t = 0, 0.01, 0.02 s) and a last_good snapshot
  bool have = false;
  for (int i = 0; i < 400 && !have; ++i) {
    ::usleep(50000);
    std::ifstream f(out + "/series/inlet.csv");
    int lines = 0;
    for (std::string l; std::getline(f, l);) ++lines;
    have = lines >= 4 && fs::exists(out + "/snapshots/last_good.jesnap");
  }
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  REQUIRE(have);
  CHECK(WIFSIGNALED(st));
  CHECK(!fs::exists(out + "/summary.json"));  // it was killed before the end
  const std::string csv = slurp(out + "/series/inlet.csv");
  CHECK(csv.rfind("t_s,", 0) == 0);
  // render RUNDIR without snap_* files uses last_good.jesnap
  std::string err;
  CHECK(run("render " + out + " --field speed --out " + out + "/rerender", &err) == 0);
  CHECK(fs::exists(out + "/rerender/last_good_speed.png"));
}

TEST_CASE("no state is written after the guard has seen it go bad, the diagnosis names the fluid", "[integration]") {
  // A periodic box accelerated by a uniform body force a: u = a t exactly, so the local Mach
  // number a t sqrt(3) / c crosses the guard's 0.35 at t* = 0.35 c / (sqrt(3) a) = 0.2021 s.
  // Outputs every 0.0137 s fall between the plan's guard checks (every 200 steps = 0.02 s): the
  // output at 0.2055 s sees Ma > 0.35 and must not be written.
  std::string scene = tmpdir("accel") + ".toml";
  {
    std::ofstream f(scene);
    f << "[scene]\nname = \"accel\"\neffects = [\"fluid\"]\nduration = 0.5\n"
         "[domain]\nsize = [0.02, 0.02]\ndx = 1e-3\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1e-3\nlattice_speed = 10.0\nbody_force = [10.0, 0.0]\n"
         "[boundary]\nleft = \"periodic\"\nright = \"periodic\"\nbottom = \"periodic\"\ntop = \"periodic\"\n"
         "[output]\nevery = 0.0137\nseries = [\"mass\"]\nframes = [\"speed\"]\nframe_width = 64\nframe_height = 64\n";
  }
  std::string out = tmpdir("accel_run"), err;
  CHECK(run("run " + scene + " --out " + out + " --quiet", &err) == 3);
  const std::string summary = slurp(out + "/summary.json");
  CHECK(summary.find("\"failed_part\": \"fluid\"") != std::string::npos);
  CHECK(summary.find("\"phase\": \"run\"") != std::string::npos);
  std::ifstream csv(out + "/series/inlet.csv");
  std::string line, last;
  int rows = -1;  // header
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#') {
      last = line;
      ++rows;
    }
  const double t_last = std::atof(last.c_str());
  CHECK(t_last < 0.2021);
  CHECK(t_last > 0.18);  // 0.1918 s, the last output before t*
  int frames = 0;
  for (auto& e : fs::directory_iterator(out + "/frames"))
    if (e.path().filename().string().rfind("speed_", 0) == 0) ++frames;
  CHECK(frames == rows);  // one frame per series row: none of the bad state
  fs::remove(scene);
}

TEST_CASE("an instability while the scene is built gives a run folder and summary.json naming the phase", "[integration]") {
  // a grain launched at 20 m/s into the bottom wall during grains.settle_time: overlap > 0.5 R
  std::string scene = tmpdir("launch") + ".toml";
  {
    std::ofstream f(scene);
    f << "[scene]\nname = \"launch\"\neffects = [\"grains\", \"gravity\"]\nduration = 0.01\n"
         "[domain]\nsize = [0.02, 0.02]\ndx = 2e-4\n"
         "[[grain]]\ncenter = [0.01, 0.0015]\nradius = 1e-3\nvelocity = [0.0, -20.0]\n"
         "[grains]\nsettle_time = 0.01\n";
  }
  std::string out = tmpdir("launch_run"), err;
  // preflight refuses this impact (grain[0].velocity); lifted here to reach the settling phase
  CHECK(run("run " + scene + " --out " + out + " --quiet", &err) == 2);
  ::setenv("JETEROSION_STABILITY_MAP", "1", 1);
  CHECK(run("run " + scene + " --out " + out + " --quiet", &err) == 3);
  ::unsetenv("JETEROSION_STABILITY_MAP");
  CHECK(err.find("during grain settling") != std::string::npos);
  const std::string summary = slurp(out + "/summary.json");
  CHECK(summary.find("\"phase\": \"grain settling (grains.settle_time)\"") != std::string::npos);
  CHECK(summary.find("\"status\": \"unstable\"") != std::string::npos);
  CHECK(fs::exists(out + "/.jeterosion_run"));
  fs::remove(scene);
}

namespace {
std::string box_scene(const std::string& name) {
  // one grain in still fluid in a closed 1 cm box, dx = 0.2 mm, c = 10 m/s (dt = 2e-5 s)
  std::string scene = tmpdir(name) + ".toml";
  std::ofstream f(scene);
  f << "[scene]\nname = \"box\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.002\n"
       "[domain]\nsize = [0.01, 0.01]\ndx = 2e-4\n"
       "[fluid]\ndensity = 1000.0\nviscosity = 1e-5\nlattice_speed = 10.0\n"
       "[[grain]]\ncenter = [0.005, 0.005]\nradius = 1e-3\n[grains]\ndensity = 2500.0\n";
  return scene;
}
}  // namespace

TEST_CASE("the coupling guard reports a grain's speed in m/s at the run's dx and dt", "[integration]") {
  // issue 12 case 11: the message said "(0.5 m/s at dx = 1 m, dt = 1 s)"
  std::string scene = box_scene("guard_si"), err;
  // preflight refuses a grain faster than max_cell_fraction / 1.4; lifted here to reach the guard
  ::setenv("JETEROSION_STABILITY_MAP", "1", 1);
  CHECK(run("run " + scene + " --out " + tmpdir("guard_si_run") +
                " --quiet --set 'grain.velocity=[1.2,0.0]' --set coupling.max_cell_fraction=0.1",
            &err) == 3);
  ::unsetenv("JETEROSION_STABILITY_MAP");
  CHECK(err.find("(1 m/s at dx = 0.0002 m, dt = 2e-05 s)") != std::string::npos);
  CHECK(err.find("numerical instability (grains)") != std::string::npos);
  // a [[grain]] at 5 m/s is in the preflight Mach check: refused before anything runs
  CHECK(run("check " + scene + " --set 'grain.velocity=[5.0,0.0]'", &err) == 2);
  CHECK(err.find("[[grain]] 0") != std::string::npos);
  fs::remove(scene);
}

TEST_CASE("check's memory estimate is within 25 % of what a run allocates", "[integration]") {
  for (const std::string& scene : {kScenes + "jet_fixed_bed_ci.toml", box_scene("mem")}) {
    std::string err;
    REQUIRE(run("check " + scene, &err) == 0);
    const auto k = err.find("memory estimate (lattice, fields, links, DEM)");
    REQUIRE(k != std::string::npos);
    const double estimate = std::atof(err.c_str() + k + 46);
    std::string out = tmpdir("mem_run");
    REQUIRE(run("run " + scene + " --out " + out + " --quiet --set scene.duration=0.0005") == 0);
    const std::string js = slurp(out + "/summary.json");
    const auto t = js.find("\"total\": ", js.find("\"memory_bytes\""));
    REQUIRE(t != std::string::npos);
    const double actual = std::atof(js.c_str() + t + 9);
    CHECK(actual > 1e5);
    CHECK(estimate == Approx(actual).epsilon(0.25));
  }
}

TEST_CASE("a light grain's blow-up is not blamed on the lattice velocity alone", "[integration]") {
  // issue 12 case 12: erosion_onset with grains.density = 100 kg/m^3 (fluid 847) goes unstable
  // within a few ms. Now refused up front (below the added-mass limit, 183 kg/m^3 here); with
  // the refusal lifted the diagnosis names the grains and the density ratio
  std::string err;
  CHECK(run("check " + kScenes + "erosion_onset.toml --set grains.density=100", &err) == 2);
  CHECK(err.find("grains.density to at least 183 kg/m^3") != std::string::npos);
  // a 3 x 3 cm version of the scene (a second of wall time): unstable within 0.004 s
  ::setenv("JETEROSION_STABILITY_MAP", "1", 1);
  CHECK(run("run " + kScenes + "erosion_onset.toml --out " + tmpdir("light") +
                " --quiet --set grains.density=100 --set scene.duration=0.02 --set 'domain.size=[0.03,0.03]' "
                "--set grains.bed_height=0.008 --set inlet.center=0.015 --set analysis.jet_height=0.02",
            &err) == 3);
  ::unsetenv("JETEROSION_STABILITY_MAP");
  INFO(err);
  CHECK(err.find("numerical instability (grains)") != std::string::npos);
  CHECK(err.find("grains.density / fluid.density = 0.118") != std::string::npos);
}

TEST_CASE("a jet accepted just under the Mach limit runs to the end without the guard stopping it", "[integration]") {
  // issue 12 case 3: Ma 0.29 was accepted and stopped by the guard at local Ma 0.302. Now
  // preflight accepts up to 0.25 and the guard stops at 0.35: Ma 0.2498 (c = 4.16 m/s) runs.
  std::string err;
  CHECK(run("run " + kScenes + "free_jet_ci.toml --out " + tmpdir("mach_edge") +
                " --quiet --set fluid.lattice_speed=4.16 --set 'output.frames=[]'",
            &err) == 0);
  CHECK(run("check " + kScenes + "free_jet_ci.toml --set fluid.lattice_speed=3.58353", &err) == 2);
  CHECK(err.find("above the limit 0.25") != std::string::npos);
}

TEST_CASE("bench options out of range exit 2 at once (a zero-size box ran forever)", "[integration]") {
  std::string err;
  CHECK(run("bench --sizes 0 --only lbm", &err) == 2);
  CHECK(run("bench --only foo", &err) == 2);
  CHECK(run("bench --seconds -1", &err) == 2);
  CHECK(run("sweep " + std::string(JE_SOURCE_DIR) + "/assets/studies/tiny_ci.toml --jobs 0", &err) == 2);
  CHECK(run("render /nonexistent --every 0", &err) == 2);
}

TEST_CASE("when the grains report an instability of the fluid, the diagnosis names the fluid", "[integration]") {
  // issue 12 case 2 in small: a periodic box driven by a body force of 90 m/s^2 carries a neutral
  // grain along. The fluid passes the guard's Mach 0.35 at step ~225, between the plan's guard
  // checks (steps 199 and 399); the coupling guard sees the grain at 0.25 cells/step first (step 299).
  std::string scene = tmpdir("drag") + ".toml";
  {
    std::ofstream f(scene);
    f << "[scene]\nname = \"drag\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.1\n"
         "[domain]\nsize = [0.04, 0.04]\ndx = 1e-3\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1e-3\nlattice_speed = 10.0\nbody_force = [90.0, 0.0]\n"
         "[boundary]\nleft = \"periodic\"\nright = \"periodic\"\nbottom = \"periodic\"\ntop = \"periodic\"\n"
         "[[grain]]\ncenter = [0.02, 0.02]\nradius = 3e-3\n[grains]\ndensity = 1000.0\n"
         "[coupling]\nmax_cell_fraction = 0.25\n";
  }
  std::string out = tmpdir("drag_run"), err;
  CHECK(run("run " + scene + " --out " + out + " --quiet", &err) == 3);
  CHECK(err.find("numerical instability (fluid)") != std::string::npos);
  CHECK(err.find("reported first as a symptom by the grains: coupling: grain 0") != std::string::npos);
  CHECK(slurp(out + "/summary.json").find("\"failed_part\": \"fluid\"") != std::string::npos);
  fs::remove(scene);
}

// ---- issue 13 items 1 and 8: what the terminal says, check's counts, movie options ----
namespace {
// stdout and stderr apart (run() merges them)
int run_split(const std::string& args, std::string* out, std::string* err, const std::string& env = "") {
  static int calls = 0;
  const std::string base = (fs::temp_directory_path() / ("je_cli_split_" + std::to_string(::getpid()) + "_" +
                                                         std::to_string(calls++)))
                               .string();
  int rc = std::system((env + " " + kBin + " " + args + " > " + base + ".out 2> " + base + ".err").c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  if (out) *out = slurp(base + ".out");
  if (err) *err = slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp_file(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// one grain launched at 0.3 m/s in still water in a closed 1 cm box: it passes the onset
// threshold (0.1 D = 0.2 mm) within a few ms, far before scene.duration = 1 s
std::string launch_scene(const std::string& name) {
  std::string scene = tmpdir(name) + ".toml";
  std::ofstream f(scene);
  f << "[scene]\nname = \"launch\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 1.0\n"
       "[domain]\nsize = [0.01, 0.01]\ndx = 2e-4\n"
       "[fluid]\ndensity = 1000.0\nviscosity = 1e-5\nlattice_speed = 10.0\n"
       "[[grain]]\ncenter = [0.005, 0.005]\nradius = 1e-3\nvelocity = [0.3, 0.0]\n[grains]\ndensity = 2500.0\n"
       "[onset]\nstop_at_onset = true\n[output]\nframes = []\nevery = 0.002\n";
  return scene;
}
}  // namespace

TEST_CASE("a run stopped at onset prints the event and a results block on stdout and says why it stopped",
          "[integration]") {
  const std::string scene = launch_scene("onset_stop"), dir = tmpdir("onset_stop_run");
  std::string out, err;
  REQUIRE(run_split("run " + scene + " --out " + dir + " --threads 1", &out, &err) == 0);
  // the event line, once, with id, time, x/H and inlet velocity (0: no inlet)
  const auto ev = out.find("onset: first mover grain 0 at t = ");
  REQUIRE(ev != std::string::npos);
  CHECK(out.find("onset: first mover", ev + 1) == std::string::npos);
  CHECK(out.find("x/H = ") != std::string::npos);
  CHECK(out.find("inlet velocity U = 0.000 m/s") != std::string::npos);
  // the results block with the stop reason; tables on stdout, progress on stderr
  CHECK(out.find("results (t = ") != std::string::npos);
  CHECK(out.find("first  mover: grain 0") != std::string::npos);
  CHECK(out.find("stop reason: the first grain moved and onset.stop_at_onset = true") != std::string::npos);
  CHECK(out.find("units and stability") != std::string::npos);
  CHECK(out.find("time per stage") != std::string::npos);
  CHECK(err.find("units and stability") == std::string::npos);
  CHECK(err.find("results (") == std::string::npos);
  // the bar's last line says why it ended early; no ETA at well under 3 % of the run
  CHECK(err.find("stopped at t = ") != std::string::npos);
  CHECK(err.find("of scene.duration = 1 s): the first grain moved") != std::string::npos);
  CHECK(err.find("ETA --") != std::string::npos);
  const std::string summary = slurp_file(dir + "/summary.json");
  CHECK(summary.find("\"status\": \"stopped_at_onset\"") != std::string::npos);
  CHECK(summary.find("\"stop_reason\": \"the first grain moved") != std::string::npos);
  auto tsv = read_tsv(dir + "/results.tsv");
  CHECK(tsv["simulated_time_s"] < 0.05);  // stopped, not run to 1 s
  CHECK(tsv["onset.grain_id"] == 0);
  fs::remove_all(dir);
  fs::remove(scene);
}

TEST_CASE("check prints the grain count, the memory estimate and the domain snapping, notes are not warnings",
          "[integration]") {
  std::string out, err;
  // a generated bed: estimated from its area and sizes (nothing is deposited by check)
  REQUIRE(run_split("check " + kScenes + "erosion_onset.toml", &out, &err) == 0);
  CHECK(out.find("grains: about ") != std::string::npos);
  CHECK(err.find("warning") == std::string::npos);
  // a bed file: counted; the paper's Table 1 scene
  REQUIRE(run_split("check " + kScenes + "erosion_onset_paper.toml", &out, &err) == 0);
  CHECK(out.find("grains: 2494 (bed file ") != std::string::npos);
  CHECK(out.find("memory estimate: ") != std::string::npos);
  CHECK(out.find("whole cells") != std::string::npos);
  CHECK(out.find("note: Mach 0.104") != std::string::npos);  // Table 1's Mach: a note, once
  CHECK(err.find("warning") == std::string::npos);
  // explicit grains are counted
  const std::string scene = launch_scene("check_count");
  REQUIRE(run_split("check " + scene, &out, &err) == 0);
  CHECK(out.find("grains: 1 ([[grain]] entries)") != std::string::npos);
  CHECK(out.find("(no snapping)") != std::string::npos);
  // a domain that is not a whole number of cells: the snapping is said before the run
  REQUIRE(run_split("check " + scene + " --set 'domain.size=[0.01012, 0.01]'", &out, &err) == 0);
  CHECK(out.find("snapped to whole cells, 0.0102 x 0.01 m") != std::string::npos);
  fs::remove(scene);
}

TEST_CASE("movie takes --fps and --out, a failed movie after run --movie is an error with exit code 4",
          "[integration]") {
  const std::string scene = launch_scene("movie"), dir = tmpdir("movie_run");
  std::string out, err;
  // no ffmpeg on PATH: the run finishes and writes its outputs, then reports the movie and exits 4
  const std::string args = "run " + scene + " --out " + dir + " --quiet --threads 1 --movie --set scene.duration=0.004 "
                           "--set onset.stop_at_onset=false --set 'output.frames=[\"speed\"]' --set output.every=0.001";
  CHECK(run_split(args, &out, &err, "PATH=/nonexistent") == 4);
  CHECK(err.find("error: movie ") != std::string::npos);
  CHECK(fs::exists(dir + "/summary.json"));
  CHECK(fs::exists(dir + "/frames/speed_00000.png"));
  // movie options: out of range or an --out in a missing folder exit 2 and write nothing
  CHECK(run_split("movie " + dir + " --fps 0", &out, &err) == 2);
  CHECK(run_split("movie " + dir + " --out " + dir + "/no/such/folder/m.mp4", &out, &err) == 2);
  CHECK(err.find("--out") != std::string::npos);
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    const std::string mp4 = tmpdir("movie_out") + ".mp4";
    CHECK(run_split("movie " + dir + " --fps 5 --out " + mp4, &out, &err) == 0);
    CHECK(fs::exists(mp4));
    CHECK(!fs::exists(dir + "/speed.mp4"));
    fs::remove(mp4);
  }
  fs::remove_all(dir);
  fs::remove(scene);
}
