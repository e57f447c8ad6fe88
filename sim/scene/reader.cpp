// Scene reader: typed, located reads of the key table's entries (reader.hpp), --set overrides,
// and the did-you-mean search.
// [SECTION] Context and sections  [SECTION] Typed reads  [SECTION] Overrides
#include "sim/scene/reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/scene/parse.hpp"

namespace je::scene {

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  auto dist = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = 1000;
  for (auto& c : candidates) {
    std::size_t d = dist(key, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

namespace detail {

// ---------------------------------------------------------------------------------------
// [SECTION] Context and sections
// ---------------------------------------------------------------------------------------
std::string Ctx::where(const toml::node* n) const {
  if (n) {
    auto it = origin.find(n);
    if (it != origin.end()) return "--set " + it->second;
    if (n->source().begin.line > 0) return file + ":" + std::to_string(n->source().begin.line);
  }
  return file;
}

void Ctx::fail(const toml::node* n, const std::string& key, const std::string& msg) const {
  throw InputError(where(n), key, msg);
}

Section::Section(const Ctx& c, const toml::table* t, std::string path, const toml::node* self)
    : c_(c), t_(t), path_(std::move(path)), self_(self) {
  if (self_) c_.located[path_] = c_.where(self_);
}

const toml::node* Section::node(const std::string& k) const {
  const toml::node* n = t_ ? t_->get(k) : nullptr;
  if (n) c_.located[key(k)] = c_.where(n);
  return n;
}

void Section::allow(const std::string& table_section) const {
  if (!t_) return;
  const std::vector<std::string> keys = keys_of(table_section);
  for (auto&& [k, v] : *t_) {
    std::string ks(k.str());
    if (std::find(keys.begin(), keys.end(), ks) != keys.end()) continue;
    std::string near = nearest_key(ks, keys);
    c_.fail(&v, key(ks),
            "unknown key '" + key(ks) + "'" +
                (near.empty() ? "; valid keys: " + join(keys) : "; did you mean '" + key(near) + "'?"));
  }
}

void Section::fail(const std::string& k, const std::string& msg) const {
  c_.fail(node(k) ? node(k) : self_, key(k), msg);
}

std::string Section::join(const std::vector<std::string>& v) {
  std::string s;
  for (auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

std::string Section::type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "a list";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

Section section(const Ctx& c, const toml::table& root, const std::string& name) {
  auto* n = root.get(name);
  if (n && !n->is_table()) c.fail(n, name, "'" + name + "' must be a table [" + name + "]");
  return Section(c, n ? n->as_table() : nullptr, name, n);
}

std::vector<Section> array_of_tables(const Ctx& c, const toml::table& root, const std::string& name) {
  std::vector<Section> out;
  auto* n = root.get(name);
  if (!n) return out;
  auto* a = n->as_array();
  if (!a) c.fail(n, name, "'" + name + "' must be an array of tables [[" + name + "]]");
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto* t = (*a)[i].as_table();
    if (!t) c.fail(&(*a)[i], name, "'" + name + "' entries must be tables [[" + name + "]]");
    out.emplace_back(c, t, name + "[" + std::to_string(i) + "]", &(*a)[i]);
  }
  return out;
}

// Every floating-point value anywhere in the scene (file or --set) must be finite: TOML allows
// nan and inf, and a NaN compares false with every range bound, so it would pass them all.
// `where` is the nearest enclosing location known (a --set or file:line), for values inside a list.
void reject_non_finite(const Ctx& c, const toml::node& n, const std::string& path, std::string where) {
  if (c.origin.count(&n) || n.source().begin.line > 0) where = c.where(&n);
  if (auto* t = n.as_table()) {
    for (auto&& [k, v] : *t)
      reject_non_finite(c, v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()), where);
  } else if (auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) reject_non_finite(c, (*a)[i], path + "[" + std::to_string(i) + "]", where);
  } else if (auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get()))
      throw InputError(where, path, "'" + path + "' is not a finite number (nan or inf); give a finite value in SI units");
  }
}

// ---------------------------------------------------------------------------------------
// [SECTION] Typed reads
// ---------------------------------------------------------------------------------------
void Section::read_all(const std::string& table_section, SceneSpec& s, std::size_t entry) const {
  for (auto& k : key_table())
    if (table_section == k.section) read(k, s, entry);
}

void Section::read(const Key& k, SceneSpec& s, std::size_t entry) const {
  const toml::node* n = node(k.name);
  const std::string K = key(k.name);
  Value v;
  if (!n) {
    if (k.presence == Presence::Optional) return;
    if (k.presence == Presence::Required) {
      const std::string unit = k.unit;
      std::string msg = "missing required value '" + K + "'";
      if (k.type == KeyType::Number) msg += " (" + unit + ")";
      else if (k.type == KeyType::Vec2) msg += " = [x, y] (" + unit + ")";
      else if (!unit.empty()) msg += " (" + unit + ")";
      c_.fail(self_, K, msg);
    }
    v = k.dyn_def ? k.dyn_def(s, entry) : *k.def;
    if (k.type == KeyType::Choice) {
      const auto& name = std::get<std::string>(v);
      v = Pick{int(std::find(k.choices.begin(), k.choices.end(), name) - k.choices.begin()), name};
    }
  } else {
    v = value_of(k, *n);
  }
  if (k.check) {
    const std::string msg = k.check(s, v);
    if (!msg.empty()) c_.fail(n ? n : self_, K, msg);
  }
  k.set(s, entry, v);
}

// A TOML number (is_number()) as double. toml++'s value<double>() is empty for an integer beyond
// 2^53 (not exact in double), so an integer is converted here, to the nearest double.
static double number_of(const toml::node& n) {
  return n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
}

double Section::number(const Key& k, const toml::node& n) const {
  const std::string K = key(k.name), unit = k.unit;
  if (!n.is_number()) c_.fail(&n, K, "'" + K + "' must be a number (" + unit + "), got " + type_name(n));
  double v = number_of(n);
  if (!std::isfinite(v)) c_.fail(&n, K, "'" + K + "' must be finite");
  if (v < k.lo || v > k.hi || (k.lo_open && v == k.lo)) {
    std::ostringstream os;
    os << "'" << K << "' = " << v << " " << unit << " is out of range: must be " << (k.lo_open ? "> " : ">= ")
       << k.lo;
    if (k.hi < HUGE_VAL) os << " and <= " << k.hi;
    c_.fail(&n, K, os.str());
  }
  return v;
}

Value Section::value_of(const Key& k, const toml::node& n) const {
  const std::string K = key(k.name), unit = k.unit;
  switch (k.type) {
    case KeyType::Number: return number(k, n);
    case KeyType::Integer: {
      if (!n.is_integer()) c_.fail(&n, K, "'" + K + "' must be an integer, got " + type_name(n));
      auto v = n.value<std::int64_t>().value();
      const auto lo = std::int64_t(k.lo), hi = k.hi >= double(INT64_MAX) ? INT64_MAX : std::int64_t(k.hi);
      if (v < lo || v > hi)
        c_.fail(&n, K, "'" + K + "' = " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
      return v;
    }
    case KeyType::Boolean:
      if (!n.is_boolean()) c_.fail(&n, K, "'" + K + "' must be true or false, got " + type_name(n));
      return n.value<bool>().value();
    case KeyType::String:
    case KeyType::Choice: {
      if (!n.is_string()) c_.fail(&n, K, "'" + K + "' must be a string, got " + type_name(n));
      std::string v = n.value<std::string>().value();
      if (k.type == KeyType::String) return v;
      auto it = std::find(k.choices.begin(), k.choices.end(), v);
      if (it == k.choices.end()) {
        std::string near = nearest_key(v, k.choices);
        c_.fail(&n, K, "'" + K + "' = \"" + v + "\" is not one of " + join(k.choices) +
                           (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
      }
      return Pick{int(it - k.choices.begin()), v};
    }
    case KeyType::Strings: {
      std::vector<std::string> out;
      auto* a = n.as_array();
      if (!a) c_.fail(&n, K, "'" + K + "' must be a list of strings, e.g. [\"a\", \"b\"]");
      for (auto& e : *a) {
        if (!e.is_string()) c_.fail(&e, K, "'" + K + "' entries must be strings");
        out.push_back(e.value<std::string>().value());
      }
      return out;
    }
    case KeyType::Numbers: {
      std::vector<double> out;
      auto* a = n.as_array();
      if (!a) c_.fail(&n, K, "'" + K + "' must be a list of numbers");
      for (auto& e : *a) {
        if (!e.is_number()) c_.fail(&e, K, "'" + K + "' entries must be numbers");
        const double v = number_of(e);
        if (!std::isfinite(v)) c_.fail(&e, K, "'" + K + "' entries must be finite numbers (got nan or inf)");
        out.push_back(v);
      }
      return out;
    }
    case KeyType::Vec2: {
      auto* a = n.as_array();
      if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
        c_.fail(&n, K, "'" + K + "' must be a pair of numbers [x, y] (" + unit + ")");
      const Vec2 v{number_of((*a)[0]), number_of((*a)[1])};
      if (!std::isfinite(v.x) || !std::isfinite(v.y))
        c_.fail(&n, K, "'" + K + "' must be finite numbers [x, y] (" + unit + "), got nan or inf");
      return v;
    }
  }
  c_.fail(&n, K, "unknown key type");
}

// ---------------------------------------------------------------------------------------
// [SECTION] Overrides: --set section.key=value (value is TOML; bare words are strings)
// ---------------------------------------------------------------------------------------
void apply_override(toml::table& root, Ctx& ctx, const std::string& ov) {
  auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + ov, ov, "override must look like section.key=value (e.g. fluid.collision=bgk)");
  std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (parts.size() < 2 || parts.size() > 3)
    throw InputError("--set " + ov, path, "override key must be section.key or section.N.key, got '" + path + "'");
  const std::vector<std::string> sections = section_names();
  if (std::find(sections.begin(), sections.end(), parts[0]) == sections.end()) {
    std::string near = nearest_key(parts[0], sections);
    throw InputError("--set " + ov, path, "unknown section '" + parts[0] + "'" +
                                             (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}};  // a bare word, e.g. fluid.collision=bgk
  }
  const toml::node& value = *parsed.get("v");
  auto set_in = [&](toml::table& t, const std::string& k) {
    t.insert_or_assign(k, value);
    ctx.origin[t.get(k)] = path + "=" + text;
  };
  toml::node* sec = root.get(parts[0]);
  bool array_section = false;
  for (auto& si : section_table())
    if (parts[0] == si.name) array_section = si.array;
  if (array_section) {
    auto* arr = sec ? sec->as_array() : nullptr;
    if (arr)  // the file's entries may be anything (inlet = [1]): refused as the file check would
      for (auto& e : *arr)
        if (!e.is_table())
          throw InputError(ctx.where(&e), parts[0], "'" + parts[0] + "' entries must be tables [[" + parts[0] + "]]");
    if (!arr || arr->empty())
      throw InputError("--set " + ov, path, "the scene has no [[" + parts[0] + "]] entry to override");
    if (parts.size() == 3) {
      char* end = nullptr;
      long i = std::strtol(parts[1].c_str(), &end, 10);
      if (parts[1].empty() || *end || i < 0 || std::size_t(i) >= arr->size())
        throw InputError("--set " + ov, path, "entry index '" + parts[1] + "' out of range (the scene has " +
                                                 std::to_string(arr->size()) + " [[" + parts[0] + "]] entries)");
      set_in(*(*arr)[std::size_t(i)].as_table(), parts[2]);
    } else {
      for (auto& e : *arr) set_in(*e.as_table(), parts[1]);
    }
    return;
  }
  if (parts.size() != 2) throw InputError("--set " + ov, path, "override key must be section.key");
  if (!sec) {
    root.insert(parts[0], toml::table{});
    sec = root.get(parts[0]);
    ctx.origin[sec] = path + "=" + text;
  }
  if (!sec->is_table()) throw InputError("--set " + ov, path, "'" + parts[0] + "' is not a table");
  set_in(*sec->as_table(), parts[1]);
}

}  // namespace detail
}  // namespace je::scene
