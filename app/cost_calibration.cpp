// Cost model calibration: each coefficient measured on this machine from the step plan's own
// stage timers (see cost_model.hpp), written to the calibration file.
#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cost_model.hpp"
#include "app/cost_model_detail.hpp"
#include "render/frame_renderer.hpp"
#include "sim/dem/bed.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

namespace fs = std::filesystem;

namespace je::app {

using namespace cost_detail;

// ---------------------------------------------------------------------------------------
// [SECTION] Calibration: each coefficient from the step plan's own stage timers.
// ---------------------------------------------------------------------------------------
namespace {
std::string box_scene(const char* model, const char* prec, double duration, const std::string& extra,
                      const char* effects) {
  char b[1024];
  std::snprintf(b, sizeof b, R"([scene]
name = "cost_calibration"
effects = [%s]
duration = %g
[domain]
size = [0.12, 0.06]
dx = 3e-4
[fluid]
density = 1000.0
viscosity = 1e-4
collision = "%s"
precision = "%s"
lattice_speed = 10.0
[boundary]
left = "outlet"
right = "outlet"
bottom = "wall"
top = "wall"
[[inlet]]
side = "top"
center = 0.06
width = 0.005
profile = "poiseuille"
velocity = 0.3
)",
                effects, duration, model, prec);
  return b + extra;
}
double stage_sum(const sim::Simulation& s, std::initializer_list<const char*> names) {
  double t = 0;
  for (auto& st : s.plan().stages())
    for (auto* n : names)
      if (st.name == n) t += st.seconds;
  return t;
}
// Runs `spec` to its end `reps` times; the best (least load-disturbed) seconds per step of the
// named stages, with the run's lattice cells and grain count.
struct PerStep {
  double seconds = HUGE_VAL, cells = 0, grains = 0;
};
PerStep best_per_step(const scene::SceneSpec& spec, int reps, std::initializer_list<const char*> stages) {
  PerStep b;
  for (int rep = 0; rep < reps; ++rep) {
    sim::Simulation s(spec);
    while (!s.finished()) s.step();
    b.seconds = std::min(b.seconds, stage_sum(s, stages) / double(s.steps()));
    b.cells = double(s.cells());
    b.grains = double(s.grain_count());
  }
  return b;
}
}  // namespace

CostCoefficients calibrate_cost_model(bool quick) {
  const int threads = omp_get_max_threads();
  CostCoefficients c = default_coefficients(2);
  c.threads = threads;
  const double dur = quick ? 0.004 : 0.015;  // 133 or 500 steps at dt = 3e-5 s
  const int reps = quick ? 1 : 3;
  std::printf("cost model calibration (%d threads; 400 x 200 cells)\n", threads);
  // fluid: c_cell per model and precision (stream_collide + boundary + guard)
  for (int m = 0; m < 3; ++m)
    for (int p = 0; p < 2; ++p) {
      auto spec = scene::parse_scene_text(box_scene(kModels[m], kPrecisions[p], dur, "", "\"fluid\""), "calibration");
      const PerStep b = best_per_step(spec, reps, {"lbm.stream_collide", "lbm.boundary", "probe.guard"});
      c.c_cell[cell_key(m, p)] = b.seconds / b.cells;
      std::printf("  %-12s %.3g s per cell-step (%.1f MLUPS)\n", cell_key(m, p).c_str(), c.c_cell[cell_key(m, p)],
                  1e-6 / c.c_cell[cell_key(m, p)]);
    }
  // Link stages: t/step = c_*_step + link cells * c_* * m, the line through two scenes that differ
  // only in their disk count, so a stage's per-step cost (fork/join, bookkeeping) is not folded
  // into the per-link one (measured 2-3 us per step, 2 threads: small next to the links).
  // fixed disks: 1 and 2 rows of 20 obstacles of radius 2 mm
  {
    auto fixed = [&](int rows) {
      std::string ob;
      for (int i = 0; i < 20; ++i)
        for (int k = 0; k < rows; ++k) {
          char e[128];
          std::snprintf(e, sizeof e, "[[obstacle]]\ncenter = [%g, %g]\nradius = 0.002\n", 0.004 + 0.0058 * i,
                        0.003 + 0.005 * k);
          ob += e;
        }
      auto spec =
          scene::parse_scene_text(box_scene("mrt", "double", dur, ob, "\"fluid\", \"obstacles\""), "calibration");
      const double links = perimeter_cells(sim::load_fixed_disks(spec).rh, spec.dx);
      const PerStep b = best_per_step(spec, reps, {"coupling.fixed_links"});
      return std::array<double, 3>{links, b.seconds, link_memory_factor(b.cells * 2 * 9 * 8)};
    };
    const auto f1 = fixed(1), f2 = fixed(2);
    c.c_fixed = std::max(0.0, (f2[1] - f1[1]) / (f2[0] - f1[0]) / f2[2]);
    c.c_fixed_step = std::max(0.0, f1[1] - f1[0] * c.c_fixed * f1[2]);
    std::printf("  fixed links  %.3g s per link-cell-step + %.3g s per step\n", c.c_fixed, c.c_fixed_step);
  }
  // coupled grains: 1 and 2 rows of 38 grains (D 3 mm) resting on the bottom wall
  {
    auto coupled = [&](int rows) {
      std::string gr = "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
                       "[gravity]\ng = [0.0, -9.81]\n[coupling]\nwall = \"bouzidi\"\nmax_subcycles = 2\n";
      for (int i = 0; i < 38; ++i)
        for (int k = 0; k < rows; ++k) {
          char e[160];
          std::snprintf(e, sizeof e, "[[grain]]\ncenter = [%g, %g]\nradius = 0.0015\n",
                        0.0025 + 0.00305 * i + 0.0015 * k, 0.0015 + 0.0026 * k);
          gr += e;
        }
      auto spec = scene::parse_scene_text(
          box_scene("mrt", "double", dur, gr, "\"fluid\", \"grains\", \"gravity\", \"coupling\""), "calibration");
      const double links = perimeter_cells(sim::load_grains(spec).rh, spec.dx);
      double best = HUGE_VAL, dem = HUGE_VAL, m = 1;
      for (int rep = 0; rep < reps; ++rep) {
        sim::Simulation s(spec);
        while (!s.finished()) s.step();
        const double n = double(s.grain_count()), steps = double(s.steps()), sub = s.plan().subcycles();
        m = link_memory_factor(double(s.cells()) * 2 * 9 * 8);
        best = std::min(best, stage_sum(s, {"coupling.grain_links", "coupling.solid_map"}) / steps);
        dem = std::min(dem, stage_sum(s, {"dem.body_force", "dem.neighbours", "dem.contacts", "dem.integrate",
                                          "probe.onset"}) / (steps * sub * n));
      }
      return std::array<double, 4>{links, best, m, dem};
    };
    const auto g1 = coupled(1), g2 = coupled(2);
    c.c_moving = std::max(0.0, (g2[1] - g1[1]) / (g2[0] - g1[0]) / g2[2]);
    c.c_moving_step = std::max(0.0, g1[1] - g1[0] * c.c_moving * g1[2]);
    c.c_grain = g2[3];
    std::printf("  moving links %.3g s per link-cell-step + %.3g s per step; DEM %.3g s per grain-substep\n",
                c.c_moving, c.c_moving_step, c.c_grain);
  }
  // dry DEM (settling, grains-only scenes): t/step = c_dem_step + grains * c_grain_dry, from 2 and
  // from 4 rows of 38 grains resting on the floor (the two-point fit of that line)
  {
    auto dry = [&](int rows) {
      std::string t = "[scene]\nname = \"cost_calibration\"\neffects = [\"grains\", \"gravity\"]\n";
      t += std::string("duration = ") + (quick ? "0.02" : "0.1") + "\n[domain]\nsize = [0.12, 0.06]\ndx = 1e-3\n";
      t += "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n";
      t += "[gravity]\ng = [0.0, -9.81]\n";
      const int per_row = rows == 0 ? 2 : 38;
      for (int k = 0; k < std::max(rows, 1); ++k)
        for (int i = 0; i < per_row; ++i) {
          char e[128];
          std::snprintf(e, sizeof e, "[[grain]]\ncenter = [%g, %g]\nradius = 0.0015\n",
                        0.0025 + 0.00305 * i + 0.0015 * (k % 2), 0.0015 + 0.0026 * k);
          t += e;
        }
      auto spec = scene::parse_scene_text(t, "calibration");
      const PerStep b = best_per_step(spec, reps, {"dem.body_force", "dem.neighbours", "dem.contacts", "dem.integrate"});
      return std::pair{b.grains, b.seconds};
    };
    const auto [n0, t0] = dry(0);
    const auto [n1, t1] = dry(4);
    c.c_grain_dry = std::max(0.0, (t1 - t0) / (n1 - n0));
    c.c_dem_step = std::max(0.0, t0 - n0 * c.c_grain_dry);
    std::printf("  dry DEM      %.3g s per grain-step + %.3g s per step\n", c.c_grain_dry, c.c_dem_step);
  }
  // generated bed: deposition of a small Table-1 bed
  {
    dem::BedSpec b;
    b.width = 0.06;
    b.height = quick ? 0.008 : 0.015;
    b.mean_diameter = 3e-3;
    b.polydispersity = 1.5;
    b.density = 2230;
    b.contact.kn = 1.1e5;
    b.contact.ks = 1.1e5;
    b.contact.mu = 0.3;
    b.settle_speed_fraction = 0.02;
    b.max_time = 20;
    b.seed = 2;
    double t0 = now_s();
    auto bed = dem::build_bed(b);
    c.c_bed_grain = (now_s() - t0) / double(std::max<std::size_t>(1, bed.disks.size()));
    std::printf("  bed          %.3g s per generated grain (%zu grains)\n", c.c_bed_grain, bed.disks.size());
  }
  // frames: derived fields and one 1024 x 768 speed frame
  try {
    auto spec = scene::parse_scene_text(box_scene("mrt", "double", dur, "", "\"fluid\""), "calibration");
    sim::Simulation s(spec);
    for (int i = 0; i < 10; ++i) s.step();
    double t0 = now_s();
    for (int i = 0; i < 3; ++i) {
      s.step();
      s.compute_fields();
    }
    c.c_field = (now_s() - t0) / 3 / double(s.cells());
    render::FrameRenderer r(1024, 768);
    render::FrameStyle st;
    st.lo = 0;
    st.hi = 0.3f;
    auto v = s.view();
    r.render(v, st);  // warm-up (fonts, GL state): not timed
    t0 = now_s();
    for (int i = 0; i < 3; ++i) r.render(v, st);
    c.c_pixel = (now_s() - t0) / 3 / (1024.0 * 768.0);
    std::printf("  frames       %.3g s per cell (fields), %.3g s per pixel (render)\n", c.c_field, c.c_pixel);
  } catch (const std::exception& e) {
    std::printf("  frames       not measured (%s); built-in values kept\n", e.what());
  }
  // write: keep the other thread counts' blocks
  const std::string path = cost_model_path();
  if (!path.empty()) {
    std::string old = fs::exists(path) ? read_text(path) : "";
    io::Json j = io::Json::object();
    j["about"] = "jeterosion cost model coefficients (app/cost_model.hpp), written by `jeterosion bench`";
    for (int t = 1; t <= 256; ++t) {
      if (t == threads) {
        j["threads"][std::to_string(t)] = to_json(c);
        continue;
      }
      CostCoefficients o = default_coefficients(2);
      if (!old.empty() && parse_block(old, t, o)) j["threads"][std::to_string(t)] = to_json(o);
    }
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    io::write_file_atomic(path, io::to_text(j));
    std::printf("  written to %s\n", path.c_str());
  }
  return c;
}

}  // namespace je::app
