// Study file -> cases: parsing and validation of a study (every case through the scene
// parser), the Cartesian product of its grid in a fixed order, and the results.csv columns.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "app/sweep.hpp"
#include "sim/core/core.hpp"
#include "sim/io/files.hpp"
#include "sim/scene/parse.hpp"

namespace je::app {
namespace fs = std::filesystem;
// Result keys of the run contract (results.tsv) that always get a column, so that the column
// set of results.csv does not depend on which cases happened to finish first.
const std::vector<std::string> kResultKeys = {
    "onset.moved", "onset.time_s",      "onset.x_m", "onset.x_over_H", "onset.inlet_velocity_m_per_s",
    "onset.grain_id", "free_jet.exponent", "steps",     "wall_time_s"};

namespace {

// ---------------------------------------------------------------------------------------
// [SECTION] Study file
// ---------------------------------------------------------------------------------------
struct StudyCtx {
  std::string file;
  std::string where(const toml::node* n) const {
    if (n && n->source().begin.line > 0) return file + ":" + std::to_string(n->source().begin.line);
    return file;
  }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    throw InputError(where(n), key, msg);
  }
};

// TOML text of a value, as `--set key=TEXT` expects it (the scene parser reads it as TOML).
// Floats keep a '.' or exponent so that 2.0 stays a float; shortest round-trip digits.
std::string toml_text(const toml::node& n) {
  if (auto* f = n.as_floating_point()) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, f->get());
    std::string s(buf, r.ptr);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // n: inf / nan
    return s;
  }
  if (auto* i = n.as_integer()) return std::to_string(i->get());
  if (auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  std::ostringstream os;
  if (auto* s = n.as_string()) os << *s;        // quoted and escaped by toml++
  else if (auto* a = n.as_array()) os << *a;    // inline array, e.g. [ 0.1, 0.2 ]
  else throw std::logic_error("toml_text: unsupported node");
  return os.str();
}

bool valid_key(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find('.') == std::string::npos) return false;
  if (k.find("..") != std::string::npos) return false;
  return std::all_of(k.begin(), k.end(), [](char c) { return std::isalnum((unsigned char)c) || c == '_' || c == '.'; });
}

// Flattens [grid] / [set]: quoted dotted keys ("grains.mean_diameter" = ...) and nested tables
// (grains.mean_diameter = ... written without quotes) both give "grains.mean_diameter".
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table()) flatten(*sub, key, out);
    else out.emplace_back(key, &v);
  }
}

int line_of(const toml::node* n) { return n ? int(n->source().begin.line) : 0; }

std::vector<std::pair<std::string, const toml::node*>> flat_section(const toml::table& root, const char* name,
                                                                    const StudyCtx& c) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  auto* n = root.get(name);
  if (!n) return out;
  if (!n->is_table()) c.fail(n, name, std::string("'") + name + "' must be a table [" + name + "]");
  flatten(*n->as_table(), "", out);
  // File order, not toml++'s alphabetical order: the user decides which key varies slowest.
  std::stable_sort(out.begin(), out.end(),
                   [](auto& a, auto& b) { return line_of(a.second) < line_of(b.second); });
  for (auto& [k, v] : out)
    if (!valid_key(k))
      c.fail(v, k, "'" + k + "' is not a scene key: write \"section.key\" (e.g. \"fluid.viscosity\")");
  return out;
}

// Maps a scene-parser error raised by an override back to the study line that made it.
[[noreturn]] void rethrow_scene_error(const InputError& e, const Study& s, const Case* c,
                                      const std::map<std::string, int>& lines, int base_line) {
  std::string where = e.where, key = e.key;
  const std::string case_note = c ? " (case " + c->id + ")" : "";
  if (where.rfind("--set ", 0) == 0) {
    std::string path = where.substr(6, where.find('=') - 6);
    auto it = lines.find(path);
    throw InputError(s.file + ":" + std::to_string(it != lines.end() ? it->second : 0), key.empty() ? path : key,
                     std::string(e.what()) + case_note);
  }
  if (where == s.base_scene || where.empty())  // the base file itself could not be opened
    throw InputError(s.file + ":" + std::to_string(base_line), "study.base", std::string(e.what()));
  throw InputError(where, key, std::string("base scene: ") + e.what() + case_note);
}

}  // namespace

Study parse_study_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                       bool check_scene) {
  StudyCtx c{file_name};
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    throw InputError(file_name + ":" + std::to_string(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  const std::vector<std::string> sections = {"study", "grid", "set"};
  for (auto&& [k, v] : root) {
    std::string ks(k.str());
    if (std::find(sections.begin(), sections.end(), ks) == sections.end()) {
      std::string near = scene::nearest_key(ks, sections);
      c.fail(&v, ks, "unknown section '" + ks + "'" +
                         (near.empty() ? "; a study has [study], [grid] and [set]" : "; did you mean '" + near + "'?"));
    }
  }
  Study s;
  s.file = file_name;
  auto* st_node = root.get("study");
  if (!st_node || !st_node->is_table())
    c.fail(st_node, "study", "missing [study] table (name, base, metric, group_by)");
  const toml::table& st = *st_node->as_table();
  const std::vector<std::string> keys = {"name", "base", "metric", "group_by", "description"};
  for (auto&& [k, v] : st) {
    std::string ks(k.str());
    if (std::find(keys.begin(), keys.end(), ks) == keys.end()) {
      std::string near = scene::nearest_key(ks, keys);
      c.fail(&v, "study." + ks, "unknown key 'study." + ks + "'" +
                                    (near.empty() ? "; valid keys: name, base, metric, group_by, description"
                                                  : "; did you mean 'study." + near + "'?"));
    }
  }
  auto str = [&](const char* k) {
    auto* n = st.get(k);
    if (!n) c.fail(st_node, std::string("study.") + k, std::string("missing required value 'study.") + k + "'");
    if (!n->is_string()) c.fail(n, std::string("study.") + k, std::string("'study.") + k + "' must be a string");
    return n->value<std::string>().value();
  };
  s.name = str("name");
  if (s.name.empty() || s.name.find_first_of("/\\ \t") != std::string::npos)
    c.fail(st.get("name"), "study.name", "'study.name' must be a non-empty word without spaces or slashes (it names the output folder)");
  const std::string base = str("base");
  const int base_line = line_of(st.get("base"));
  fs::path bp(base);
  s.base_scene = (bp.is_absolute() ? bp : fs::absolute(fs::path(base_dir) / bp)).lexically_normal().string();
  s.metric = str("metric");
  if (s.metric.empty() || s.metric.find_first_of(" \t,") != std::string::npos)
    c.fail(st.get("metric"), "study.metric", "'study.metric' must be a result key such as \"onset.inlet_velocity_m_per_s\"");

  std::map<std::string, int> lines;  // key -> study line, for error messages
  for (auto& [k, v] : flat_section(root, "grid", c)) {
    GridAxis ax{k, {}, line_of(v)};
    auto* a = v->as_array();
    if (!a || a->empty())
      c.fail(v, k, "grid entry '" + k + "' must be a non-empty list of values, e.g. \"" + k + "\" = [1, 2]");
    std::set<std::string> seen;
    for (auto& e : *a) {
      if (e.is_table() || e.is_date_time() || e.is_date() || e.is_time())
        c.fail(&e, k, "grid values of '" + k + "' must be numbers, strings, booleans or lists");
      std::string t = toml_text(e);
      if (!seen.insert(t).second) c.fail(&e, k, "grid value " + t + " appears twice in '" + k + "'");
      ax.values.push_back(t);
    }
    lines[k] = ax.line;
    s.grid.push_back(std::move(ax));
  }
  if (s.grid.empty()) c.fail(root.get("grid"), "grid", "missing or empty [grid]: a study varies at least one key, e.g. \"scene.seed\" = [1, 2, 3]");
  for (auto& [k, v] : flat_section(root, "set", c)) {
    if (lines.count(k)) c.fail(v, k, "'" + k + "' is both in [set] and in [grid]; keep one");
    if (v->is_date_time() || v->is_date() || v->is_time()) c.fail(v, k, "unsupported value type for '" + k + "'");
    s.fixed_set.push_back(k + "=" + toml_text(*v));
    lines[k] = line_of(v);
  }
  if (auto* g = st.get("group_by")) {
    auto* a = g->as_array();
    if (!a) c.fail(g, "study.group_by", "'study.group_by' must be a list of grid keys, e.g. [\"grains.mean_diameter\"]");
    for (auto& e : *a) {
      if (!e.is_string()) c.fail(&e, "study.group_by", "'study.group_by' entries must be strings (grid keys)");
      std::string k = e.value<std::string>().value();
      bool in_grid = std::any_of(s.grid.begin(), s.grid.end(), [&](auto& ax) { return ax.key == k; });
      if (!in_grid) {
        std::vector<std::string> gk;
        for (auto& ax : s.grid) gk.push_back(ax.key);
        std::string near = scene::nearest_key(k, gk);
        c.fail(&e, "study.group_by", "group_by key '" + k + "' is not a [grid] key" +
                                         (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      if (std::find(s.group_by.begin(), s.group_by.end(), k) != s.group_by.end())
        c.fail(&e, "study.group_by", "'" + k + "' appears twice in 'study.group_by'");
      s.group_by.push_back(k);
    }
  } else {
    for (auto& ax : s.grid)
      if (ax.key != "scene.seed") s.group_by.push_back(ax.key);
  }

  if (check_scene) {
    // Every case through the scene parser: bad values (negative viscosity, a typo in a key)
    // are reported now, with the study line, instead of as exit code 2 of case 17 later.
    try {
      scene::load_scene(s.base_scene, s.fixed_set);
    } catch (const InputError& e) {
      rethrow_scene_error(e, s, nullptr, lines, base_line);
    }
    for (auto& cs : expand_cases(s)) {
      try {
        scene::load_scene(s.base_scene, case_overrides(s, cs));
      } catch (const InputError& e) {
        rethrow_scene_error(e, s, &cs, lines, base_line);
      }
    }
  }
  return s;
}

Study load_study(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path, "", "cannot open study file '" + path + "'");
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::exception&) {
    throw InputError(path, "", "cannot open study file '" + path + "'");
  }
  fs::path dir = fs::path(path).parent_path();
  return parse_study_text(text, path, dir.empty() ? "." : dir.string(), true);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Cases
// ---------------------------------------------------------------------------------------
std::string grid_value_label(const std::string& t) {
  if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front()) return t.substr(1, t.size() - 2);
  return t;
}

namespace {
std::string sanitise(const std::string& s) {
  std::string o;
  for (char ch : s) {
    bool ok = std::isalnum((unsigned char)ch) || ch == '.' || ch == '-' || ch == '+' || ch == '=' || ch == '_';
    o += ok ? ch : '-';
  }
  return o;
}
}  // namespace

std::vector<Case> expand_cases(const Study& s) {
  std::size_t n = 1;
  for (auto& ax : s.grid) n *= ax.values.size();
  const int width = std::max<int>(3, int(std::to_string(n ? n - 1 : 0).size()));
  std::vector<Case> out;
  out.reserve(n);
  std::vector<std::size_t> idx(s.grid.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    // Mixed-radix counter, last axis fastest: nested loops in file order.
    std::size_t r = k;
    for (std::size_t a = s.grid.size(); a-- > 0;) {
      idx[a] = r % s.grid[a].values.size();
      r /= s.grid[a].values.size();
    }
    Case c;
    c.index = int(k);
    std::string num = std::to_string(k);
    c.id = "c" + std::string(std::size_t(width) - std::min<std::size_t>(width, num.size()), '0') + num;
    for (std::size_t a = 0; a < s.grid.size(); ++a) {
      c.values.push_back(s.grid[a].values[idx[a]]);
      c.id += "_" + sanitise(s.grid[a].key + "=" + grid_value_label(c.values.back()));
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> case_overrides(const Study& s, const Case& c) {
  std::vector<std::string> o = s.fixed_set;
  for (std::size_t a = 0; a < s.grid.size(); ++a) o.push_back(s.grid[a].key + "=" + c.values[a]);
  return o;
}

namespace {
// Two grid values name the same point: equal as numbers when both read fully as numbers
// ("1e-3" and "0.001"), else equal as labels ("\"bgk\"" and bgk).
bool same_value(const std::string& a, const std::string& b) {
  auto number = [](const std::string& t, double* v) {
    if (t.empty()) return false;
    char* end = nullptr;
    *v = std::strtod(t.c_str(), &end);
    return end == t.c_str() + t.size() && std::isfinite(*v);
  };
  double x = 0, y = 0;
  if (number(a, &x) && number(b, &y)) return x == y;
  return grid_value_label(a) == grid_value_label(b);
}
}  // namespace

std::vector<bool> select_cases(const Study& s, const std::vector<Case>& cases, const std::vector<std::string>& only) {
  std::vector<bool> keep(cases.size(), true);
  for (const std::string& o : only) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= o.size())
      throw InputError("--only", o, "--only takes KEY=V1,V2,... (a grid key of the study and some of its values), got '" +
                                        o + "'");
    const std::string key = o.substr(0, eq);
    std::size_t a = 0;
    while (a < s.grid.size() && s.grid[a].key != key) ++a;
    if (a == s.grid.size()) {
      std::string keys;
      for (auto& ax : s.grid) keys += (keys.empty() ? "" : ", ") + ax.key;
      throw InputError("--only", key, "'" + key + "' is not a grid key of study '" + s.name + "' (" + s.file +
                                          "); its grid keys: " + keys);
    }
    std::vector<std::string> wanted;
    std::string rest = o.substr(eq + 1);
    for (std::size_t from = 0;;) {
      const auto comma = rest.find(',', from);
      std::string v = rest.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
      while (!v.empty() && std::isspace((unsigned char)v.front())) v.erase(v.begin());
      while (!v.empty() && std::isspace((unsigned char)v.back())) v.pop_back();
      if (v.empty()) throw InputError("--only", key, "empty value in '" + o + "'");
      bool on_axis = false;
      for (auto& g : s.grid[a].values) on_axis = on_axis || same_value(v, g);
      if (!on_axis) {
        std::string vals;
        for (auto& g : s.grid[a].values) vals += (vals.empty() ? "" : ", ") + grid_value_label(g);
        throw InputError("--only", key, "'" + v + "' is not a value of grid key '" + key + "' in study '" + s.name +
                                            "'; its values: " + vals);
      }
      wanted.push_back(v);
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    for (std::size_t k = 0; k < cases.size(); ++k) {
      bool hit = false;
      for (auto& v : wanted) hit = hit || same_value(v, cases[k].values[a]);
      keep[k] = keep[k] && hit;
    }
  }
  return keep;
}

bool case_is_final(const std::string& status, int exit_code) {
  return status == "ok" || (status == "failed" && (exit_code == 2 || exit_code == 3));
}

std::vector<std::string> result_columns(const Study& s) {
  std::vector<std::string> cols = {"case_id"};
  for (auto& ax : s.grid) cols.push_back(ax.key);
  cols.push_back("status");
  cols.push_back("exit_code");
  for (auto& k : kResultKeys) cols.push_back(k);
  if (std::find(kResultKeys.begin(), kResultKeys.end(), s.metric) == kResultKeys.end()) cols.push_back(s.metric);
  cols.push_back("case_wall_time_s");  // measured by the driver (also for failed cases)
  return cols;
}

}  // namespace je::app
