#pragma once
// [SECTION] Effects: what a scene simulates. Declared in the scene, never inferred.
// Dependencies are data (one table); the step plan is built from the set.
#include <array>
#include <bitset>
#include <string>
#include <string_view>
#include <vector>

namespace je::scene {

enum class Effect : int { Fluid = 0, Obstacles, Grains, Gravity, RollingFriction, Coupling, kCount };
inline constexpr int kEffectCount = static_cast<int>(Effect::kCount);
inline constexpr std::array<std::string_view, kEffectCount> kEffectNames = {
    "fluid", "obstacles", "grains", "gravity", "rolling_friction", "coupling"};

struct EffectRule {
  Effect effect;
  std::vector<Effect> needs;
  const char* why;
};
// coupling needs fluid + grains; obstacles are seen only by the fluid; rolling friction is a
// grain contact law part; gravity acts on grains only (the fluid carries no gravity: its
// hydrostatic background is not simulated and pressures are relative to it).
inline const std::vector<EffectRule>& effect_rules() {
  static const std::vector<EffectRule> r = {
      {Effect::Coupling, {Effect::Fluid, Effect::Grains}, "the fluid acts on moving grains"},
      {Effect::Obstacles, {Effect::Fluid}, "fixed disks are boundaries of the fluid"},
      {Effect::RollingFriction, {Effect::Grains}, "rolling friction is part of the grain contact law"},
      {Effect::Gravity, {Effect::Grains}, "gravity acts on grains (the fluid has none)"},
  };
  return r;
}

class EffectSet {
 public:
  bool has(Effect e) const { return bits_.test(static_cast<int>(e)); }
  void set(Effect e) { bits_.set(static_cast<int>(e)); }
  bool empty() const { return bits_.none(); }
  bool contains_all(const std::vector<Effect>& es) const {
    for (auto e : es) if (!has(e)) return false;
    return true;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (int i = 0; i < kEffectCount; ++i)
      if (bits_.test(i)) v.emplace_back(kEffectNames[i]);
    return v;
  }
  std::string joined() const {
    std::string s;
    for (auto& n : names()) s += (s.empty() ? "" : " ") + n;
    return s;
  }

  bool operator==(const EffectSet&) const = default;

 private:
  std::bitset<kEffectCount> bits_;
};

inline bool effect_from_name(std::string_view n, Effect& out) {
  for (int i = 0; i < kEffectCount; ++i)
    if (kEffectNames[i] == n) { out = static_cast<Effect>(i); return true; }
  return false;
}

}  // namespace je::scene
