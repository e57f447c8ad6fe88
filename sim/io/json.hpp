#pragma once
// [SECTION] Json: a small ordered JSON value for summary.json and bench output.
// Keys keep insertion order (so summaries diff well); non-finite numbers become null
// (JSON has no NaN); numbers print with 17 significant digits when needed to round-trip.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace je::io {

class Json {
 public:
  using Object = std::vector<std::pair<std::string, Json>>;
  using Array = std::vector<Json>;

  Json() : v_(nullptr) {}
  Json(std::nullptr_t) : v_(nullptr) {}
  Json(bool b) : v_(b) {}
  Json(int i) : v_(double(i)) {}
  Json(long i) : v_(double(i)) {}
  Json(long long i) : v_(double(i)) {}
  Json(unsigned i) : v_(double(i)) {}
  Json(unsigned long i) : v_(double(i)) {}
  Json(unsigned long long i) : v_(double(i)) {}
  Json(double d) : v_(d) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(Array a) : v_(std::move(a)) {}
  template <class T>
  Json(const std::vector<T>& v) : v_(Array(v.begin(), v.end())) {}

  static Json object() { Json j; j.v_ = Object{}; return j; }
  static Json array() { Json j; j.v_ = Array{}; return j; }

  // object access: creates the key (keeps order); converts null to object
  Json& operator[](const std::string& key) {
    if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Object{};
    auto& o = std::get<Object>(v_);
    for (auto& [k, val] : o)
      if (k == key) return val;
    o.emplace_back(key, Json());
    return o.back().second;
  }
  void push_back(Json j) {
    if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Array{};
    std::get<Array>(v_).push_back(std::move(j));
  }
  bool is_null() const { return std::holds_alternative<std::nullptr_t>(v_); }

  std::string dump(int indent = 2) const {
    std::string out;
    write(out, indent, 0);
    out += '\n';
    return out;
  }

 private:
  static void escape(std::string& out, const std::string& s) {
    out += '"';
    for (unsigned char c : s) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
          if (c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            out += b;
          } else {
            out += char(c);
          }
      }
    }
    out += '"';
  }
  void write(std::string& out, int indent, int depth) const {
    auto nl = [&](int d) {
      if (indent <= 0) return;
      out += '\n';
      out.append(std::size_t(indent * d), ' ');
    };
    if (std::holds_alternative<std::nullptr_t>(v_)) {
      out += "null";
    } else if (auto* b = std::get_if<bool>(&v_)) {
      out += *b ? "true" : "false";
    } else if (auto* d = std::get_if<double>(&v_)) {
      if (!std::isfinite(*d)) { out += "null"; return; }
      char buf[40];
      if (*d == std::floor(*d) && std::abs(*d) < 1e15) {
        std::snprintf(buf, sizeof buf, "%.0f", *d);
      } else {
        std::snprintf(buf, sizeof buf, "%.10g", *d);
        if (std::strtod(buf, nullptr) != *d) std::snprintf(buf, sizeof buf, "%.17g", *d);
      }
      out += buf;
    } else if (auto* s = std::get_if<std::string>(&v_)) {
      escape(out, *s);
    } else if (auto* a = std::get_if<Array>(&v_)) {
      bool flat = true;
      for (auto& e : *a) flat = flat && !(std::holds_alternative<Object>(e.v_) || std::holds_alternative<Array>(e.v_));
      out += '[';
      for (std::size_t i = 0; i < a->size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) nl(depth + 1);
        (*a)[i].write(out, indent, depth + 1);
      }
      if (!flat && !a->empty()) nl(depth);
      out += ']';
    } else {
      auto& o = std::get<Object>(v_);
      out += '{';
      for (std::size_t i = 0; i < o.size(); ++i) {
        if (i) out += ',';
        nl(depth + 1);
        escape(out, o[i].first);
        out += indent > 0 ? ": " : ":";
        o[i].second.write(out, indent, depth + 1);
      }
      if (!o.empty()) nl(depth);
      out += '}';
    }
  }

  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> v_;
};

}  // namespace je::io
