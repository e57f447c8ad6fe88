// libFuzzer target: `--set KEY=VALUE` overrides on a shipped scene. The first input byte picks the
// base scene (assets/scenes/*.toml, in name order, read once); the rest, split at '\n', is the list
// of overrides, each given to the parser as one `--set` argument. Parsed, validated and
// preflighted as `jeterosion run --check --set ...` would (tests/fuzz/fuzz_check.hpp).
// Run by scripts/fuzz.sh with the seed corpus tests/fuzz/corpus/set and tests/fuzz/scene.dict.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "tests/fuzz/fuzz_check.hpp"
#include "tests/fuzz/fuzz_split.hpp"

namespace {

using Scenes = std::vector<std::pair<std::string, std::string>>;  // (file name, text)

const Scenes& base_scenes() {
  static const Scenes scenes = [] {
    Scenes s;
    for (auto& e : std::filesystem::directory_iterator(JE_SOURCE_DIR "/assets/scenes"))
      if (e.path().extension() == ".toml") {
        std::ifstream f(e.path(), std::ios::binary);
        std::ostringstream text;
        text << f.rdbuf();
        s.emplace_back(e.path().filename().string(), text.str());
      }
    std::sort(s.begin(), s.end());
    if (s.empty()) {
      std::fprintf(stderr, "fuzz_set: no scenes in %s/assets/scenes\n", JE_SOURCE_DIR);
      std::abort();
    }
    return s;
  }();
  return scenes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& scenes = base_scenes();
  const auto& [name, text] = scenes[data[0] % scenes.size()];
  je::fuzz::parse_and_check(text, name,
                            je::fuzz::split_lines(std::string(reinterpret_cast<const char*>(data) + 1, size - 1)));
  return 0;
}
