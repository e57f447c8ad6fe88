#pragma once
// [SECTION] The scene-key table: one entry per key of the scene-file format (name, type, unit,
// default, range or choices, what it means, and how it reaches SceneSpec). The parser reads
// keys through it, the did-you-mean for unknown keys (nearest_key) picks from it, the resolved
// scene writer (write.hpp) writes from it, and README.md's key reference is generated from it
// (`jeterosion keys`; tests/scene checks the README against it).
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim/scene/spec.hpp"

namespace je::scene {

enum class KeyType { Number, Integer, Boolean, String, Choice, Vec2, Strings, Numbers };

// A choice: its index in Key::choices (the enum's value for enum fields) and its name.
struct Pick {
  int index = 0;
  std::string name;
  bool operator==(const Pick&) const = default;
};
using Value = std::variant<double, std::int64_t, bool, std::string, Vec2, std::vector<std::string>,
                           std::vector<double>, Pick>;

// `entry` is the index of the [[inlet]], [[obstacle]] or [[grain]] entry (0 for plain sections).
using Setter = void (*)(SceneSpec&, std::size_t entry, const Value&);
using Getter = std::optional<Value> (*)(const SceneSpec&, std::size_t entry);  // nullopt: not written
using DefaultFn = Value (*)(const SceneSpec&, std::size_t entry);  // a default that depends on other keys
using CheckFn = std::string (*)(const SceneSpec&, const Value&);   // "" = fine, else the message

enum class Presence {
  Default,   // absent: the default (def, or dyn_def of the keys read before it)
  Required,  // absent: an error
  Optional,  // absent: SceneSpec keeps its own "not given" value
};

struct Key {
  const char* section;  // "fluid"; for [[inlet]] entries "inlet"
  const char* name;     // "viscosity"
  KeyType type;
  const char* unit;     // SI unit ("" for dimensionless)
  Presence presence = Presence::Default;
  std::optional<Value> def;   // for Presence::Default unless dyn_def
  DefaultFn dyn_def = nullptr;
  const char* default_doc = "";  // the default in words when dyn_def computes it
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false;          // lo itself excluded
  std::vector<std::string> choices;
  CheckFn check = nullptr;       // a check beyond type and range, after the keys before it
  const char* doc = "";
  Setter set = nullptr;
  Getter get = nullptr;
  std::string dotted() const { return std::string(section) + "." + name; }
};

struct SectionInfo {
  const char* name;
  bool array;          // [[name]] entries
  const char* needs;   // the effects that allow the block, in words
  const char* doc;
};

const std::vector<Key>& key_table();
const std::vector<SectionInfo>& section_table();
std::vector<std::string> section_names();
std::vector<std::string> keys_of(const std::string& section);  // names, in table order
const Key* find_key(const std::string& section, const std::string& name);

// May the resolved scene carry this block (the parser refuses a block for an effect the scene
// does not enable)?
bool section_allowed(const SceneSpec& s, const std::string& section);
// Number of entries of an array section in `s` (1 for plain sections).
std::size_t entry_count(const SceneSpec& s, const std::string& section);

// The README's key reference (Markdown, one table per section), from the table.
std::string key_reference_markdown();

// Value as TOML text (the writer and the reference use it): shortest round-trip doubles.
std::string toml_text(const Value& v);

}  // namespace je::scene
