// FrameRenderer pixel tests: headless (OSMesa llvmpipe), exact geometry from FrameLayout.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "render/colormap.hpp"
#include "render/frame_renderer.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je;
using namespace je::render;
using je::render::test::channel_diff;

namespace {
FrameRenderer& renderer() {
  static FrameRenderer r(800, 500);
  return r;
}
}  // namespace

TEST_CASE("linear ramp renders the LUT colour of its cell", "[unit]") {
  // Reference: the field shader maps value v to LUT entry round((v - lo)/(hi - lo) * 255),
  // nearest cell; with a ramp v_i = i/255 on [0, 1] cell i must show viridis[i] (+-2/255).
  auto o = test::ramp_frame(256, 64, 2.0, 0.5);
  FrameStyle s;
  s.field = "speed";
  s.lo = 0;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  REQUIRE(img.w == L.width);
  REQUIRE(img.h == L.height);
  CHECK(img.w <= 800);
  CHECK(img.h <= 500);
  int checked = 0, worst = 0;
  for (int i : {0, 17, 64, 128, 200, 255}) {
    // centre of cell i, middle row
    const int px = static_cast<int>(L.field.x + (i + 0.5) * L.field.w / 256);
    const int py = static_cast<int>(L.field.y + L.field.h / 2);
    const int d = channel_diff(img.at(px, py), viridis().lut[i]);
    worst = std::max(worst, d);
    ++checked;
  }
  CHECK(checked == 6);
  CHECK(worst <= 2);
}

TEST_CASE("pressure uses the diverging map centred on zero", "[unit]") {
  // Pressure ramps from -1 (bottom) to +1 (top) in y; symmetric range [-1, 1]: the bottom
  // row is coolwarm[0] (blue), the top row coolwarm[255] (red), within +-2.
  auto o = test::ramp_frame(64, 64, 1.0, 1.0);
  FrameStyle s;
  s.field = "pressure";
  s.lo = -1;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  const int px = static_cast<int>(L.field.x + L.field.w / 2);
  const Rgb top = img.at(px, static_cast<int>(L.field.y + 2));
  const Rgb bottom = img.at(px, static_cast<int>(L.field.y + L.field.h - 3));
  CHECK(channel_diff(top, coolwarm().lut[255]) <= 2);
  CHECK(channel_diff(bottom, coolwarm().lut[0]) <= 2);
  CHECK(bottom.b > bottom.r);
  CHECK(top.r > top.b);
}

TEST_CASE("NaN cells draw as solid grey", "[unit]") {
  auto o = test::ramp_frame(32, 32, 1.0, 1.0);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 16; ++i) o.speed[j * 32 + i] = std::nanf("");
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  const Rgb c = img.at(static_cast<int>(L.field.x + L.field.w / 4), static_cast<int>(L.field.y + L.field.h / 2));
  CHECK(channel_diff(c, FrameRenderer::kSolid) <= 2);
}

TEST_CASE("grain outline lands at the grain radius", "[unit]") {
  // A grain of radius R = 0.1 m in a 1 m domain: scanning right from its centre, the dark
  // outline (ring width w inside the radius) must be found at R*px_per_m - w/2 +- 1.5 px.
  auto o = test::ramp_frame(32, 32, 1.0, 1.0);
  std::fill(o.speed.begin(), o.speed.end(), 0.0f);
  o.disks.push_back({0.5f, 0.5f, 0.1f, DiskKind::Grain, 0.0f, 0.0f, false, false});
  o.v.disks = o.disks;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  s.draw_grains = true;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  const float cx = L.to_px_x(0.5), cy = L.to_px_y(0.5);
  const double r_px = 0.1 * L.px_per_m;
  // the fill at the centre is the rest colour
  CHECK(channel_diff(img.at(static_cast<int>(cx), static_cast<int>(cy)), grain_map().lut[0]) <= 2);
  int dark_at = -1;
  for (int k = 0; k < 2 * static_cast<int>(r_px); ++k) {
    const Rgb c = img.at(static_cast<int>(cx) + k, static_cast<int>(cy));
    if (c.r < 80 && c.g < 80 && c.b < 80) { dark_at = k; break; }
  }
  REQUIRE(dark_at > 0);
  CHECK(std::abs(dark_at - (r_px - 1.5)) <= 1.5);
}

TEST_CASE("prominent and first-mover markers appear around their grains", "[unit]") {
  auto o = test::ramp_frame(32, 32, 1.0, 1.0);
  std::fill(o.speed.begin(), o.speed.end(), 0.0f);
  o.disks.push_back({0.3f, 0.5f, 0.05f, DiskKind::Grain, 0.0f, 0.0f, true, false});
  o.disks.push_back({0.7f, 0.5f, 0.05f, DiskKind::Grain, 0.0f, 0.0f, false, true});
  o.v.disks = o.disks;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  const double r_px = 0.05 * L.px_per_m;
  auto count_near = [&](double x_m, double ring_r, Rgb want) {
    // pixels within +-2 px of the expected ring radius matching the marker colour
    int hits = 0;
    const float cx = L.to_px_x(x_m), cy = L.to_px_y(0.5);
    for (int a = 0; a < 36; ++a) {
      const double th = a * 3.14159265358979 / 18;
      bool hit = false;
      for (double dr = -2; dr <= 2 && !hit; dr += 0.5) {
        const int x = static_cast<int>(cx + (ring_r + dr) * std::cos(th));
        const int y = static_cast<int>(cy + (ring_r + dr) * std::sin(th));
        hit = channel_diff(img.at(x, y), want) <= 40;
      }
      hits += hit;
    }
    return hits;
  };
  const double prom_r = r_px + FrameRenderer::kProminentGap - FrameRenderer::kProminentWidth / 2;
  const double first_r = r_px + FrameRenderer::kFirstMoverGap - FrameRenderer::kFirstMoverWidth / 2;
  CHECK(count_near(0.3, prom_r, FrameRenderer::kProminent) >= 34);
  CHECK(count_near(0.7, first_r, FrameRenderer::kFirstMover) >= 34);
  // no red ring around the unflagged grain, no yellow ring around the prominent one
  CHECK(count_near(0.7, prom_r, FrameRenderer::kProminent) == 0);
  CHECK(count_near(0.3, first_r, FrameRenderer::kFirstMover) == 0);
  // the first mover's cross passes through its centre
  const Rgb centre = img.at(static_cast<int>(L.to_px_x(0.7)), static_cast<int>(L.to_px_y(0.5)));
  CHECK(channel_diff(centre, FrameRenderer::kFirstMover) <= 60);
}

TEST_CASE("title, label and colour bar ticks render text", "[unit]") {
  auto o = test::ramp_frame(64, 32, 2.0, 1.0);
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  auto bright = [&](PixelRect r) {
    int n = 0;
    for (int y = static_cast<int>(r.y); y < static_cast<int>(r.y + r.h); ++y)
      for (int x = static_cast<int>(r.x); x < static_cast<int>(r.x + r.w); ++x)
        n += img.at(x, y).r > 150;
    return n;
  };
  CHECK(bright(L.title) > 100);   // "ramp  -  speed (m/s)"
  CHECK(bright(L.label) > 100);   // "t = 0.1250 s ..."
  const PixelRect ticks{L.colour_bar.x + L.colour_bar.w + 6, L.colour_bar.y - 8, 60, L.colour_bar.h + 16};
  CHECK(bright(ticks) > 60);      // tick labels 0, 0.2, ..., 1
  // the bar shows the map: bottom = viridis[0], top = viridis[255]
  const int bx = static_cast<int>(L.colour_bar.x + L.colour_bar.w / 2);
  CHECK(channel_diff(img.at(bx, static_cast<int>(L.colour_bar.y + L.colour_bar.h - 1)), viridis().lut[0]) <= 2);
  CHECK(channel_diff(img.at(bx, static_cast<int>(L.colour_bar.y)), viridis().lut[255]) <= 2);
  // an empty band (background) stays background
  CHECK(channel_diff(img.at(img.w - 3, img.h / 2), FrameRenderer::kBackground) <= 2);
}

TEST_CASE("nozzle segment drawn as a thick line on the top wall", "[unit]") {
  auto o = test::ramp_frame(64, 32, 2.0, 1.0);
  o.nozzles.push_back({0.8f, 1.0f, 1.2f, 1.0f});
  o.v.nozzles = o.nozzles;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  CHECK(channel_diff(img.at(static_cast<int>(L.to_px_x(1.0)), static_cast<int>(L.to_px_y(1.0))), FrameRenderer::kNozzle) <= 10);
  CHECK(channel_diff(img.at(static_cast<int>(L.to_px_x(0.4)), static_cast<int>(L.to_px_y(1.0)) + 4), FrameRenderer::kNozzle) > 60);
}

TEST_CASE("velocity arrows follow the speed", "[unit]") {
  // Uniform flow ux = 1 m/s in the left half, 0 in the right half: arrows (white) only left.
  auto o = test::ramp_frame(64, 32, 2.0, 1.0);
  std::fill(o.speed.begin(), o.speed.end(), 0.0f);
  o.ux.assign(o.speed.size(), 0.0f);
  o.uy.assign(o.speed.size(), 0.0f);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) o.ux[j * 64 + i] = 1.0f;
  o.v.ux = {o.ux, 64, 32, "ux", "m/s"};
  o.v.uy = {o.uy, 64, 32, "uy", "m/s"};
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  s.arrows = true;
  s.arrow_spacing_px = 20;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  int left = 0, right = 0;
  for (int y = static_cast<int>(L.field.y); y < static_cast<int>(L.field.y + L.field.h); ++y)
    for (int x = static_cast<int>(L.field.x); x < static_cast<int>(L.field.x + L.field.w); ++x) {
      const Rgb c = img.at(x, y);
      if (c.r > 200 && c.g > 200 && c.b > 200) (x < L.field.x + L.field.w / 2 ? left : right)++;
    }
  CHECK(left > 200);
  CHECK(right == 0);
}

TEST_CASE("unknown field is an input error", "[unit]") {
  auto o = test::ramp_frame(8, 8, 1.0, 1.0);
  FrameStyle s;
  s.field = "temperature";
  CHECK_THROWS_AS(renderer().render(o.v, s), je::InputError);
}

TEST_CASE("fix_range: speed [0, max], signed fields symmetric", "[unit]") {
  auto o = test::ramp_frame(100, 10, 1.0, 1.0);
  const ColourRange sr = fix_range(o.v.speed, "speed");
  CHECK(sr.lo == 0.0f);
  CHECK(sr.hi == Approx(1.0f));
  // pressure ramps -1..1 in y (10 rows, |p| in {1/9, 3/9, ..., 1}): 99th percentile = 1
  const ColourRange pr = fix_range(o.v.pressure, "pressure");
  CHECK(pr.lo == -pr.hi);
  CHECK(pr.hi == Approx(1.0f));
  // one extreme outlier cell does not move the symmetric range (robust percentile)
  o.pressure[5] = 1000.0f;
  CHECK(fix_range(o.v.pressure, "pressure").hi == Approx(1.0f));
  CHECK(merge(ColourRange{0, 1}, ColourRange{0, 2}).hi == 2.0f);
  CHECK(merge(ColourRange{}, ColourRange{0, 2}).valid());
}

TEST_CASE("rendering is deterministic: same view, same bits", "[unit]") {
  auto o = test::ramp_frame(64, 32, 2.0, 1.0);
  o.disks.push_back({0.5f, 0.5f, 0.1f, DiskKind::Grain, 0.3f, 0.0f, true, true});
  o.disks.push_back({1.5f, 0.3f, 0.2f, DiskKind::Obstacle, 0.0f, 0.0f, false, false});
  o.v.disks = o.disks;
  FrameStyle s;
  const Image a = renderer().render(o.v, s);
  const Image b = renderer().render(o.v, s);
  CHECK(a.rgb == b.rgb);
}

TEST_CASE("grain fill follows grain speed, dry scenes render without a field", "[unit]") {
  // No fluid field (dry DEM scene): plain domain, no colour bar; with grain_colour = speed on
  // [0, 2] m/s a grain at 2 m/s is filled with the grain map's top, one at rest with its
  // bottom, an obstacle grey.
  FrameView v;
  v.scene_name = "03_grain_pile";
  v.lx = 1.0;
  v.ly = 0.5;
  std::vector<DiskDraw> disks{{0.2f, 0.25f, 0.08f, DiskKind::Grain, 0.0f, 0, false, false},
                              {0.5f, 0.25f, 0.08f, DiskKind::Grain, 2.0f, 0, false, false},
                              {0.8f, 0.25f, 0.08f, DiskKind::Obstacle, 0.0f, 0, false, false}};
  v.disks = disks;
  FrameStyle s;
  s.grain_colour = "speed";
  s.grain_lo = 0;
  s.grain_hi = 2.0f;
  const Image img = renderer().render(v, s);
  const FrameLayout L = renderer().layout(v, s);
  auto at = [&](double x) { return img.at(static_cast<int>(L.to_px_x(x)), static_cast<int>(L.to_px_y(0.25))); };
  CHECK(channel_diff(at(0.2), grain_map().lut[0]) <= 2);
  CHECK(channel_diff(at(0.5), grain_map().lut[255]) <= 2);
  CHECK(channel_diff(at(0.8), FrameRenderer::kObstacleFill) <= 2);
  // no field colour bar: its area is background (the grain bar is the next column)
  CHECK(channel_diff(img.at(static_cast<int>(L.colour_bar.x + 8), static_cast<int>(L.colour_bar.y + L.colour_bar.h / 2)),
                     FrameRenderer::kBackground) <= 2);
  // draw_grains = false hides grains but keeps obstacles
  s.draw_grains = false;
  const Image img2 = renderer().render(v, s);
  const FrameLayout L2 = renderer().layout(v, s);
  CHECK(channel_diff(img2.at(static_cast<int>(L2.to_px_x(0.5)), static_cast<int>(L2.to_px_y(0.25))), grain_map().lut[255]) > 50);
  CHECK(channel_diff(img2.at(static_cast<int>(L2.to_px_x(0.8)), static_cast<int>(L2.to_px_y(0.25))), FrameRenderer::kObstacleFill) <= 2);
}
