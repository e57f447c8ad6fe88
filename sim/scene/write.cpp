// Resolved-scene writer and the key reference, both walking the key table (keys.cpp).
#include "sim/scene/write.hpp"

#include <filesystem>
#include <utility>

#include "sim/scene/keys.hpp"

namespace je::scene {

namespace fs = std::filesystem;

std::string resolved_bed_path(const SceneSpec& s, const std::string& file) {
  if (file.empty()) return file;
  fs::path p(file);
  if (!p.is_absolute() && !fs::exists(p)) p = fs::path(s.file).parent_path() / p;
  return fs::absolute(p).lexically_normal().string();
}

void walk_values(const SceneSpec& s, const std::function<void(const SectionInfo&, std::size_t)>& entry,
                 const std::function<void(const SectionInfo&, std::size_t, const Key&, Value)>& key) {
  for (const auto& sec : section_table()) {
    if (!section_allowed(s, sec.name)) continue;
    const std::size_t n = entry_count(s, sec.name);
    for (std::size_t i = 0; i < n; ++i) {
      if (entry) entry(sec, i);
      for (const auto& k : key_table()) {
        if (sec.name != std::string(k.section)) continue;
        auto v = k.get(s, i);
        if (!v) continue;
        if (auto* p = std::get_if<Pick>(&*v)) p->name = k.choices.at(std::size_t(p->index));
        key(sec, i, k, std::move(*v));
      }
    }
  }
}

std::string write_scene(const SceneSpec& s) {
  std::string out = "# Resolved scene: every key with the value the run used (defaults filled";
  out += s.overrides.empty() ? "" : ", --set overrides applied";
  out += ").\n# Written by jeterosion from " + s.file + "; `jeterosion run` on this file repeats the run.\n";
  walk_values(
      s,
      [&](const SectionInfo& sec, std::size_t) {
        out += sec.array ? "\n[[" + std::string(sec.name) + "]]\n" : "\n[" + std::string(sec.name) + "]\n";
      },
      [&](const SectionInfo&, std::size_t, const Key& k, Value v) {
        if (k.type == KeyType::String && (k.dotted() == "grains.bed" || k.dotted() == "obstacles.bed"))
          v = resolved_bed_path(s, std::get<std::string>(v));
        out += std::string(k.name) + " = " + toml_text(v) + "\n";
      });
  return out;
}

namespace {

const char* type_words(KeyType t) {
  switch (t) {
    case KeyType::Number: return "number";
    case KeyType::Integer: return "integer";
    case KeyType::Boolean: return "boolean";
    case KeyType::String: return "string";
    case KeyType::Choice: return "choice";
    case KeyType::Vec2: return "[x, y]";
    case KeyType::Strings: return "list of strings";
    case KeyType::Numbers: return "list of numbers";
  }
  return "";
}

std::string num_text(double d) {
  std::string t = toml_text(Value(d));
  if (t.size() > 2 && t.compare(t.size() - 2, 2, ".0") == 0) t.resize(t.size() - 2);
  return t;
}

std::string range_text(const Key& k) {
  if (k.type == KeyType::Choice) {
    std::string o;
    for (auto& c : k.choices) o += (o.empty() ? "" : ", ") + ("`\"" + c + "\"`");
    return o;
  }
  if (k.type != KeyType::Number && k.type != KeyType::Integer) return "";
  const bool lo = k.lo > -HUGE_VAL, hi = k.hi < HUGE_VAL && k.hi < 1e18;
  if (!lo && !hi) return "any";
  if (!hi) return (k.lo_open ? "> " : ">= ") + num_text(k.lo);
  return std::string(k.lo_open ? "(" : "[") + num_text(k.lo) + ", " + num_text(k.hi) + "]";
}

std::string default_text(const Key& k) {
  if (k.presence == Presence::Required) return "required";
  if (k.presence == Presence::Optional) return *k.default_doc ? k.default_doc : "not set";
  if (k.dyn_def) return k.default_doc;
  std::string t = toml_text(*k.def);
  if (k.type == KeyType::Number) t = num_text(std::get<double>(*k.def));
  return "`" + t + "`";
}

}  // namespace

std::string key_reference_markdown() {
  std::string out;
  for (const auto& sec : section_table()) {
    const std::string head = sec.array ? "[[" + std::string(sec.name) + "]]" : "[" + std::string(sec.name) + "]";
    out += "\n**`" + head + "`**: " + sec.doc + "; " + sec.needs + ".\n\n";
    out += "| key | type | unit | default | range or choices | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& k : key_table()) {
      if (sec.name != std::string(k.section)) continue;
      out += "| `" + std::string(k.name) + "` | " + type_words(k.type) + " | " + k.unit + " | " + default_text(k) +
             " | " + range_text(k) + " | " + k.doc + " |\n";
    }
  }
  return out;
}

}  // namespace je::scene
