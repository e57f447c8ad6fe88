// PNG writer/reader: lossless round trip through libpng, atomic write, clear errors.
#include <catch2/catch.hpp>

#include "tests/render/frame_test_util.hpp"

#include <filesystem>
#include <fstream>

#include "render/png.hpp"

using namespace je::render;

TEST_CASE("PNG round trip reads back the same pixels", "[unit]") {
  Image img(37, 23);  // odd sizes: no row padding assumptions
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x)
      img.set(x, y, {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11),
                     static_cast<std::uint8_t>((x * y) & 255)});
  const auto dir = je::render::test::temp_dir("je_test_png");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "round.png").string();
  for (int level : {0, 1, 6}) {
    write_png(path, img, level);
    CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
    Image back = read_png(path);
    REQUIRE(back.w == img.w);
    REQUIRE(back.h == img.h);
    CHECK(back.rgb == img.rgb);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("PNG errors name the file", "[unit]") {
  const auto dir = je::render::test::temp_dir("je_test_png_err");
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "not_a.png").string();
  std::ofstream(bad) << "this is not a png";
  try {
    read_png(bad);
    FAIL("read_png accepted a text file");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("not_a.png") != std::string::npos);
  }
  CHECK_THROWS(write_png((dir / "no_such_dir" / "x.png").string(), Image(4, 4)));
  CHECK_THROWS(write_png((dir / "y.png").string(), Image()));
  std::filesystem::remove_all(dir);
}
