// [SECTION] Instability diagnosis: which part failed (fluid or grains), and why.
// Called once, after a guard has thrown (app/run.cpp); costs one fluid guard scan (about one LBM
// step without writes) and one pass over the grains.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/lbm/guard.hpp"
#include "sim/simulation/fluid_part.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/simulation/simulation_impl.hpp"

namespace je::sim {

namespace {

bool is_fluid_report(const std::string& m) { return m.find("LBM:") != std::string::npos; }

// "grain 28 moved ..." (coupling guard) or "grain 3 has a non-finite ..." (check_health): the id
// the report names, -1 if none
long reported_grain(const std::string& m) {
  const std::string tag = "grain ";
  for (std::size_t at = m.find(tag); at != std::string::npos; at = m.find(tag, at + 1)) {
    if (at > 0 && m[at - 1] != ' ' && m[at - 1] != ':') continue;  // "[[grain]]", "grains"
    char* end = nullptr;
    const long id = std::strtol(m.c_str() + at + tag.size(), &end, 10);
    if (end != m.c_str() + at + tag.size()) return id;
  }
  return -1;
}

// A fluid failure inside the bed: the narrowest fluid gap between the hydraulic disks of the
// grains around the failed cell. Seen once (critical_velocity.toml at 6.5 cells per D with
// grains.hydraulic_radius_factor = 1.0: non-positive density in the bed at t = 0.43 s, the same
// scene at 0.8 stable): pores closed to about a cell leave fluid nodes between two moving
// bounce-back surfaces, covered and refilled as the grains shift. That this is the mechanism is a
// hypothesis; the note names the geometry, which is a measurement, and the two knobs.
std::string pore_note(const lbm::GuardReport& r, const dem::Disks& g, double f, double dx) {
  if (r.ok || r.x < 0) return "";
  const double cx = (r.x + 0.5) * dx, cy = (r.y + 0.5) * dx;
  std::vector<std::size_t> near;  // hydraulic surface within 2 cells of the failed cell
  for (std::size_t i = 0; i < g.size(); ++i)
    if (std::hypot(g.x[i] - cx, g.y[i] - cy) - f * g.r[i] <= 2 * dx) near.push_back(i);
  double best = HUGE_VAL;
  std::size_t a = 0, b = 0;
  for (std::size_t p = 0; p < near.size(); ++p)
    for (std::size_t q = p + 1; q < near.size(); ++q) {
      const std::size_t i = near[p], j = near[q];
      const double gap = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) - f * (g.r[i] + g.r[j]);
      if (gap < best) best = gap, a = i, b = j;
    }
  if (!(best < 2 * dx)) return "";
  char t[640];
  std::snprintf(t, sizeof t,
                " [The failed cell lies in a pore of the bed: the fluid gap between the hydraulic disks of grains %zu "
                "and %zu is %.2g cells%s (grains.hydraulic_radius_factor = %.3g). Pores closed to about a cell put fluid "
                "nodes between two moving bounce-back walls; a likely cause here. Fix: lower "
                "grains.hydraulic_radius_factor (0.8 is the paper's) or refine domain.dx.]",
                a, b, best / dx, best < 0 ? ", i.e. they overlap" : "", f);
  return t;
}

}  // namespace

Simulation::Diagnosis Simulation::diagnose(const std::string& reported) const {
  auto& I = *impl_;
  Diagnosis d{"", reported};
  if (!is_fluid_report(reported))
    if (std::string fluid = fluid_health(); !fluid.empty())
      d.text = fluid + " [reported first as a symptom by the grains: " + reported + "]";
  d.failed_part = is_fluid_report(d.text) ? "fluid" : "grains";
  if (!spec_.has(scene::Effect::Coupling) || !I.disks) return d;
  // one guard scan (~one LBM step without writes) for the pore and the light-grain reasoning
  const lbm::GuardReport r = I.fluid ? I.fluid->guard() : lbm::GuardReport{};
  if (!(spec_.grains.density < spec_.fluid.density)) {
    if (d.failed_part == "fluid") d.text += pore_note(r, *I.disks, spec_.grains.hydraulic_radius_factor, spec_.dx);
    return d;
  }

  // Light coupled grains (preflight accepted them above its measured limit, preflight.cpp
  // check_light_grains): the added-mass instability starts at the grain, so the fluid fails at
  // or next to it. Implicated: the grain a guard names, and every grain whose surface lies within
  // one diameter of the cell where the fluid guard found the worst state.
  const dem::Disks& g = *I.disks;
  std::vector<std::size_t> ids;
  const long named = reported_grain(d.text);
  if (named >= 0 && std::size_t(named) < g.size()) ids.push_back(std::size_t(named));
  {
    if (!r.ok && r.x >= 0) {
      const double cx = (r.x + 0.5) * spec_.dx, cy = (r.y + 0.5) * spec_.dx;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double gap = std::hypot(g.x[i] - cx, g.y[i] - cy) - g.r[i];
        if (gap <= 2 * g.r[i] && (ids.empty() || ids.front() != i)) ids.push_back(i);
      }
    }
  }
  const double ratio = spec_.grains.density / spec_.fluid.density;
  char b[700];
  if (ids.empty()) {
    std::snprintf(b, sizeof b,
                  " [The grains are lighter than the fluid (grains.density / fluid.density = %.3g), but none is at "
                  "the failed cell: the fluid is the likely cause.]",
                  ratio);
    d.text += b;
    return d;
  }
  std::string list;
  for (std::size_t k = 0; k < ids.size() && k < 8; ++k) list += (k ? ", " : "") + std::to_string(ids[k]);
  if (ids.size() > 8) list += " and " + std::to_string(ids.size() - 8) + " more";
  const double rh_cells = g.r[ids.front()] * spec_.grains.hydraulic_radius_factor / spec_.dx;
  std::snprintf(b, sizeof b,
                "grain%s %s (lighter than the fluid: grains.density / fluid.density = %.3g, hydraulic radius %.3g "
                "cells): added-mass instability of the explicit grain-fluid coupling (the fluid force of one LBM "
                "step, reacting to the grain's last velocity, moves it in the next; a grain lighter than the fluid "
                "it carries along overshoots, and the error grows each step). Fix: raise grains.density towards "
                "fluid.density = %.4g kg/m^3, or refine domain.dx (more cells per grain). What the guards saw: ",
                ids.size() > 1 ? "s" : "", list.c_str(), ratio, rh_cells, spec_.fluid.density);
  d.failed_part = "grains";
  d.text = b + d.text;
  return d;
}

}  // namespace je::sim
