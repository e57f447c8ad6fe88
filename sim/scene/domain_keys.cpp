// Lower layers (lbm/, dem/, coupling/) refuse a parameter of their own interface with a
// je::DomainError ("lbm" "mrt.s_e"); this maps it to the scene key the parameter is made from,
// so the user reads the key and the line they can change.
#include <string>

#include "sim/scene/parse.hpp"

namespace je::scene {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "inlet[3].segment" -> "inlet[3]" (the entry), "" if `p` is not an inlet parameter
std::string inlet_entry(const std::string& p) {
  if (p.rfind("inlet[", 0) != 0) return "";
  return p.substr(0, p.find(']') + 1);
}

}  // namespace

std::string scene_key_of(const SceneSpec& s, const DomainError& e) {
  const std::string& p = e.parameter;
  if (e.module == "lbm") {
    // tau = 1/2 + 3 nu dt / dx^2 (lattice units): the viscosity is the key that names it
    if (p == "tau") return "fluid.viscosity";
    if (p == "trt.lambda" || p == "trt.omega_minus") return "fluid.trt_magic";
    if (p == "mrt.s_e") return "fluid.s_e";
    if (p == "mrt.s_eps") return "fluid.s_eps";
    if (p == "mrt.s_q") return s.fluid.mrt_magic_sq ? "fluid.mrt_magic_sq" : "fluid.s_q";
    if (p == "collision") return "fluid.collision";
    if (p == "sides.x") return "boundary.left";
    if (p == "sides.y") return "boundary.bottom";
    if (const std::string in = inlet_entry(p); !in.empty())
      return in + (ends_with(p, ".side") ? ".side" : ".width");
    return "boundary";  // outlet treatment: no scene key of its own
  }
  if (e.module == "coupling") return p == "time_step" ? "fluid.lattice_speed" : "coupling.max_subcycles";
  if (e.module == "dem") {
    if (p == "subcycles") return "coupling.max_subcycles";
    if (p == "density") return "grains.density";
    if (p == "bed.mean_diameter" || p == "bed.polydispersity") return "grains." + p.substr(4);
    if (p == "bed.height") return "grains.bed_height";
    if (p == "bed.width") return "domain.size";
    if (p == "bed.contact.viscous_cap") return "grains.deposition_viscous_cap";
    // contact law parameters ("grains.contact.kn", "bed.contact.mu", ...)
    static const std::pair<const char*, const char*> kContact[] = {
        {".kn", "grains.kn"}, {".ks", "grains.ks"}, {".kt", "grains.kt"}, {".mu", "grains.friction"},
        {".mu_roll", "grains.rolling_friction"}, {".k_roll", "grains.rolling_viscosity"},
        {".viscous_cap", "grains.viscous_cap"}};
    for (auto& [tail, key] : kContact)
      if (ends_with(p, tail)) return key;
    if (ends_with(p, "damping_ratio") || p == "restitution")
      return s.grains.contact.eta_n ? "grains.eta_n" : "grains.restitution";
    return "grains";
  }
  return "";
}

}  // namespace je::scene
