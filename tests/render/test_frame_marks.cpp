// Frame marks that explain themselves: legend entries for every mark, numbered first movers,
// the grain colour on a fixed scale with its own bar (muted in signed-field frames), clipping
// triangles on the bars, the x/H axis of jet scenes, the hot-spots frame, tight margins and
// the light theme. Pixel tests on headless OSMesa frames, geometry from FrameLayout.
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
  static FrameRenderer r(900, 700);
  return r;
}

// pixels in r whose colour is within tol of c
int count_colour(const Image& img, PixelRect r, Rgb c, int tol) {
  int n = 0;
  for (int y = std::max(0, int(r.y)); y < std::min(img.h, int(r.y + r.h)); ++y)
    for (int x = std::max(0, int(r.x)); x < std::min(img.w, int(r.x + r.w)); ++x) n += channel_diff(img.at(x, y), c) <= tol;
  return n;
}
// pixels in r that differ from the background by more than 60 (text, marks)
int count_ink(const Image& img, PixelRect r, Rgb bg) {
  int n = 0;
  for (int y = std::max(0, int(r.y)); y < std::min(img.h, int(r.y + r.h)); ++y)
    for (int x = std::max(0, int(r.x)); x < std::min(img.w, int(r.x + r.w)); ++x) n += channel_diff(img.at(x, y), bg) > 60;
  return n;
}
const LegendItem* item(const FrameLayout& L, const std::string& starts) {
  for (auto& it : L.legend_items)
    if (it.text.rfind(starts, 0) == 0) return &it;
  return nullptr;
}

// a jet scene: 1 x 0.5 m, nozzle on the top wall at x = 0.5, H = 0.4, two grains + obstacle
struct JetFrame {
  test::OwnedFrame o;
  JetFrame() : o(test::ramp_frame(64, 32, 1.0, 0.5)) {
    o.nozzles.push_back({0.45f, 0.5f, 0.55f, 0.5f});
    o.v.nozzles = o.nozzles;
    o.v.jet_axis_x = 0.5;
    o.v.jet_height = 0.4;
    o.v.reference_velocity = 1.0;
    o.v.fluid_density = 1000;
    DiskDraw a{0.3f, 0.1f, 0.03f, DiskKind::Grain, 0.0f, 0.0f, true, false};
    a.id = 7;
    a.surface = true;
    DiskDraw b{0.6f, 0.1f, 0.03f, DiskKind::Grain, 0.05f, 0.06f, false, true};
    b.id = 42;
    b.first_mover_rank = 1;
    b.first_mover_time = 0.268f;
    b.surface = true;
    DiskDraw c{0.8f, 0.1f, 0.03f, DiskKind::Grain, 0.0f, 0.0f, false, true};
    c.id = 9;
    c.first_mover_rank = 2;
    c.first_mover_time = 0.301f;
    o.disks = {a, b, c};
    o.v.disks = o.disks;
  }
};
}  // namespace

TEST_CASE("legend: an entry for every mark the frame has, with its sample", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  const LegendItem* prom = item(L, "prominent");
  const LegendItem* mover = item(L, "first mover (");
  const LegendItem* nozzle = item(L, "nozzle");
  const LegendItem* list = item(L, "first movers");
  REQUIRE(prom);
  REQUIRE(mover);
  REQUIRE(nozzle);
  REQUIRE(list);
  // each sample shows its mark's colour; each text box has text
  CHECK(count_colour(img, prom->sample, FrameRenderer::kProminent, 40) > 10);
  CHECK(count_colour(img, mover->sample, FrameRenderer::kFirstMover, 40) > 10);
  CHECK(count_colour(img, nozzle->sample, FrameRenderer::kNozzle, 20) > 10);
  for (auto* it : {prom, mover, nozzle, list}) {
    INFO(it->text);
    CHECK(count_ink(img, it->box, FrameRenderer::kBackground) > 40);
    // inside the image, below the axes, not over the field
    CHECK(it->box.y >= L.field.y + L.field.h);
    CHECK(it->box.y + it->box.h <= img.h);
  }
  // legend boxes do not overlap each other
  for (std::size_t a = 0; a < L.legend_items.size(); ++a)
    for (std::size_t b = a + 1; b < L.legend_items.size(); ++b) {
      const PixelRect &p = L.legend_items[a].box, &q = L.legend_items[b].box;
      const bool apart = p.x + p.w <= q.x || q.x + q.w <= p.x || p.y + p.h <= q.y || q.y + q.h <= p.y;
      CHECK(apart);
    }
  // a frame without those marks has no such entries
  test::OwnedFrame plain = test::ramp_frame(64, 32, 1.0, 0.5);
  const FrameLayout P = renderer().layout(plain.v, s);
  CHECK(item(P, "prominent") == nullptr);
  CHECK(item(P, "nozzle") == nullptr);
  CHECK(item(P, "first mover") == nullptr);
}

TEST_CASE("first movers are numbered in order of onset, listed with id and time", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  // the number sits up-right of the ring, in the marker colour
  for (auto [x, rank] : {std::pair{0.6, 1}, {0.8, 2}}) {
    INFO("rank " << rank);
    const float r = static_cast<float>(0.03 * L.px_per_m);
    const PixelRect num{L.to_px_x(x) + r + FrameRenderer::kFirstMoverGap - 1,
                        L.to_px_y(0.1) - r - FrameRenderer::kFirstMoverGap - 16, 14, 18};
    CHECK(count_colour(img, num, FrameRenderer::kFirstMover, 30) > 5);
  }
  // the list row has more text with two movers than with none (it names each)
  const LegendItem* list = item(L, "first movers");
  REQUIRE(list);
  const int ink2 = count_ink(img, list->box, FrameRenderer::kBackground);
  JetFrame none;
  for (auto& d : none.o.disks) d.first_mover = false;
  none.o.v.disks = none.o.disks;
  const Image img0 = renderer().render(none.o.v, s);
  const FrameLayout L0 = renderer().layout(none.o.v, s);
  CHECK(L0.height == L.height);  // the list row is reserved: every frame of a run has one size
  const int ink0 = count_ink(img0, item(L0, "first movers")->box, FrameRenderer::kBackground);
  CHECK(ink2 > ink0 + 200);
}

TEST_CASE("grain colour: chosen quantity on a fixed scale with its own bar", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  // displacement (default): scale [0, D_mean] = [0, 0.06] m; grain b (0.06 m) at the top
  CHECK(s.grain_colour == "displacement");
  const ColourRange g = grain_scale(j.o.v, "displacement");
  CHECK(g.lo == 0);
  CHECK(g.hi == Approx(0.06));
  Image img = renderer().render(j.o.v, s);
  FrameLayout L = renderer().layout(j.o.v, s);
  auto fill = [&](const Image& im, const FrameLayout& l, double x) {  // beside the first-mover cross
    return im.at(static_cast<int>(l.to_px_x(x + 0.018)), static_cast<int>(l.to_px_y(0.1)));
  };
  CHECK(channel_diff(fill(img, L, 0.6), grain_map().lut[255]) <= 3);
  CHECK(channel_diff(fill(img, L, 0.3), grain_map().lut[0]) <= 3);
  REQUIRE(L.grain_bar.w > 0);
  const int gx = static_cast<int>(L.grain_bar.x + L.grain_bar.w / 2);
  CHECK(channel_diff(img.at(gx, static_cast<int>(L.grain_bar.y + 1)), grain_map().lut[255]) <= 3);
  CHECK(channel_diff(img.at(gx, static_cast<int>(L.grain_bar.y + L.grain_bar.h - 2)), grain_map().lut[0]) <= 3);
  // fixed over the run: a faster frame elsewhere does not change grain b's colour
  JetFrame k;
  k.o.disks[2].displacement = 0.5f;
  k.o.v.disks = k.o.disks;
  const Image img2 = renderer().render(k.o.v, s);
  CHECK(channel_diff(fill(img2, L, 0.6), fill(img, L, 0.6)) <= 1);
  // speed: scale 0.1 U_ref = 0.1 m/s: grain b at 0.05 m/s is mid-map
  s.grain_colour = "speed";
  CHECK(grain_scale(j.o.v, "speed").hi == Approx(0.1));
  img = renderer().render(j.o.v, s);
  CHECK(channel_diff(fill(img, L, 0.6), grain_map().at(0.5)) <= 3);
  // hydraulic force: scale 0.1 rho U^2 D = 6 N/m
  j.o.disks[1].hfx = 3.6f;
  j.o.disks[1].hfy = 4.8f;  // |F| = 6
  j.o.v.disks = j.o.disks;
  s.grain_colour = "hydraulic_force";
  CHECK(grain_scale(j.o.v, "hydraulic_force").hi == Approx(6));
  img = renderer().render(j.o.v, s);
  CHECK(channel_diff(fill(img, L, 0.6), grain_map().lut[255]) <= 3);
  // none: plain fill, no grain bar, a legend entry for the plain grains
  s.grain_colour = "none";
  img = renderer().render(j.o.v, s);
  L = renderer().layout(j.o.v, s);
  CHECK(channel_diff(fill(img, L, 0.6), FrameRenderer::kGrainPlain) <= 3);
  CHECK(L.grain_bar.w == 0);
  CHECK(item(L, "grains (outline only)") != nullptr);
  s.grain_colour = "rainbow";
  CHECK_THROWS_AS(renderer().render(j.o.v, s), je::InputError);
}

TEST_CASE("grain colour is muted to greys in pressure and vorticity frames", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.field = "pressure";
  s.lo = -1;
  s.hi = 1;
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  for (double x : {0.3, 0.6}) {
    const Rgb c = img.at(static_cast<int>(L.to_px_x(x + 0.018)), static_cast<int>(L.to_px_y(0.1)));
    INFO("grain at x = " << x << ": " << int(c.r) << "," << int(c.g) << "," << int(c.b));
    CHECK(std::abs(c.r - c.g) <= 2);
    CHECK(std::abs(c.g - c.b) <= 2);
  }
  // the moved grain (top of the scale) is darker than the one at rest: the value still reads
  const Rgb moved = img.at(static_cast<int>(L.to_px_x(0.618)), static_cast<int>(L.to_px_y(0.1)));
  const Rgb rest = img.at(static_cast<int>(L.to_px_x(0.318)), static_cast<int>(L.to_px_y(0.1)));
  CHECK(rest.r > moved.r + 60);
  // and its bar is grey too
  const Rgb bar = img.at(static_cast<int>(L.grain_bar.x + L.grain_bar.w / 2), static_cast<int>(L.grain_bar.y + 2));
  CHECK(std::abs(bar.r - bar.b) <= 2);
}

TEST_CASE("colour bars mark clipped ends with triangles", "[unit]") {
  // speed ramps 0..1; range [0, 0.5]: values above -> top triangle; none below 0 -> no bottom one
  auto o = test::ramp_frame(64, 32, 1.0, 0.5);
  FrameStyle s;
  s.lo = 0;
  s.hi = 0.5f;
  Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  const PixelRect& b = L.colour_bar;
  const PixelRect above{b.x + 4, b.y - FrameRenderer::kClipArrow + 1, b.w - 8, FrameRenderer::kClipArrow - 4};
  const PixelRect below{b.x + 4, b.y + b.h + 4, b.w - 8, FrameRenderer::kClipArrow - 4};
  CHECK(count_colour(img, above, viridis().lut[255], 20) > 8);
  CHECK(count_colour(img, below, viridis().lut[0], 20) == 0);
  // full range: no triangle at all
  s.hi = 1.0f;
  img = renderer().render(o.v, s);
  CHECK(count_colour(img, above, viridis().lut[255], 20) == 0);
  // signed field clipped on both sides
  s.field = "pressure";
  s.lo = -0.5f;
  s.hi = 0.5f;
  img = renderer().render(o.v, s);
  CHECK(count_colour(img, above, coolwarm().lut[255], 20) > 8);
  CHECK(count_colour(img, below, coolwarm().lut[0], 20) > 8);
}

TEST_CASE("jet scenes get an x/H axis under the metre axis", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  REQUIRE(L.xh_axis.h > 0);
  CHECK(L.xh_axis.y >= L.x_axis.y + L.x_axis.h);
  // a tick mark at the jet axis (x/H = 0) and at x/H = 1 (x = 0.9 m)
  for (double x : {0.5, 0.9}) {
    const int px = static_cast<int>(std::lround(L.to_px_x(x)));
    int ink = 0;
    for (int dx = -1; dx <= 1; ++dx) ink += count_ink(img, PixelRect{float(px + dx), L.xh_axis.y, 1, 4}, FrameRenderer::kBackground);
    CHECK(ink >= 3);
  }
  CHECK(count_ink(img, L.xh_axis, FrameRenderer::kBackground) > 60);  // labels
  // not a jet scene: no x/H band
  j.o.v.jet_height = 0;
  CHECK(renderer().layout(j.o.v, s).xh_axis.h == 0);
}

TEST_CASE("hot_spots frame: surface disks filled by their hydraulic force", "[unit]") {
  JetFrame j;
  j.o.disks[0].hfx = 6;   // surface grain a: |F| = 6 N/m = the scale's top
  j.o.disks[1].hfx = 0;   // surface grain b: no force
  j.o.disks[2].hfx = 6;   // not a surface grain: plain, whatever its force
  DiskDraw obstacle{0.15f, 0.1f, 0.03f, DiskKind::Obstacle, 0, 0, false, false};
  obstacle.surface = true;
  obstacle.hfy = 3;  // half the scale
  j.o.disks.push_back(obstacle);
  j.o.v.disks = j.o.disks;
  FrameStyle s;
  s.field = "hot_spots";
  s.lo = 0;
  s.hi = 1;
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  auto fill = [&](double x) { return img.at(static_cast<int>(L.to_px_x(x + 0.018)), static_cast<int>(L.to_px_y(0.1))); };
  CHECK(channel_diff(fill(0.3), grain_map().lut[255]) <= 3);
  CHECK(channel_diff(fill(0.6), grain_map().lut[0]) <= 3);
  CHECK(channel_diff(fill(0.8), FrameRenderer::kGrainPlain) <= 3);
  CHECK(channel_diff(fill(0.15), grain_map().at(0.5)) <= 3);
  // the field is speed in greys; the grain bar is the force bar
  const Rgb bg = img.at(static_cast<int>(L.field.x + L.field.w - 3), static_cast<int>(L.field.y + 3));
  CHECK(std::abs(bg.r - bg.b) <= 2);
  REQUIRE(L.grain_bar.w > 0);
  CHECK(channel_diff(img.at(static_cast<int>(L.grain_bar.x + 8), static_cast<int>(L.grain_bar.y + 1)), grain_map().lut[255]) <= 3);
  CHECK(is_frame_name("hot_spots"));
  CHECK_FALSE(is_field_name("hot_spots"));
}

TEST_CASE("tight margins: the frame is cropped to its content", "[unit]") {
  // a 4:1 domain in a 900 x 700 renderer: the image is as wide as allowed but only as tall as
  // its content; the field spans at least 70 % of the width and the empty rows under the
  // legend are at most the padding
  auto o = test::ramp_frame(64, 16, 2.0, 0.5);
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  const Image img = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  CHECK(img.h < 700);
  CHECK(img.h % 2 == 0);
  CHECK(img.w % 2 == 0);
  CHECK(L.field.w >= 0.7 * img.w);
  int last_ink_row = 0;
  for (int y = 0; y < img.h; ++y)
    if (count_ink(img, PixelRect{0, float(y), float(img.w), 1}, FrameRenderer::kBackground) > 0) last_ink_row = y;
  CHECK(img.h - last_ink_row <= 16);
  // a tall domain keeps within the height
  auto t = test::ramp_frame(16, 64, 0.5, 2.0);
  const FrameLayout T = renderer().layout(t.v, s);
  CHECK(T.height <= 700);
  CHECK(T.field.y + T.field.h < T.height);
}

TEST_CASE("light theme: white paper, dark ink, same field colours", "[unit]") {
  JetFrame j;
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  s.theme = "light";
  const Image img = renderer().render(j.o.v, s);
  const FrameLayout L = renderer().layout(j.o.v, s);
  CHECK(channel_diff(img.at(2, 2), FrameRenderer::kPaper) == 0);
  CHECK(count_colour(img, L.title, Rgb{20, 20, 20}, 60) > 50);  // dark title text
  CHECK(count_colour(img, L.title, FrameRenderer::kBackground, 2) == 0);
  // the field itself is unchanged: cell 0 of the ramp is viridis[0]
  CHECK(channel_diff(img.at(static_cast<int>(L.field.x + 2), static_cast<int>(L.field.y + L.field.h / 4)), viridis().lut[0]) <= 3);
  s.theme = "sepia";
  CHECK_THROWS_AS(renderer().render(j.o.v, s), je::InputError);
}

TEST_CASE("quiver figure: arrows coloured by speed on white, not the colour frame", "[unit]") {
  auto o = test::ramp_frame(64, 32, 2.0, 1.0);
  o.ux.assign(o.speed.size(), 0.8f);
  o.uy.assign(o.speed.size(), 0.0f);
  o.v.ux = {o.ux, 64, 32, "ux", "m/s"};
  o.v.uy = {o.uy, 64, 32, "uy", "m/s"};
  FrameStyle s;
  s.lo = 0;
  s.hi = 1;
  s.arrows = true;
  const Image frame = renderer().render(o.v, s);
  s.quiver = true;
  s.theme = "light";
  const Image q = renderer().render(o.v, s);
  const FrameLayout L = renderer().layout(o.v, s);
  CHECK(q.rgb != frame.rgb);
  CHECK(count_colour(q, L.field, Rgb{255, 255, 255}, 2) > 0.5 * L.field.w * L.field.h);
  CHECK(count_colour(q, L.field, viridis().at(0.8), 20) > 100);
}

TEST_CASE("every name of the shared field list renders (the list scene validation uses)", "[unit]") {
  auto o = test::ramp_frame(32, 16, 1.0, 0.5);
  o.ux = o.speed;
  o.uy = o.pressure;
  o.v.ux = {o.ux, 32, 16, "ux", "m/s"};
  o.v.uy = {o.uy, 32, 16, "uy", "m/s"};
  o.v.vorticity = {o.pressure, 32, 16, "vorticity", "1/s"};
  o.v.shear = {o.speed, 32, 16, "shear", "Pa"};
  for (std::string_view f : kFieldNames) {
    INFO(f);
    FrameStyle s;
    s.field = std::string(f);
    CHECK(!select_field(o.v, s.field).empty());
    const Image img = renderer().render(o.v, s);
    const FrameLayout L = renderer().layout(o.v, s);
    // the field is drawn: its centre is not the empty-field grey
    CHECK(channel_diff(img.at(int(L.field.x + L.field.w * 0.8), int(L.field.y + L.field.h / 2)),
                       theme_for("dark").empty_field) > 10);
  }
  FrameStyle hs;
  hs.field = "hot_spots";
  CHECK_NOTHROW(renderer().render(o.v, hs));
  FrameStyle bad;
  bad.field = "temperature";
  try {
    renderer().render(o.v, bad);
    FAIL("no error for an unknown field");
  } catch (const je::InputError& e) {
    CHECK(std::string(e.what()).find("shear") != std::string::npos);  // the message lists the names
  }
}
