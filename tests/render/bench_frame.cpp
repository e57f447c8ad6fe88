// Hidden benchmark (not run by ctest): `test_render "[.bench]"` prints frame times at
// 1024x768 for a jet-like 512x256 field with 2000 grains: render only, PNG only, both.
// Also writes a sample frame to $TMPDIR/je_sample_frame.png for a visual check.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "render/frame_renderer.hpp"
#include "render/plot.hpp"
#include "render/png.hpp"
#include "render/png_queue.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je;
using namespace je::render;

namespace {
test::OwnedFrame jet_frame(int nx, int ny, int ngrains) {
  test::OwnedFrame o;
  const double lx = 0.2, ly = 0.1, dx = lx / nx;
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  o.speed.resize(n); o.pressure.resize(n); o.ux.resize(n); o.uy.resize(n);
  const double bed = 0.03;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * dx - lx / 2, y = (j + 0.5) * dx;
      const std::size_t k = static_cast<std::size_t>(j) * nx + i;
      if (y < bed) { o.speed[k] = o.pressure[k] = o.ux[k] = o.uy[k] = std::nanf(""); continue; }
      const double b = 0.004 + 0.1 * (ly - y);  // spreading jet half-width
      const double u = 1.2 * std::exp(-x * x / (b * b)) * std::sqrt(0.01 / b);
      o.uy[k] = static_cast<float>(-u);
      o.ux[k] = static_cast<float>(0.3 * u * x / b * (1 - (ly - y) / ly));
      o.speed[k] = std::hypot(o.ux[k], o.uy[k]);
      o.pressure[k] = static_cast<float>(500 * std::exp(-x * x / (4 * b * b)) * (1 - (y - bed) / ly) - 100);
    }
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> ux(0, static_cast<float>(lx)), uy(0.0f, static_cast<float>(bed));
  for (int g = 0; g < ngrains; ++g) {
    DiskDraw d{ux(rng), uy(rng), 0.0006f, g % 10 == 0 ? DiskKind::Obstacle : DiskKind::Grain,
               static_cast<float>(g % 7) * 0.01f, 0, g % 97 == 0, g % 131 == 0};
    o.disks.push_back(d);
  }
  o.nozzles.push_back({static_cast<float>(lx / 2 - 0.005), static_cast<float>(ly),
                       static_cast<float>(lx / 2 + 0.005), static_cast<float>(ly)});
  o.v.scene_name = "bench_jet";
  o.v.effects = "fluid obstacles grains gravity coupling";
  o.v.time_s = 0.42;
  o.v.inlet_velocity = 1.2;
  o.v.lx = lx; o.v.ly = ly; o.v.dx = dx; o.v.jet_axis_x = lx / 2;
  o.v.speed = {o.speed, nx, ny, "speed", "m/s"};
  o.v.pressure = {o.pressure, nx, ny, "pressure", "Pa"};
  o.v.ux = {o.ux, nx, ny, "ux", "m/s"};
  o.v.uy = {o.uy, nx, ny, "uy", "m/s"};
  o.v.disks = o.disks;
  o.v.nozzles = o.nozzles;
  return o;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST_CASE("frame timing 1024x768", "[.bench]") {
  auto o = jet_frame(512, 256, 2000);
  FrameRenderer r(1024, 768);
  FrameStyle s;
  s.field = "speed";
  s.arrows = true;
  const ColourRange cr = fix_range(o.v.speed, "speed");
  s.lo = cr.lo; s.hi = cr.hi;
  const auto dir = std::filesystem::temp_directory_path();
  Image img = r.render(o.v, s);  // warm-up (shader compile, font atlas)
  write_png((dir / "je_sample_frame.png").string(), img);
  FrameStyle sp = s; sp.field = "pressure"; sp.lo = sp.hi = 0; sp.arrows = false;
  write_png((dir / "je_sample_pressure.png").string(), r.render(o.v, sp));
  constexpr int kFrames = 40;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kFrames; ++k) img = r.render(o.v, s);
  const double render_ms = ms_since(t0) / kFrames;
  t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kFrames; ++k) write_png((dir / "je_bench.png").string(), img);
  const double png_ms = ms_since(t0) / kFrames;
  t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kFrames; ++k) write_png((dir / "je_bench.png").string(), r.render(o.v, s));
  const double both_ms = ms_since(t0) / kFrames;
  std::printf("1024x768, 512x256 field, 2000 disks, arrows: render %.1f ms, PNG %.1f ms, "
              "render+PNG %.1f ms (%.1f fps, PNG share %.0f %%), file %.2f MB\n",
              render_ms, png_ms, both_ms, 1000 / both_ms, 100 * png_ms / both_ms,
              std::filesystem::file_size(dir / "je_bench.png") / 1e6);
  double queued_ms = 0;
  {
    PngQueue q(1, 3);
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kFrames; ++k) q.push((dir / "je_bench.png").string(), r.render(o.v, s));
    q.flush();
    queued_ms = ms_since(t0) / kFrames;
  }
  std::printf("render + PngQueue(1 encoder thread): %.1f ms/frame (%.1f fps)\n", queued_ms, 1000 / queued_ms);
  std::filesystem::remove(dir / "je_bench.png");
  CHECK(img.w == 1024);
}

TEST_CASE("sample figure for a visual check", "[.bench]") {
  // Fig. 11 shape (scatter + error bars, vlines, a marked point) over a Fig. 4 shape.
  Figure fig;
  fig.w = 800;
  fig.h = 800;
  Plot top;
  top.title = "centreline decay";
  top.xlabel = "z/b (-)";
  top.ylabel = "u/U0 (-)";
  top.logx = top.logy = true;
  PlotSeries law{"2.47 (z/b)^-1/2", {}, {}, {}, PlotSeries::Dashed, 0x000000, PlotSeries::Circle, {}, {}, {}};
  PlotSeries sim{"simulation", {}, {}, {}, PlotSeries::LineMarkers, 0x1f77b4, PlotSeries::Square, {}, {}, {}};
  for (int k = 0; k <= 20; ++k) {
    const double z = std::pow(10.0, 0.1 * k);
    law.x.push_back(z); law.y.push_back(2.47 / std::sqrt(z));
    sim.x.push_back(z); sim.y.push_back(2.47 / std::sqrt(z) * (1 + 0.05 * std::sin(k)));
  }
  top.series = {law, sim};
  Plot bottom;
  bottom.title = "erosion onset";
  bottom.xlabel = "x/H (-)";
  bottom.ylabel = "U (m/s)";
  bottom.vlines = {-1, 1};
  bottom.circles = {{0.0, 2.0}};
  bottom.series = {{"runs", {-2, -1, 0, 1, 2}, {3, 2.5, 2, 2.5, 3}, {0.2, 0.2, 0.3, 0.2, 0.2},
                    PlotSeries::Markers, 0x2ca02c, PlotSeries::Diamond, {}, {}, {}}};
  fig.panels = {top, bottom};
  save_figure(fig, (std::filesystem::temp_directory_path() / "je_sample_figure.png").string());
  Figure bars;
  Plot p;
  p.title = "time per stage";
  p.ylabel = "time (ms)";
  p.categories = {"stream", "collide", "dem", "couple"};
  p.series = {{"1 thread", {0, 1, 2, 3}, {4, 8, 2, 6}, {}, PlotSeries::Bars, 0xff7f0e, PlotSeries::Square, {}, {}, {}},
              {"2 threads", {0, 1, 2, 3}, {2, 4.5, 1.5, 3.5}, {}, PlotSeries::Bars, 0x1f77b4, PlotSeries::Square, {}, {}, {}}};
  bars.panels = {p};
  save_figure(bars, (std::filesystem::temp_directory_path() / "je_sample_bars.png").string());
  CHECK(true);
}
