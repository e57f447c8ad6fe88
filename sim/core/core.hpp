#pragma once
// [SECTION] core: small value types shared by every sim module.
// No module below sim/ includes anything heavier than the standard library from here.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace je {

struct Vec2 {
  double x = 0, y = 0;
  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  constexpr double dot(Vec2 o) const { return x * o.x + y * o.y; }
  constexpr double cross(Vec2 o) const { return x * o.y - y * o.x; }
  double norm() const { return std::sqrt(x * x + y * y); }
  constexpr bool operator==(const Vec2&) const = default;
};

// Thrown for bad input (scene files, overrides, CLI): the app maps it to exit code 2.
// `where` is "file:line" when known, `key` the dotted key ("fluid.viscosity").
struct InputError : std::runtime_error {
  std::string where, key;
  InputError(std::string where_, std::string key_, const std::string& msg)
      : std::runtime_error(msg), where(std::move(where_)), key(std::move(key_)) {}
};

// Thrown by a module below the scene layer (lbm/, dem/, coupling/) for a parameter of its own
// interface ("tau", "mrt.s_e", "inlet[2].segment"): it names that parameter, not a scene key.
// The scene layer (scene::located) maps it to the scene key the parameter comes from and its
// file:line; unmapped, it still reads "lbm.tau: ..." and exits 2 like any InputError.
struct DomainError : InputError {
  std::string module, parameter;
  DomainError(std::string module_, std::string parameter_, const std::string& msg)
      : InputError("", module_ + "." + parameter_, msg), module(std::move(module_)), parameter(std::move(parameter_)) {}
};

// Thrown when a run becomes numerically unstable: the app maps it to exit code 3.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Internal invariant (exit code 1). Use for programming errors, not user input.
inline void ensure(bool ok, const char* what) {
  if (!ok) throw std::logic_error(what);
}

}  // namespace je
