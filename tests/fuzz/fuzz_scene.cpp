// libFuzzer target: a scene file from bytes, optionally with `--set` overrides. The input is the
// TOML text of a scene; if it holds the line "#--set" (a TOML comment), the text after it, split
// at '\n', is a list of overrides applied to the text before it (so overrides also meet scenes
// no shipped file has, e.g. an [[inlet]] array whose entries are not tables). Parsed, validated
// and preflighted as `jeterosion run --check` would (tests/fuzz/fuzz_check.hpp).
// Run by scripts/fuzz.sh with the seed corpus tests/fuzz/corpus/scene, the shipped scenes and
// tests/fuzz/scene.dict.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_check.hpp"
#include "tests/fuzz/fuzz_split.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  static const std::string kMarker = "\n#--set\n";
  if (auto at = text.find(kMarker); at != std::string::npos) {
    overrides = je::fuzz::split_lines(text.substr(at + kMarker.size()));
    text.resize(at + 1);
  }
  je::fuzz::parse_and_check(text, "fuzz.toml", overrides);
  return 0;
}
