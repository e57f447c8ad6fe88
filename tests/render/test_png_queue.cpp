// PngQueue: every pushed frame lands on disk with the right pixels; errors surface.
#include <catch2/catch.hpp>

#include "tests/render/frame_test_util.hpp"

#include <filesystem>

#include "render/movie.hpp"
#include "render/png.hpp"
#include "render/png_queue.hpp"

using namespace je::render;
namespace fs = std::filesystem;

TEST_CASE("PngQueue writes every frame, flush waits, errors are rethrown", "[unit]") {
  const fs::path dir = je::render::test::temp_dir("je_test_pngq");
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    PngQueue q(2, 2);
    for (int k = 0; k < 6; ++k) {
      Image img(16, 9);
      for (std::size_t b = 0; b < img.rgb.size(); ++b) img.rgb[b] = static_cast<std::uint8_t>(k * 40 + b % 7);
      q.push((dir / frame_filename("speed", k)).string(), std::move(img));
    }
    q.flush();
    for (int k = 0; k < 6; ++k) {
      const Image back = read_png((dir / frame_filename("speed", k)).string());
      CHECK(back.at(0, 0).r == k * 40);
      CHECK(back.at(1, 0).r == k * 40 + 3);  // byte 3 of the row: 3 % 7
    }
    q.push((dir / "missing_dir" / "x.png").string(), Image(4, 4));
    CHECK_THROWS(q.flush());
    q.flush();  // the error was reported once
  }
  fs::remove_all(dir);
}
