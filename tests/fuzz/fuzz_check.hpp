#pragma once
// What both fuzz targets do with a parsed scene: the checks `jeterosion run --check` makes before
// anything is allocated (preflight, the units table, the memory check, key locations). A bad
// scene may only end in je::InputError with a place to show the user; any other exception, a
// crash, a sanitizer report or an InputError without a place is a finding.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scene/parse.hpp"
#include "sim/units/preflight.hpp"

namespace je::fuzz {

// An InputError the app would print as "error: <where>: <key>: <message>": it must say where.
inline void require_placed(const InputError& e) {
  if (e.where.empty() || std::string(e.what()).empty()) {
    std::fprintf(stderr, "fuzz: InputError without a place or message (key '%s', message '%s')\n",
                 e.key.c_str(), e.what());
    std::abort();
  }
}

inline void parse_and_check(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides) {
  scene::SceneSpec spec;
  try {
    spec = scene::parse_scene_text(text, name, overrides);
  } catch (const InputError& e) {
    require_placed(e);
    return;
  }
  try {
    units::Preflight pre = units::preflight(spec);
    (void)units::format_table(pre);
    units::check_memory(spec, pre, 64.0 * (1ull << 30));  // a 64 GiB machine
  } catch (const InputError& e) {
    require_placed(scene::located(spec, e));
  }
}

}  // namespace je::fuzz
