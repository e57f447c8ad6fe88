// Plot pixel tests: the known series y = x on [0, 1] lands on the diagonal of the axes
// box, ticks sit at their data positions, labels and legends put ink where expected.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "render/plot.hpp"
#include "render/png.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je;
using namespace je::render;
using je::render::test::channel_diff;

namespace {
int dark_pixels(const Image& img, PixelRect r) {
  int n = 0;
  for (int y = std::max(0, static_cast<int>(r.y)); y < std::min(img.h, static_cast<int>(r.y + r.h)); ++y)
    for (int x = std::max(0, static_cast<int>(r.x)); x < std::min(img.w, static_cast<int>(r.x + r.w)); ++x) {
      const Rgb c = img.at(x, y);
      n += c.r < 120 && c.g < 120 && c.b < 120;
    }
  return n;
}
// any pixel within +-r of (x, y) within tol of want (anti-aliased thin lines)
bool near(const Image& img, float x, float y, Rgb want, int tol, int r = 1) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (channel_diff(img.at(static_cast<int>(x) + dx, static_cast<int>(y) + dy), want) <= tol) return true;
  return false;
}
}  // namespace

TEST_CASE("plot of y = x: curve and ticks at the expected pixels", "[unit]") {
  Figure fig;
  fig.w = 600;
  fig.h = 500;
  Plot p;
  p.title = "identity";
  p.xlabel = "x (m)";
  p.ylabel = "y (m)";
  p.xmin = 0; p.xmax = 1; p.ymin = 0; p.ymax = 1;
  PlotSeries s;
  s.name = "y = x";
  s.rgb = 0xd62728;
  for (int k = 0; k <= 50; ++k) { s.x.push_back(k / 50.0); s.y.push_back(k / 50.0); }
  p.series.push_back(s);
  p.legend = false;
  fig.panels.push_back(p);
  const Image img = render_figure(fig);
  const PanelGeometry g = figure_layout(fig)[0];
  REQUIRE(img.w == 600);
  // the curve (2 px wide, anti-aliased) passes through the pixel of (t, t)
  const Rgb red{0xd6, 0x27, 0x28};
  int on = 0;
  for (double t : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const int x = static_cast<int>(g.to_px_x(t)), y = static_cast<int>(g.to_px_y(t));
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy) hit = channel_diff(img.at(x, y + dy), red) <= 40;
    on += hit;
    // and not through (t, t - 0.2): that pixel is white or light grid
    if (t > 0.25) {
      const Rgb off = img.at(x, static_cast<int>(g.to_px_y(t - 0.2)) + 3);
      CHECK(off.r > 200);
      CHECK(off.g > 200);
    }
  }
  CHECK(on == 5);
  // ticks at 0, 0.2, ..., 1: a dark tick mark 1..4 px below the box at each, none between
  for (double t : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) {
    const float x = g.to_px_x(t);
    CHECK(dark_pixels(img, PixelRect{x - 1, g.area.y + g.area.h + 2, 3, 3}) >= 2);
    CHECK(dark_pixels(img, PixelRect{g.area.x - 5, g.to_px_y(t) - 1, 3, 3}) >= 2);
  }
  CHECK(dark_pixels(img, PixelRect{g.to_px_x(0.1) - 1, g.area.y + g.area.h + 2, 3, 3}) == 0);
  // tick labels under the axis, title above, rotated y label left of the tick labels
  CHECK(dark_pixels(img, PixelRect{g.to_px_x(0.4) - 12, g.area.y + g.area.h + 7, 24, 16}) > 10);
  CHECK(dark_pixels(img, PixelRect{g.area.x, 0, g.area.w, g.area.y - 4}) > 40);
  CHECK(dark_pixels(img, PixelRect{0, g.area.y + g.area.h / 2 - 30, 24, 60}) > 20);
}

TEST_CASE("log axes, error bars, vlines, circles, legend, stacked panels", "[unit]") {
  // Centreline decay u/U0 = 2.47 (z/b0)^-1/2 style data on log-log (Fig. 4 shape) over
  // a scatter with error bars in a second panel (Fig. 11 shape).
  Figure fig;
  fig.w = 800;
  fig.h = 800;
  Plot top;
  top.title = "decay";
  top.xlabel = "z/b (-)";
  top.ylabel = "u/U0 (-)";
  top.logx = top.logy = true;
  PlotSeries law{"law", {}, {}, {}, PlotSeries::Dashed, 0x000000, PlotSeries::Circle, {}, {}, {}};
  PlotSeries sim{"sim", {}, {}, {}, PlotSeries::Markers, 0x1f77b4, PlotSeries::Square, {}, {}, {}};
  for (int k = 0; k <= 20; ++k) {
    const double z = std::pow(10.0, 0.1 * k);
    law.x.push_back(z); law.y.push_back(2.47 / std::sqrt(z));
    sim.x.push_back(z); sim.y.push_back(2.47 / std::sqrt(z) * 1.02);
  }
  top.series = {law, sim};
  Plot bottom;
  bottom.title = "onset";
  bottom.xlabel = "x/H (-)";
  bottom.ylabel = "U (m/s)";
  bottom.vlines = {-1, 1};
  bottom.circles = {{0.0, 2.0}};
  PlotSeries sc{"runs", {-2, -1, 0, 1, 2}, {3, 2.5, 2, 2.5, 3}, {0.2, 0.2, 0.3, 0.2, 0.2},
                PlotSeries::Markers, 0x2ca02c, PlotSeries::Diamond, {}, {}, {}};
  bottom.series = {sc};
  fig.panels = {top, bottom};
  const Image img = render_figure(fig);
  const auto geo = figure_layout(fig);
  REQUIRE(geo.size() == 2);
  CHECK(geo[0].area.y + geo[0].area.h < geo[1].area.y);  // stacked, no overlap
  CHECK(geo[0].area.x == geo[1].area.x);                // shared width
  CHECK(geo[0].area.w == geo[1].area.w);
  // log axes: x0 <= 1 and x1 >= 100 (auto range covers the data)
  CHECK(geo[0].x0 <= 1.0);
  CHECK(geo[0].x1 >= 100.0);
  // a square marker of the sim series sits at (10, 2.47/sqrt(10)*1.02)
  const Rgb blue{0x1f, 0x77, 0xb4};
  CHECK(channel_diff(img.at(static_cast<int>(geo[0].to_px_x(10)), static_cast<int>(geo[0].to_px_y(2.47 / std::sqrt(10.0) * 1.02))), blue) <= 30);
  // the error bar of the point (-2, 3 +- 0.2): green pixels at y = 3.15 (the legend covers x = 2)
  const Rgb green{0x2c, 0xa0, 0x2c};
  CHECK(near(img, geo[1].to_px_x(-2), geo[1].to_px_y(3.15), green, 90));
  CHECK_FALSE(near(img, geo[1].to_px_x(-2), geo[1].to_px_y(3.3), green, 90));  // beyond the bar
  // vline at x = 1: grey dashes (some of the column is grey)
  int grey = 0;
  const int vx = static_cast<int>(geo[1].to_px_x(1.0));
  for (int y = static_cast<int>(geo[1].area.y); y < static_cast<int>(geo[1].area.y + geo[1].area.h); ++y) {
    const Rgb c = std::min(img.at(vx, y), img.at(vx + 1, y), [](Rgb a, Rgb b) { return a.r < b.r; });
    grey += c.r < 190 && std::abs(c.r - c.g) < 10;
  }
  CHECK(grey > 0.3 * geo[1].area.h);
  // red circle of radius 8 px around (0, 2)
  const Rgb red{230, 20, 20};
  CHECK(near(img, geo[1].to_px_x(0.0) + 8, geo[1].to_px_y(2.0), red, 50));
  CHECK(near(img, geo[1].to_px_x(0.0), geo[1].to_px_y(2.0) - 8, red, 50));
  // legend box top-right of the top panel has ink (entries "law", "sim")
  CHECK(dark_pixels(img, PixelRect{geo[0].area.x + geo[0].area.w - 120, geo[0].area.y + 8, 112, 50}) > 20);
}

TEST_CASE("a second, outer error bar: wider and lighter, dashed where a bound, open markers, caption notes", "[unit]") {
  // Fig. 11 shape with a resolution error per point: points at x = 1, 2, 3 with +- 0.1 (seeds)
  // and +- 0.5 (resolution); point 2's outer bar dashed (a bound), point 3 without one, open
  Figure fig;
  fig.w = 700;
  fig.h = 600;
  Plot p;
  p.title = "critical velocity";
  p.xlabel = "D (mm)";
  p.ylabel = "U (m/s)";
  p.xmin = 0; p.xmax = 4; p.ymin = 0; p.ymax = 4;
  p.legend = false;
  PlotSeries s{"", {1, 2, 3}, {2, 2, 2}, {0.1, 0.1, 0.1}, PlotSeries::Markers, 0x1f77b4, PlotSeries::Square, {}, {}, {}};
  s.yerr_outer = {0.5, 0.5, std::nan("")};
  s.outer_dashed = {false, true, false};
  s.hollow = {false, false, true};
  p.series.push_back(s);
  p.notes = {"Thin dark bars: +- 1 sd over seeds. Wide light bars: +- the resolution error x the mean.",
             "second note line"};
  fig.panels.push_back(p);
  const Image img = render_figure(fig);
  const PanelGeometry g = figure_layout(fig)[0];
  const Rgb blue{0x1f, 0x77, 0xb4};
  const Rgb light{static_cast<std::uint8_t>(255 - 0.4 * (255 - 0x1f)), static_cast<std::uint8_t>(255 - 0.4 * (255 - 0x77)),
                  static_cast<std::uint8_t>(255 - 0.4 * (255 - 0xb4))};  // the series colour at 40 % on white
  auto px = [&](double x) { return g.to_px_x(x); };
  auto py = [&](double y) { return g.to_px_y(y); };
  // point 1: dark inner bar at 2.05, the light outer bar beyond it (2.3, 2 px off the centre line:
  // the outer bar is 6 px wide, the inner 1.5 px), nothing beyond the outer caps (2.7)
  CHECK(near(img, px(1), py(2.05), blue, 60));
  CHECK(channel_diff(img.at(static_cast<int>(px(1)) + 2, static_cast<int>(py(2.3))), light) <= 12);
  CHECK(channel_diff(img.at(static_cast<int>(px(1)) + 8, static_cast<int>(py(2.5))), light) <= 40);  // wide cap
  CHECK(img.at(static_cast<int>(px(1)) + 2, static_cast<int>(py(2.7))).r > 240);
  // point 2: the dashed outer bar has gaps along it, the solid one none
  int gaps1 = 0, gaps2 = 0;
  for (int y = static_cast<int>(py(2.45)); y <= static_cast<int>(py(2.15)); ++y) {
    gaps1 += img.at(static_cast<int>(px(1)) + 2, y).r > 240;
    gaps2 += img.at(static_cast<int>(px(2)) + 2, y).r > 240;
  }
  CHECK(gaps1 == 0);
  CHECK(gaps2 > 3);
  // point 3: no outer bar; its marker open (white centre, blue rim), point 1's filled
  CHECK(img.at(static_cast<int>(px(3)) + 2, static_cast<int>(py(2.3))).r > 240);
  CHECK(channel_diff(img.at(static_cast<int>(px(1)), static_cast<int>(py(2))), blue) <= 30);
  const Rgb c3 = img.at(static_cast<int>(px(3)) + 2, static_cast<int>(py(2)) - 1);
  CHECK((c3.r > 230 && c3.g > 230 && c3.b > 230));
  CHECK(near(img, px(3) + 4, py(2), blue, 60, 1));
  // the notes: two lines under the x label, reported as note boxes, overlapping nothing
  std::vector<TextBox> notes, others;
  for (auto& t : figure_text(fig)) (t.kind == TextBox::Note ? notes : others).push_back(t);
  REQUIRE(notes.size() == 2);
  for (auto& n : notes) {
    CHECK(n.box.y > g.area.y + g.area.h);
    CHECK(n.box.y + n.box.h <= fig.h);
    for (auto& o : others)
      CHECK_FALSE((n.box.x < o.box.x + o.box.w && o.box.x < n.box.x + n.box.w && n.box.y < o.box.y + o.box.h &&
                   o.box.y < n.box.y + n.box.h));
    CHECK(dark_pixels(img, n.box) > 10);
  }
  // a wrong length is refused like yerr's
  Figure bad = fig;
  bad.panels[0].series[0].yerr_outer = {0.5};
  CHECK_THROWS_AS(render_figure(bad), je::InputError);
}

TEST_CASE("bars with category labels (per-stage time breakdown)", "[unit]") {
  Figure fig;
  fig.w = 700;
  fig.h = 400;
  Plot p;
  p.title = "time per stage";
  p.ylabel = "time (ms)";
  p.categories = {"stream", "collide", "dem", "couple"};
  p.series.push_back({"ms", {0, 1, 2, 3}, {4, 8, 2, 6}, {}, PlotSeries::Bars, 0xff7f0e, PlotSeries::Square, {}, {}, {}});
  fig.panels.push_back(p);
  const Image img = render_figure(fig);
  const PanelGeometry g = figure_layout(fig)[0];
  const Rgb orange{0xff, 0x7f, 0x0e};
  // bar k is filled from 0 up to its value, empty above
  for (int k = 0; k < 4; ++k) {
    const double v = p.series[0].y[k];
    const int x = static_cast<int>(g.to_px_x(k));
    CHECK(channel_diff(img.at(x, static_cast<int>(g.to_px_y(0.5 * v))), orange) <= 2);
    CHECK(channel_diff(img.at(x, static_cast<int>(g.to_px_y(v)) - 4), orange) > 100);
  }
  CHECK(g.y0 <= 0.0);
  // category labels under each bar
  CHECK(dark_pixels(img, PixelRect{g.to_px_x(1) - 25, g.area.y + g.area.h + 6, 50, 18}) > 15);
}

TEST_CASE("figure input errors", "[unit]") {
  Figure fig;
  CHECK_THROWS_AS(render_figure(fig), je::InputError);
  Plot p;
  p.series.push_back({"bad", {0, 1}, {0}, {}, PlotSeries::Line, 0, PlotSeries::Circle, {}, {}, {}});
  fig.panels.push_back(p);
  CHECK_THROWS_AS(render_figure(fig), je::InputError);
}

TEST_CASE("save_figure writes a PNG", "[unit]") {
  Figure fig;
  Plot p;
  p.series.push_back({"a", {0, 1, 2}, {1, 0, 1}, {}, PlotSeries::LineMarkers, 0x9467bd, PlotSeries::Triangle, {}, {}, {}});
  fig.panels.push_back(p);
  auto path = test::temp_dir("je_test_fig");
  path += ".png";
  save_figure(fig, path.string());
  const Image back = read_png(path.string());
  CHECK(back.w == fig.w);
  CHECK(back.h == fig.h);
  std::filesystem::remove(path);
}
