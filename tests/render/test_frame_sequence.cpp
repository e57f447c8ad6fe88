// FrameSequence: file naming, range widening then freezing (no flicker), explicit ranges.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "render/frame_sequence.hpp"
#include "render/movie.hpp"
#include "render/png.hpp"
#include "tests/render/frame_test_util.hpp"

using namespace je;
using namespace je::render;
namespace fs = std::filesystem;

TEST_CASE("FrameSequence writes <field>_<index>.png and freezes the colour range", "[unit]") {
  const fs::path dir = je::render::test::temp_dir("je_test_seq");
  fs::remove_all(dir);
  FrameSequenceSpec spec;
  spec.dir = dir.string();
  spec.fields = {"speed", "pressure"};
  spec.w = 320;
  spec.h = 200;
  spec.warmup_frames = 2;
  spec.ranges["pressure"] = {-5, 5};
  {
    FrameSequence seq(spec);
    auto o = test::ramp_frame(16, 8, 2.0, 1.0);
    // speed max grows 0 (ignored: trivial), 1, 2 (frozen here), 4 (beyond: saturates)
    for (float scale : {0.0f, 1.0f, 2.0f, 4.0f}) {
      auto s = o.speed;
      for (auto& x : s) x *= scale;
      o.v.speed.data = s;
      seq.add(o.v);
    }
    seq.finish();
    CHECK(seq.frames() == 4);
    CHECK(seq.range("speed").lo == 0.0f);
    CHECK(seq.range("speed").hi == Approx(2.0f));   // frozen after 2 non-trivial frames
    CHECK(seq.range("pressure").hi == 5.0f);        // explicit
  }
  for (int k = 0; k < 4; ++k) {
    CHECK(fs::exists(dir / frame_filename("speed", k)));
    CHECK(fs::exists(dir / frame_filename("pressure", k)));
  }
  CHECK(read_png((dir / "speed_00003.png").string()).w == 320);
  FrameSequenceSpec bad;
  bad.dir = dir.string();
  bad.fields = {"density"};
  CHECK_THROWS_AS(FrameSequence(bad), InputError);
  fs::remove_all(dir);
}
