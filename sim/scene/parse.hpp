#pragma once
// [SECTION] Scene parsing and validation: TOML (toml++) -> SceneSpec.
// Every error is one je::InputError naming file:line, the dotted key and, for a typo, the
// nearest valid key. Nothing is written by parsing.
#include <string>
#include <vector>

#include "sim/scene/spec.hpp"

namespace je::scene {

// Parse `path`, apply `--set section.key=value` overrides (validated like file values),
// validate everything that does not need other files. Throws InputError.
SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Same from a string (tests); `name` stands in for the file name in messages.
SceneSpec parse_scene_text(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides = {});

// "file:line" (or "--set ...") of a dotted key of `s`: the value itself, else for an array
// section the first entry's ("inlet.width" -> "inlet[0].width"), else its section, else the file.
std::string locate(const SceneSpec& s, const std::string& key);

// The same InputError with `where` narrowed to the key's line when it only named the scene file;
// a DomainError of a lower layer is named by the scene key it comes from (scene_key_of).
InputError located(const SceneSpec& s, const InputError& e);

// The scene key a lower layer's parameter is made from ("lbm" "mrt.s_e" -> "fluid.s_e"; "" if none).
std::string scene_key_of(const SceneSpec& s, const DomainError& e);

// Levenshtein nearest of `key` in `candidates` ("" if none is close).
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace je::scene
