// make_movie: frame naming contract, the no-ffmpeg message, and (when ffmpeg is installed)
// a real 3-frame MP4 from odd-sized frames (padding to even dimensions for yuv420p).
#include <catch2/catch.hpp>

#include "tests/render/frame_test_util.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/movie.hpp"
#include "render/png.hpp"

using namespace je::render;
namespace fs = std::filesystem;

TEST_CASE("frame file naming is <field>_<5-digit index>.png", "[unit]") {
  CHECK(frame_filename("speed", 7) == "speed_00007.png");
  CHECK(frame_filename("vorticity", 12345) == "vorticity_12345.png");
}

TEST_CASE("make_movie without ffmpeg returns the install hint", "[unit]") {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent_dir_for_test", 1);
  std::string msg;
  const int rc = make_movie("/tmp", "speed", "/tmp/x.mp4", 10, &msg);
  ::setenv("PATH", saved.c_str(), 1);
  CHECK(rc != 0);
  CHECK(msg.find("ffmpeg not found") != std::string::npos);
  CHECK(msg.find("apt-get install ffmpeg") != std::string::npos);
}

TEST_CASE("make_movie assembles frames into an MP4", "[unit]") {
  if (find_on_path("ffmpeg").empty()) {
    WARN("ffmpeg not installed: MP4 assembly not exercised");
    return;
  }
  const fs::path dir = je::render::test::temp_dir("je_test_movie");
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 0; k < 3; ++k) {
    Image img(65, 47);  // odd: must be padded to even
    for (auto& b : img.rgb) b = static_cast<std::uint8_t>(80 * k);
    write_png((dir / frame_filename("speed", k)).string(), img);
  }
  std::string msg;
  const fs::path out = dir / "speed.mp4";
  CHECK(make_movie(dir.string(), "speed", out.string(), 10, &msg) == 0);
  CHECK(fs::exists(out));
  CHECK(fs::file_size(out) > 100);
  CHECK(make_movie(dir.string(), "pressure", (dir / "p.mp4").string(), 10, &msg) != 0);
  CHECK(msg.find("no frames") != std::string::npos);
  fs::remove_all(dir);
}
