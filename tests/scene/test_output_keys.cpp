// The output keys the renderer reads: one field list (je::kFieldNames, sim/view.hpp) decides
// what output.fields / output.frames accept, so a name that passes `check` is one `render`
// can draw (output.frames = ["shear"] used to pass here and fail at run time). And the frame
// style keys output.grain_colour and output.theme.
#include <catch2/catch.hpp>

#include "sim/scene/parse.hpp"
#include "sim/view.hpp"

using namespace je;
using namespace je::scene;

namespace {
const char* kFluid = R"(
[scene]
name = "t"
effects = ["fluid"]
duration = 0.1
[domain]
size = [0.02, 0.01]
dx = 2e-4
[fluid]
density = 1000.0
viscosity = 1e-6
lattice_speed = 1.0
[boundary]
left = "outlet"
right = "outlet"
[[inlet]]
side = "top"
center = 0.01
width = 2e-3
velocity = 0.05
)";

std::string error_of(const std::vector<std::string>& ov) {
  try {
    parse_scene_text(kFluid, "s.toml", ov);
  } catch (const InputError& e) {
    return e.key + ": " + e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("every name of the shared field list is accepted as a frame and a field", "[unit]") {
  for (std::string_view f : kFieldNames) {
    INFO(f);
    const std::string name(f);
    auto s = parse_scene_text(kFluid, "s.toml", {"output.frames=[\"" + name + "\"]", "output.fields=[\"" + name + "\"]"});
    REQUIRE(s.output.frames.size() == 1);
    CHECK(s.output.frames[0] == name);
    CHECK(s.output.fields[0] == name);
  }
  // shear in particular (the field the renderer used not to know)
  CHECK(parse_scene_text(kFluid, "s.toml", {"output.frames=[\"shear\"]"}).output.frames[0] == "shear");
  // hot_spots is a frame kind, not a computed field
  CHECK(error_of({"output.frames=[\"hot_spots\"]"}).empty());
  CHECK(error_of({"output.fields=[\"hot_spots\"]"}).find("unknown field") != std::string::npos);
}

TEST_CASE("an unknown frame name is refused with the shared list", "[unit]") {
  const std::string e = error_of({"output.frames=[\"temperature\"]"});
  CHECK(e.find("frames") != std::string::npos);
  CHECK(e.find("temperature") != std::string::npos);
  for (std::string_view f : kFieldNames) CHECK(e.find(std::string(f)) != std::string::npos);
  CHECK(error_of({"output.frames=[\"sheer\"]"}).find("did you mean \"shear\"") != std::string::npos);
}

TEST_CASE("output.grain_colour and output.theme: defaults, choices, errors", "[unit]") {
  auto s = parse_scene_text(kFluid, "s.toml");
  CHECK(s.output.grain_colour == "displacement");
  CHECK(s.output.theme == "dark");
  for (const char* g : {"displacement", "speed", "hydraulic_force", "none"})
    CHECK(parse_scene_text(kFluid, "s.toml", {std::string("output.grain_colour=") + g}).output.grain_colour == g);
  CHECK(parse_scene_text(kFluid, "s.toml", {"output.theme=light"}).output.theme == "light");
  CHECK(error_of({"output.grain_colour=rainbow"}).find("grain_colour") != std::string::npos);
  CHECK(error_of({"output.theme=sepia"}).find("theme") != std::string::npos);
}
