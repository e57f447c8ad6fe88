// `jeterosion tradeoff`: the ladder's bookkeeping (levels, snapped cell sizes, reference
// lengths, error columns, Richardson order, recommendation rule), the steady-state stop in a
// real run, and two end-to-end ladders through the real binary on small scenes (one with a
// generated bed that must be built once and read by every level).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <omp.h>
#include <unistd.h>

#include "app/sweep.hpp"
#include "app/tradeoff_ladder.hpp"
#include "sim/core/core.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

namespace fs = std::filesystem;
using namespace je::app::tradeoff;

namespace {
fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("je_tradeoff_" + std::to_string(getpid()) + "_" + name);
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

// Force-driven plane Poiseuille flow between half-way bounce-back walls, periodic in x, BGK at a
// fixed tau (lattice_speed scaled with 1/dx, diffusive scaling): the steady profile's error is
// exactly second order in dx (He, Zou, Luo & Dembo 1997, J. Stat. Phys. 87), so the mean
// speed on the channel's centre column converges as f = f_exact + C dx^2.
// H = 0.01 m, nu = 1e-6 m^2/s, tau = 0.8 (nu_lu = 0.1), g = 8e-10 m/s^2: u_max = g H^2/(8 nu)
// = 1e-4 m/s, u_mean = g H^2 / (12 nu). The run stops when steady (relative change < 1e-9 over
// 10 s; viscous time H^2/(pi^2 nu) = 10 s).
std::string poiseuille(int n, double tolerance = 1e-9, double duration = 600) {
  const double H = 0.01, dx = H / n, nu = 1e-6, dt = 0.1 * dx * dx / nu;
  std::ostringstream s;
  s.precision(17);
  s << "[scene]\nname = \"poiseuille\"\neffects = [\"fluid\"]\nduration = " << duration << "\n"
    << "[domain]\nsize = [" << H << ", " << H << "]\ndx = " << dx << "\n"
    << "[fluid]\ndensity = 1000.0\nviscosity = " << nu << "\ncollision = \"bgk\"\nlattice_speed = " << dx / dt << "\n"
    << "body_force = [8e-10, 0.0]\n"
    << "[boundary]\nleft = \"periodic\"\nright = \"periodic\"\nbottom = \"wall\"\ntop = \"wall\"\n"
    << "[analysis]\nsteady_tolerance = " << tolerance << "\nsteady_window = 10.0\n";
  return s.str();
}
}  // namespace

TEST_CASE("Tradeoff: Richardson recovers a known order and limit from a synthetic sequence", "[tradeoff]") {
  // f(h) = 3 + 0.7 h^1.5 at h = 1/40, 1/20, 1/14 (non-constant refinement ratio)
  const double h[3] = {1.0 / 40, 1.0 / 20, 1.0 / 14};
  double f[3];
  for (int k = 0; k < 3; ++k) f[k] = 3 + 0.7 * std::pow(h[k], 1.5);
  auto r = richardson(h, f);
  REQUIRE(r.ok);
  CHECK(r.order == Approx(1.5).margin(1e-9));
  CHECK(r.extrapolated == Approx(3.0).margin(1e-12));
  // oscillating and diverging sequences are refused with a reason
  double osc[3] = {1.0, 1.1, 0.95};
  CHECK_FALSE(richardson(h, osc).ok);
  CHECK(richardson(h, osc).note.find("oscillat") != std::string::npos);
  double div[3] = {1.0, 1.1, 1.15};
  CHECK_FALSE(richardson(h, div).ok);
}

TEST_CASE("Tradeoff: Richardson on a real LBM run (BGK Poiseuille, half-way walls) gives order 2",
          "[tradeoff][validation]") {
  // Reference: He et al. 1997 (second order at fixed tau). Tolerance on the order: 0.05.
  const int ns[3] = {32, 16, 8};
  double h[3], f[3];
  // a 32 x 32 lattice: one thread (OpenMP barriers would dominate on a loaded machine)
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  for (int k = 0; k < 3; ++k) {
    auto spec = je::scene::parse_scene_text(poiseuille(ns[k]), "poiseuille.toml");
    je::sim::Simulation s(spec);
    while (!s.finished()) s.step();
    s.results();
    CHECK(s.time() < spec.duration * 0.9);  // the steady stop ended it, not the duration
    h[k] = 1.0 / ns[k];
    f[k] = s.steady_quantity();
  }
  omp_set_num_threads(threads);
  auto r = richardson(h, f);
  REQUIRE(r.ok);
  CHECK(r.order == Approx(2.0).margin(0.05));
  // the extrapolation lands on the exact mean speed far closer than the finest level does
  const double exact = 8e-10 * 0.01 * 0.01 / (12 * 1e-6);
  CHECK(std::abs(r.extrapolated - exact) < 0.1 * std::abs(f[0] - exact));
}

TEST_CASE("Tradeoff: levels, snapped cell sizes and reference lengths", "[tradeoff]") {
  auto lad = default_ladder(6.5, 4);
  REQUIRE(lad.size() == 4);
  CHECK(lad[3] / lad[0] == Approx(std::pow(2.0, 1.5)));
  // erosion_onset's 0.1196 x 0.0644 m box (13:7): dx = 9.2 mm / k
  const double dx = snapped_dx(0.1196, 0.0644, 3.3e-4);
  CHECK(std::abs(0.1196 / dx - std::round(0.1196 / dx)) < 1e-6);
  CHECK(std::abs(0.0644 / dx - std::round(0.0644 / dx)) < 1e-6);
  CHECK(dx == Approx(0.0092 / 28));
  CHECK(snapped_dx(0.1196, 0.0644, 4.6e-4) == Approx(4.6e-4));
  // cylinder channel 2.2 x 0.41: D/10 exactly
  CHECK(snapped_dx(2.2, 0.41, 0.01) == Approx(0.01));
  CHECK(snapped_dx(2.2, 0.41, 0.005) == Approx(0.005));
  CHECK(snapped_dx(2.2, 0.41, 0.1 / 14.14) == Approx(0.1 / 14.14));  // 10 or 5 mm are too far: kept
  // an irrational aspect ratio keeps the target
  CHECK(snapped_dx(1.0, std::sqrt(2.0), 0.013) == Approx(0.013));

  auto jet = je::scene::parse_scene_text(poiseuille(8), "p.toml");
  CHECK(reference_length(jet, {}, {}).what == "domain height");
  auto cyl = je::scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/cylinder_benchmark.toml");
  auto rl = reference_length(cyl, {}, {0.05});
  CHECK(rl.what == "mean obstacle diameter");
  CHECK(rl.length == Approx(0.1));
  auto onset = je::scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/erosion_onset.toml");
  CHECK(reference_length(onset, {}, {}).length == Approx(3e-3));
  CHECK(reference_length(onset, {}, {}).what == "mean grain diameter");
  auto fj = je::scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/free_jet.toml");
  CHECK(reference_length(fj, {}, {}).what == "nozzle width");
}

TEST_CASE("Tradeoff: error columns against the finest level, agreement, recommendation rule", "[tradeoff]") {
  auto metrics = metrics_for({"onset.grain_id", "onset.time_s", "onset.x_over_H", "wall_time_s"});
  REQUIRE(metrics.size() == 3);
  std::vector<Variant> v(5);
  const double cells[4] = {6.5, 9.2, 13, 18.4};
  const double time[4] = {0.30, 0.28, 0.272, 0.27};
  const double wall[4] = {2, 4, 10, 30};
  const double id[4] = {258, 276, 258, 258};
  for (int k = 0; k < 4; ++k) {
    v[k].cells_per_length = cells[k];
    v[k].exit_code = 0;
    v[k].wall_s = wall[k];
    v[k].values = {{"onset.time_s", time[k]}, {"onset.grain_id", id[k]}, {"onset.x_over_H", 0.2 + 0.01 * k}};
  }
  v[4] = v[0];  // a --vary variant at the coarse level: cheaper, off by 2 %
  v[4].knob = "fluid.precision";
  v[4].value = "float";
  v[4].wall_s = 1.0;
  v[4].values["onset.time_s"] = 0.2754;
  auto a = analyse(v, metrics);
  CHECK(a.reference == 3);
  CHECK(a.err[0]["onset.time_s"] == Approx(100 * 0.03 / 0.27));
  CHECK(a.err[3]["onset.time_s"] == 0);
  CHECK(a.err[1]["onset.x_over_H"] == Approx(2.0));  // |0.21 - 0.23| x 100: absolute, in % of H
  CHECK(a.agrees[1]["onset.grain_id"] == 0);
  CHECK(a.agrees[2]["onset.grain_id"] == 1);
  // Richardson on the three finest: 0.28, 0.272, 0.27 (converging monotonically)
  CHECK(a.rich["onset.time_s"].ok);
  CHECK(a.rich["onset.time_s"].extrapolated < 0.27);
  auto rec = recommend(v, metrics, a);
  auto find = [&](const std::string& m, double tol) {
    for (auto& r : rec)
      if (r.metric == m && r.tolerance_pct == tol) return r;
    return Recommendation{};
  };
  CHECK(find("onset.time_s", 1).variant == 2);   // 0.272: 0.74 %; the float variant is 2 % off
  CHECK(find("onset.time_s", 5).variant == 4);   // cheapest within 5 %: the float variant (1 s)
  CHECK(find("onset.time_s", 10).variant == 4);
  CHECK(find("onset.grain_id", 1).variant == 4);  // same grain as the finest, cheapest
  v[4].values["onset.grain_id"] = 276;
  a = analyse(v, metrics);
  CHECK(recommend(v, metrics, a)[0].variant == 0);  // grain id: the coarse level agrees (2 s)
  // a failed variant never qualifies
  v[0].exit_code = 3;
  a = analyse(v, metrics);
  for (auto& r : recommend(v, metrics, a)) CHECK(r.variant != 0);
}

TEST_CASE("Tradeoff: --vary parsing", "[tradeoff]") {
  auto v = parse_vary("fluid.collision=bgk,trt,\"mrt\"");
  CHECK(v.key == "fluid.collision");
  REQUIRE(v.values.size() == 3);
  CHECK(v.values[2] == "\"mrt\"");
  auto l = parse_vary("fluid.body_force=[1, 0],[2, 0]");
  REQUIRE(l.values.size() == 2);
  CHECK(l.values[1] == "[2, 0]");
  CHECK_THROWS_AS(parse_vary("fluid.collision"), je::InputError);
  CHECK_THROWS_AS(parse_vary("fluid.collision=bgk,,trt"), je::InputError);
}

TEST_CASE("Tradeoff command: Poiseuille ladder through the real binary, CSV and JSON", "[tradeoff]") {
  auto d = fresh_dir("poiseuille");
  write(d / "p.toml", poiseuille(8, 1e-7));
  const std::string cmd = std::string(JE_BINARY) + " tradeoff " + (d / "p.toml").string() +
                           " --cells-per-d 8,16,24 --vary fluid.collision=trt --threads 1 --out " +
                           (d / "out").string() + " > " + (d / "log.txt").string() + " 2>&1";
  int rc = std::system(cmd.c_str());
  INFO(slurp(d / "log.txt"));
  REQUIRE(rc == 0);
  auto csv = je::io::CsvTable::read((d / "out" / "tradeoff.csv").string());
  REQUIRE(csv.rows() == 4);  // 3 levels + 1 varied
  CHECK(csv.index("wall_time_s") >= 0);
  CHECK(csv.index("steady_quantity_SI_err_rel_pct") >= 0);
  CHECK(csv.index("steady_quantity_SI_err_rel_pct_vs_richardson") >= 0);
  const int dxc = csv.index("dx_m");
  CHECK(std::stod(csv.at(0)[dxc]) == Approx(0.01 / 8));
  CHECK(std::stod(csv.at(2)[dxc]) == Approx(0.01 / 24));
  CHECK(csv.at(3)[csv.index("knob")] == "fluid.collision");
  CHECK(std::stod(csv.at(2)[csv.index("steady_quantity_SI_err_rel_pct")]) == 0);  // the finest is the reference
  auto js = slurp(d / "out" / "summary.json");
  CHECK(js.find("\"recommendation\"") != std::string::npos);
  CHECK(js.find("\"richardson\"") != std::string::npos);
  CHECK(fs::exists(d / "out" / "plots" / "pareto.png"));
  fs::remove_all(d);
}

TEST_CASE("Tradeoff command: a generated bed is built once and every level reads the same grains", "[tradeoff]") {
  auto d = fresh_dir("bed");
  write(d / "g.toml", R"([scene]
name = "tiny_bed"
effects = ["fluid", "grains", "gravity", "coupling"]
duration = 0.004
seed = 3
[domain]
size = [0.03, 0.02]
dx = 5e-4
[fluid]
density = 1000.0
viscosity = 1e-5
collision = "mrt"
lattice_speed = 10.0
[boundary]
left = "wall"
right = "wall"
bottom = "wall"
top = "outlet"
[grains]
mean_diameter = 3e-3
polydispersity = 1.2
bed_height = 0.005
density = 2500.0
kn = 1.1e5
ks = 1.1e5
restitution = 0.5
friction = 0.3
[gravity]
g = [0.0, -9.81]
[onset]
record = 2
)");
  const std::string cmd = std::string(JE_BINARY) + " tradeoff " + (d / "g.toml").string() +
                          " --cells-per-d 6,8 --threads 1 --out " + (d / "out").string() + " > " +
                          (d / "log.txt").string() + " 2>&1";
  int rc = std::system(cmd.c_str());
  INFO(slurp(d / "log.txt"));
  REQUIRE(rc == 0);
  REQUIRE(fs::exists(d / "out" / "bed.txt"));
  auto csv = je::io::CsvTable::read((d / "out" / "tradeoff.csv").string());
  REQUIRE(csv.rows() == 2);
  // both levels read the bed file and see the same grains
  std::string grains[2];
  for (int k = 0; k < 2; ++k) {
    auto case_dir = d / "out" / "cases" / csv.at(k)[0];
    auto summary = slurp(case_dir / "summary.json");
    CHECK(summary.find("grains.bed=") != std::string::npos);
    auto pos = summary.find("\"count\":");
    REQUIRE(pos != std::string::npos);
    grains[k] = summary.substr(pos, 14);
  }
  CHECK(grains[0] == grains[1]);
  CHECK(std::stod(csv.at(1)[csv.index("cells_per_reference_length")]) == Approx(8).epsilon(0.05));
  fs::remove_all(d);
}
