#pragma once
// [SECTION] The resolved scene: every key of the key table with its value (defaults filled,
// --set overrides applied) as TOML, so a run folder holds the scene that made it
// (`jeterosion run RUNDIR/scene.toml` runs it again). parse_scene_text(write_scene(s)) gives
// back s (tests/scene/test_write.cpp), bed-file paths made absolute.
#include <cstddef>
#include <functional>
#include <string>

#include "sim/scene/keys.hpp"
#include "sim/scene/spec.hpp"

namespace je::scene {

std::string write_scene(const SceneSpec& s);

// The resolved scene in key-table order: `entry(section, i)` for each block the scene carries
// (entry i of an array section), then `key(section, i, key, value)` for each of its keys that
// has a value (a choice carries its name). write_scene and the restart fingerprint
// (sim/simulation/checkpoint.cpp) both walk it, so a key added to the table reaches both.
void walk_values(const SceneSpec& s, const std::function<void(const SectionInfo&, std::size_t)>& entry,
                 const std::function<void(const SectionInfo&, std::size_t, const Key&, Value)>& key);

// A bed-file path as the run reads it (relative paths: from the working folder if the file is
// there, else from the scene's folder), made absolute; "" stays "".
std::string resolved_bed_path(const SceneSpec& s, const std::string& file);

}  // namespace je::scene
