// Colour maps against their published anchors, and the tick helper.
#include <catch2/catch.hpp>

#include "render/colormap.hpp"
#include "render/ticks.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je::render;
using je::render::test::channel_diff;

TEST_CASE("viridis matches matplotlib's anchors", "[validation]") {
  // Reference: matplotlib viridis (van der Walt & Smith 2015), 9-class palette
  // #440154 (t=0), #26828e (t=0.5), #fde725 (t=1). Tolerance: exact at the ends, +-2 at
  // the centre (LUT index 127/128 brackets t = 0.5).
  CHECK(channel_diff(viridis().lut[0], {68, 1, 84}) == 0);
  CHECK(channel_diff(viridis().lut[255], {253, 231, 37}) == 0);
  CHECK(channel_diff(viridis().lut[128], {38, 130, 142}) <= 2);
  // sequential: green channel (~ lightness here) increases monotonically
  for (int k = 1; k < 256; ++k) CHECK(viridis().lut[k].g >= viridis().lut[k - 1].g);
}

TEST_CASE("coolwarm matches Moreland's diverging map", "[validation]") {
  // Reference: Moreland 2009, "Diverging Color Maps for Scientific Visualization", Table:
  // endpoints (59,76,192) and (180,4,38), centre (221,221,221). Tolerance +-2 (ends),
  // +-4 (centre: index 127/128 bracket t = 0.5).
  CHECK(channel_diff(coolwarm().lut[0], {59, 76, 192}) <= 2);
  CHECK(channel_diff(coolwarm().lut[255], {180, 4, 38}) <= 2);
  CHECK(channel_diff(coolwarm().lut[128], {221, 221, 221}) <= 4);
  CHECK(channel_diff(coolwarm().lut[127], {221, 221, 221}) <= 4);
  // blue half is blue-dominant, red half red-dominant
  for (int k = 0; k < 120; ++k) CHECK(coolwarm().lut[k].b > coolwarm().lut[k].r);
  for (int k = 136; k < 256; ++k) CHECK(coolwarm().lut[k].r > coolwarm().lut[k].b);
  CHECK(&colormap_for("speed") == &viridis());
  CHECK(&colormap_for("vorticity") == &coolwarm());
}

TEST_CASE("nice ticks are 1-2-5 steps inside the range", "[unit]") {
  auto t = nice_ticks(0, 1, 6);
  REQUIRE(t.size() == 6);
  CHECK(t[1] == Approx(0.2));
  CHECK(t[5] == Approx(1.0));
  t = nice_ticks(-0.33, 0.33, 6);
  CHECK(t.front() >= -0.33);
  CHECK(t.back() <= 0.33);
  CHECK(std::find(t.begin(), t.end(), 0.0) != t.end());
  auto l = log_ticks(1, 1000);
  REQUIRE(l.size() == 4);
  CHECK(l[3] == Approx(1000));
  CHECK(format_tick(0.001) == "0.001");
  CHECK(format_tick(1e-7) == "1e-7");
  CHECK(format_tick(-0.0) == "0");
}
