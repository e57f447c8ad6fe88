// Plot layout: no text overlaps other text or enters an axes box (the legend, which sits
// inside the axes on purpose, excepted from the latter), every text stays inside the figure,
// and tick labels carry the digits their steps need. Checked on figures shaped like the
// ones the app draws: long stage names as horizontal bars, long metric labels, a legend too
// wide for its axes, stacked panels, log axes, many categories, grouped error bars.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "render/plot.hpp"
#include "render/ticks.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je;
using namespace je::render;

namespace {
bool overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}
std::string describe(const TextBox& t) {
  std::ostringstream o;
  o << "panel " << t.panel << " kind " << t.kind << " '" << t.text << "' at (" << t.box.x << ", " << t.box.y << ") "
    << t.box.w << " x " << t.box.h;
  return o.str();
}
// Every check of the layout contract; returns the number of violations (each INFO'd).
int violations(const Figure& f) {
  const std::vector<TextBox> boxes = figure_text(f);
  const std::vector<PanelGeometry> geo = figure_layout(f);
  int bad = 0;
  for (const TextBox& t : boxes) {
    if (!(t.box.w > 0 && t.box.h > 0)) { UNSCOPED_INFO("empty box: " << describe(t)); ++bad; }
    if (t.box.x < 0 || t.box.y < 0 || t.box.x + t.box.w > f.w || t.box.y + t.box.h > f.h) {
      UNSCOPED_INFO("outside the figure: " << describe(t));
      ++bad;
    }
    if (t.kind != TextBox::Legend)
      for (const PanelGeometry& g : geo)
        if (overlap(t.box, g.area)) { UNSCOPED_INFO("enters an axes box: " << describe(t)); ++bad; }
  }
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      if (overlap(boxes[a].box, boxes[b].box)) {
        UNSCOPED_INFO("overlap: " << describe(boxes[a]) << "  /  " << describe(boxes[b]));
        ++bad;
      }
  return bad;
}
PlotSeries series(std::string name, std::vector<double> x, std::vector<double> y, PlotSeries::Style st = PlotSeries::Line) {
  PlotSeries s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = st;
  return s;
}
}  // namespace

TEST_CASE("the overlap check itself catches overlaps", "[unit]") {
  // a y label longer than the panel is tall must collide with something: the check is live
  Figure f;
  f.w = 400;
  f.h = 160;
  Plot p;
  p.ylabel = "a very long y label that cannot fit beside such a flat panel at all";
  p.xlabel = "x (m)";
  p.title = "flat";
  p.series.push_back(series("", {0, 1}, {0, 1}));
  f.panels.push_back(p);
  CHECK(violations(f) > 0);
}

TEST_CASE("time breakdown: horizontal bars with long stage names, no overlaps", "[unit]") {
  Figure f;
  f.w = 1000;
  f.h = 440;
  Plot p;
  p.title = "Wall time per stage: erosion_onset_with_a_long_scene_name";
  p.xlabel = "wall time (s)";
  p.horizontal = true;
  p.legend = false;
  p.categories = {"lbm.boundary", "coupling.fixed_links", "coupling.grain_links", "lbm.stream_collide", "dem.body_force",
                  "dem.neighbours", "dem.contacts", "dem.integrate", "coupling.solid_map", "output.frames"};
  PlotSeries b = series("", {}, {}, PlotSeries::Bars);
  for (std::size_t k = 0; k < p.categories.size(); ++k) {
    b.x.push_back(double(k));
    b.y.push_back(0.013 * (k + 1) * (k % 3 + 1));
  }
  p.series.push_back(b);
  f.panels.push_back(p);
  CHECK(violations(f) == 0);
  // each stage name is a y tick label, first stage on top; the bars run along x from 0
  const auto boxes = figure_text(f);
  std::vector<TextBox> ylab;
  for (auto& t : boxes)
    if (t.kind == TextBox::YTick) ylab.push_back(t);
  REQUIRE(ylab.size() == p.categories.size());
  CHECK(ylab.front().text == "lbm.boundary");
  CHECK(ylab.front().box.y < ylab.back().box.y);
  const PanelGeometry g = figure_layout(f)[0];
  CHECK(g.x0 == 0);
  const Image img = render_figure(f);
  const Rgb bar{0x1f, 0x77, 0xb4};
  // row 0's bar (0.013 s) ends where its value is; row 9 (0.13 * 1 ... ) is longer
  const int y0 = static_cast<int>(g.to_px_y(p.categories.size() - 1.0));
  CHECK(test::channel_diff(img.at(static_cast<int>(g.to_px_x(0.006)), y0), bar) <= 2);
  CHECK(test::channel_diff(img.at(static_cast<int>(g.to_px_x(0.02)), y0), bar) > 60);
}

TEST_CASE("study figure: long labels, wide legend, grouped error bars dodged", "[unit]") {
  Figure f;
  Plot p;
  p.title = "Inlet velocity at onset vs mean grain diameter D: mean \u00b1 1 sd over seeds (cf. paper Fig. 11)";
  p.xlabel = "mean grain diameter D (mm)";
  p.ylabel = "inlet velocity at onset (m/s)";
  p.dodge_px = 12;
  for (int k = 0; k < 3; ++k) {
    PlotSeries s = series("kinematic viscosity " + format_tick(4e-5 * (k + 1)) + " m\u00b2/s", {2, 3, 4},
                          {0.61 + 0.01 * k, 0.62 + 0.01 * k, 0.635 + 0.01 * k}, PlotSeries::LineMarkers);
    s.yerr = {0.004, 0.006, 0.005};
    s.rgb = 0x1f77b4u + 0x300000u * k;
    p.series.push_back(s);
  }
  p.series.push_back(series("wall shear peak, round jets: |x|/H = 0.14 (Beltaos & Rajaratnam 1974; approx.)", {2, 4},
                            {0.6, 0.6}, PlotSeries::Dashed));
  f.panels.push_back(p);
  CHECK(violations(f) == 0);
  // dodged: the three groups' markers at x = 3 land at different pixels, 12 px apart
  const Image img = render_figure(f);
  const PanelGeometry g = figure_layout(f)[0];
  int hits = 0;
  for (int k = 0; k < 3; ++k) {
    const float x = g.to_px_x(3) + (k - 1) * 12.0f;
    const float yk = g.to_px_y(0.62 + 0.01 * k);
    const Rgb c = img.at(static_cast<int>(x), static_cast<int>(yk));
    const std::uint32_t rgb = p.series[k].rgb;
    hits += test::channel_diff(c, Rgb{std::uint8_t(rgb >> 16), std::uint8_t(rgb >> 8), std::uint8_t(rgb)}) <= 30;
  }
  CHECK(hits == 3);
}

TEST_CASE("stacked panels, log axes, many categories and a flat panel: no overlaps", "[unit]") {
  Figure f;
  f.w = 1000;
  f.h = 1200;
  Plot a;
  a.title = "Largest pressure gradient around each surface grain (paper Fig. 9)";
  a.xlabel = "x / H (-)";
  a.ylabel = "pressure gradient (Pa/m)";
  a.series.push_back(series("", {-1.5, -0.5, 0.2, 1.4}, {1200, 45000, 98000, 3000}, PlotSeries::Markers));
  Plot b;
  b.title = "Free jet centreline velocity (paper Fig. 3)";
  b.logx = b.logy = true;
  b.xlabel = "distance from the nozzle h (m)";
  b.ylabel = "centreline velocity u_m (m/s)";
  b.series.push_back(series("simulation", {1e-4, 1e-3, 1e-2, 1e-1}, {2.1, 1.2, 0.5, 0.12}));
  Plot c;
  c.title = "many categories";
  c.ylabel = "value (-)";
  for (int k = 0; k < 30; ++k) c.categories.push_back("category_" + std::to_string(k));
  PlotSeries bars = series("", {}, {}, PlotSeries::Bars);
  for (int k = 0; k < 30; ++k) {
    bars.x.push_back(k);
    bars.y.push_back(k % 7);
  }
  c.series.push_back(bars);
  Plot d;
  d.title = "Kinetic energy of the grains";
  d.xlabel = "time t (s)";
  d.ylabel = "energy (J/m)";
  d.series.push_back(series("kinetic energy of all grains", {0, 0.05, 0.1, 0.15}, {1e-7, 3.2e-6, 2.5e-5, 1.1e-4},
                            PlotSeries::LineMarkers));
  d.series.push_back(series("onset: grain 258 moved first, t = 0.268 s", {0.1, 0.1}, {1e-7, 1.1e-4}, PlotSeries::Dashed));
  f.panels = {a, b, c, d};
  CHECK(violations(f) == 0);
}

TEST_CASE("tick labels: one format per axis, the digits the step needs", "[unit]") {
  CHECK(format_ticks({0, 0.25, 0.5, 0.75, 1}) == std::vector<std::string>{"0", "0.25", "0.50", "0.75", "1.00"});
  CHECK(format_ticks({0.6, 0.62, 0.64}) == std::vector<std::string>{"0.60", "0.62", "0.64"});
  CHECK(format_ticks({0, 500, 1000}) == std::vector<std::string>{"0", "500", "1000"});
  CHECK(format_ticks({0, 5e-5, 1e-4}) == std::vector<std::string>{"0", "0.5e-4", "1.0e-4"});
  CHECK(format_ticks({2e5, 4e5}) == std::vector<std::string>{"2e5", "4e5"});
  CHECK(format_ticks({-0.2, 0, 0.2}) == std::vector<std::string>{"-0.2", "0", "0.2"});
  // never more than 7 significant figures for ordinary ranges, and neighbours always differ
  const auto t = format_ticks(nice_ticks(0.61234, 0.61301, 6));
  CHECK(std::set<std::string>(t.begin(), t.end()).size() == t.size());
  for (auto& s : t) CHECK(s.size() <= 8);
}
