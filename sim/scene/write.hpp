#pragma once
// [SECTION] The resolved scene: every key of the key table with its value (defaults filled,
// --set overrides applied) as TOML, so a run folder holds the scene that made it
// (`jeterosion run RUNDIR/scene.toml` runs it again). parse_scene_text(write_scene(s)) gives
// back s (tests/scene/test_write.cpp), bed-file paths made absolute.
#include <string>

#include "sim/scene/spec.hpp"

namespace je::scene {

std::string write_scene(const SceneSpec& s);

// A bed-file path as the run reads it (relative paths: from the working folder if the file is
// there, else from the scene's folder), made absolute; "" stays "".
std::string resolved_bed_path(const SceneSpec& s, const std::string& file);

}  // namespace je::scene
