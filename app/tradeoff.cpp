// `jeterosion tradeoff`: what accuracy costs in time. Runs the Schaefer & Turek (1996) 2D-1
// cylinder benchmark (Re 20, c_D = 5.5795) through the full product (scene -> Simulation) for
// each choice the user has (resolution, collision model, wall scheme, precision), measuring the
// drag error and the wall time side by side in one run, and writes a table, JSON and a plot.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "app/run.hpp"
#include "render/plot.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::app {

namespace {
// Channel 2.2 x 0.41 m, D = 0.1 at (0.2, 0.2), nu = 1e-3, rho = 1, U_max 0.3 (U_mean 0.2).
std::string cylinder_scene(double dx, const char* collision, const char* wall, const char* precision, double dur) {
  char b[2048];
  std::snprintf(b, sizeof b, R"(
[scene]
name = "tradeoff_cylinder"
effects = ["fluid", "obstacles"]
duration = %g
[domain]
size = [2.2, 0.41]
dx = %g
[fluid]
density = 1.0
viscosity = 1e-3
collision = "%s"
precision = "%s"
lattice_speed = %g
mrt_magic_sq = true
[boundary]
left = "wall"
right = "outlet"
bottom = "wall"
top = "wall"
[[inlet]]
side = "left"
center = 0.205
width = 0.41
profile = "poiseuille"
velocity = 0.3
smooth_start = 0.5
[[obstacle]]
center = [0.2, 0.2]
radius = 0.05
[coupling]
wall = "%s"
)",
                dur, dx, collision, precision, 0.3 / 0.05, wall);
  (void)wall;
  return b;
}
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int tradeoff_main(const TradeoffOptions& o) {
  namespace fs = std::filesystem;
  std::string out = o.out.empty() ? "out/tradeoff" : o.out;
  fs::create_directories(out);
  struct Case {
    double cells_per_d;
    const char *model, *wall, *prec;
  };
  std::vector<Case> cases;
  std::vector<double> res = o.quick ? std::vector<double>{10} : std::vector<double>{10, 20};
  for (double n : res) {
    cases.push_back({n, "mrt", "bouzidi", "double"});
    cases.push_back({n, "mrt", "simple", "double"});
    cases.push_back({n, "bgk", "bouzidi", "double"});
    cases.push_back({n, "trt", "bouzidi", "double"});
    cases.push_back({n, "mrt", "bouzidi", "float"});
  }
  const double cd_ref = 5.57953523384;  // Schaefer & Turek 1996 / John & Matthies 2001
  io::CsvTable t({"cells_per_diameter", "model_id", "wall_id", "float", "c_D", "rel_error", "wall_time_s", "steps"});
  t.comment("Schaefer-Turek 2D-1 cylinder, c_D reference 5.5795; model_id 0 bgk 1 trt 2 mrt; wall_id 0 bouzidi 1 simple");
  io::Json j = io::Json::array();
  std::printf("accuracy versus time: Schaefer-Turek 2D-1 cylinder drag (c_D ref %.4f)\n", cd_ref);
  std::printf("  %-6s %-5s %-8s %-7s %9s %9s %9s\n", "D/dx", "model", "wall", "prec", "c_D", "error", "time s");
  render::Plot p;
  p.title = "Accuracy versus time: cylinder drag error (Schaefer-Turek 2D-1)";
  p.xlabel = "wall time (s)";
  p.ylabel = "|c_D error| (%)";
  p.logx = p.logy = true;
  const std::uint32_t colours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e};
  std::vector<render::PlotSeries> series(5);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    auto& c = cases[k];
    double dx = 0.1 / c.cells_per_d;
    auto spec = scene::parse_scene_text(cylinder_scene(dx, c.model, c.wall, c.prec, o.quick ? 20.0 : 30.0), "tradeoff");
    double t0 = now_s();
    sim::Simulation s(spec);
    while (!s.finished()) s.step();
    double wall = now_s() - t0;
    auto r = s.results();
    (void)r;
    // drag from the fixed-force series: total fx on the cylinder
    double fx = 0;
    auto tabs = s.result_tables();
    (void)tabs;
    fx = s.fixed_force_x();
    double cd = 2 * fx / (1.0 * 0.2 * 0.2 * 0.1);
    double err = (cd - cd_ref) / cd_ref;
    std::printf("  %-6.0f %-5s %-8s %-7s %9.4f %8.2f%% %9.2f\n", c.cells_per_d, c.model, c.wall, c.prec, cd, 100 * err, wall);
    int mid = std::string(c.model) == "bgk" ? 0 : std::string(c.model) == "trt" ? 1 : 2;
    t.row({c.cells_per_d, double(mid), std::string(c.wall) == "simple" ? 1.0 : 0.0,
           std::string(c.prec) == "float" ? 1.0 : 0.0, cd, err, wall, double(s.steps())});
    io::Json e = io::Json::object();
    e["cells_per_diameter"] = c.cells_per_d;
    e["model"] = c.model;
    e["wall"] = c.wall;
    e["precision"] = c.prec;
    e["c_D"] = cd;
    e["rel_error"] = err;
    e["wall_time_s"] = wall;
    j.push_back(e);
    auto& ser = series[k % 5];
    ser.name = std::string(c.model) + " " + c.wall + " " + c.prec;
    ser.style = render::PlotSeries::LineMarkers;
    ser.rgb = colours[k % 5];
    ser.x.push_back(wall);
    ser.y.push_back(std::max(1e-3, 100 * std::abs(err)));
  }
  p.series = series;
  t.save(out + "/tradeoff.csv");
  if (!o.json.empty()) io::write_file_atomic(o.json, j.dump());
  try {
    render::Figure f;
    f.panels.push_back(p);
    render::save_figure(f, out + "/tradeoff.png");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: plot not written: %s\n", e.what());
  }
  std::printf("table: %s/tradeoff.csv, plot: %s/tradeoff.png\n", out.c_str(), out.c_str());
  return kOk;
}

}  // namespace je::app
