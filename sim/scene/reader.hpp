#pragma once
// [SECTION] Scene reader internals (parse.cpp, reader.cpp): a TOML table with its dotted path
// and typed getters that report file:line and key. Not part of the module's interface.
#include <map>
#include <optional>
#include <string>
#include <vector>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "sim/scene/keys.hpp"

namespace je::scene::detail {

struct Ctx {
  std::string file;
  std::map<const toml::node*, std::string> origin;     // nodes that came from --set
  mutable std::map<std::string, std::string> located;  // dotted key -> where (SceneSpec::locations)
  std::string where(const toml::node* n) const;
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const;
};

class Section {
 public:
  Section(const Ctx& c, const toml::table* t, std::string path, const toml::node* self);

  bool present() const { return t_ != nullptr; }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  const toml::node* node(const std::string& k) const;
  bool has(const std::string& k) const { return node(k) != nullptr; }
  const toml::node* self() const { return self_; }

  // Unknown keys are errors, with the nearest key of the table's section `table_section`.
  void allow(const std::string& table_section) const;
  // Every key of `table_section` in table order, validated and stored into `s` (entry `entry`).
  void read_all(const std::string& table_section, SceneSpec& s, std::size_t entry = 0) const;
  // One key of the table.
  void read(const Key& k, SceneSpec& s, std::size_t entry) const;
  [[noreturn]] void fail(const std::string& k, const std::string& msg) const;

  static std::string join(const std::vector<std::string>& v);
  static std::string type_name(const toml::node& n);

 private:
  Value value_of(const Key& k, const toml::node& n) const;
  double number(const Key& k, const toml::node& n) const;

  const Ctx& c_;
  const toml::table* t_;
  std::string path_;
  const toml::node* self_;
};

Section section(const Ctx& c, const toml::table& root, const std::string& name);
std::vector<Section> array_of_tables(const Ctx& c, const toml::table& root, const std::string& name);
void apply_override(toml::table& root, Ctx& ctx, const std::string& ov);
void reject_non_finite(const Ctx& c, const toml::node& n, const std::string& path, std::string where);

}  // namespace je::scene::detail
