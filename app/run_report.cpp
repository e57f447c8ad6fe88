// `jeterosion run` / `check`: the summary's JSON blocks (scene echo, units, plan), the time
// table, the results block, notes and warnings, and `check`'s grain count and snapping note.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "app/run_parts.hpp"
#include "sim/scene/parse.hpp"

namespace je::app::run_parts {

io::Json units_json(const units::Preflight& p) {
  io::Json j = io::Json::object();
  for (auto& r : p.rows) {
    io::Json e = io::Json::object();
    e["value"] = r.value;
    e["unit"] = r.unit;
    e["label"] = r.label;
    j[r.key] = e;
  }
  return j;
}

io::Json scene_echo(const scene::SceneSpec& s) {
  io::Json j = io::Json::object();
  j["file"] = s.file;
  j["name"] = s.name;
  j["effects"] = s.effects.names();
  j["duration_s"] = s.duration;
  j["seed"] = double(s.seed);
  j["domain_size_m"] = std::vector<double>{s.lx, s.ly};
  j["dx_m"] = s.dx;
  if (s.has(scene::Effect::Fluid)) {
    j["fluid"]["density_kg_per_m3"] = s.fluid.density;
    j["fluid"]["viscosity_m2_per_s"] = s.fluid.viscosity;
    j["fluid"]["collision"] = scene::name_of(s.fluid.collision);
    j["fluid"]["lattice_speed_m_per_s"] = s.fluid.lattice_speed;
    j["fluid"]["precision"] = scene::name_of(s.fluid.precision);
    io::Json b = io::Json::object();
    for (int i = 0; i < 4; ++i) b[scene::name_of(scene::Side(i))] = scene::name_of(s.sides[i]);
    j["boundary"] = b;
    io::Json ins = io::Json::array();
    for (auto& in : s.inlets) {
      io::Json e = io::Json::object();
      e["side"] = scene::name_of(in.side);
      e["center_m"] = in.center;
      e["width_m"] = in.width;
      e["profile"] = scene::name_of(in.profile);
      e["velocity_m_per_s"] = in.velocity;
      e["ramp_m_per_s2"] = in.ramp;
      e["ramp_start_s"] = in.ramp_start;
      ins.push_back(e);
    }
    j["inlets"] = ins;
  }
  if (s.has(scene::Effect::Grains) || s.has(scene::Effect::Obstacles)) {
    j["grains"]["density_kg_per_m3"] = s.grains.density;
    j["grains"]["kn_N_per_m_per_m"] = s.grains.contact.kn;
    j["grains"]["ks_N_s_per_m_per_m"] = s.grains.contact.ks;
    j["grains"]["friction"] = s.grains.contact.friction;
    j["grains"]["rolling_friction"] = s.grains.contact.rolling_friction;
    j["grains"]["hydraulic_radius_factor"] = s.grains.hydraulic_radius_factor;
  }
  if (s.has(scene::Effect::Coupling)) {
    j["coupling"]["wall"] = scene::name_of(s.coupling.wall);
    j["coupling"]["max_subcycles"] = s.coupling.max_subcycles;
  }
  j["overrides"] = s.overrides;
  return j;
}

io::Json plan_json(const sim::StepPlan& plan) {
  io::Json a = io::Json::array();
  double total = plan.total_seconds();
  for (auto& st : plan.stages()) {
    io::Json e = io::Json::object();
    e["stage"] = st.name;
    std::vector<std::string> needs;
    for (auto n : st.needs) needs.emplace_back(scene::kEffectNames[int(n)]);
    e["needs"] = needs;
    e["subcycled"] = st.repeat_block != 0;
    e["calls"] = double(st.calls);
    e["seconds"] = st.seconds;
    e["share"] = total > 0 ? st.seconds / total : 0.0;
    a.push_back(e);
  }
  return a;
}

void print_plan(const sim::Simulation& sim) {
  std::printf("step plan (effects: %s; DEM sub-cycles per LBM step: %d)\n", sim.spec().effects.joined().c_str(),
              sim.plan().subcycles());
  for (auto& st : sim.plan().stages()) std::printf("  %s%s\n", st.name.c_str(), st.repeat_block ? "  (x n_sub)" : "");
}

void print_breakdown(const sim::Simulation& sim, double frames_s, double wall) {
  std::printf("time per stage (wall %.2f s)\n", wall);
  for (auto& st : sim.plan().stages())
    std::printf("  %-24s %9.3f s  %5.1f %%\n", st.name.c_str(), st.seconds, wall > 0 ? 100 * st.seconds / wall : 0);
  std::printf("  %-24s %9.3f s  %5.1f %%\n", "output.frames", frames_s, wall > 0 ? 100 * frames_s / wall : 0);
}

// ---------------------------------------------------------------------------------------
// [SECTION] Results block: the scene kind's key results, read from the run's own results
// (Simulation::results(): its flat scalars, and its JSON for the values that have no scalar).
// ---------------------------------------------------------------------------------------
double scalar(const sim::Simulation& sim, const std::string& key, double fallback) {
  for (auto& [k, v] : sim.scalars())
    if (k == key) return v;
  return fallback;
}

// the first movers of results()["onset"]["first_movers"], in onset order
std::vector<Mover> first_movers(const io::Json& r) {
  std::vector<Mover> v;
  const io::Json::json_pointer list("/onset/first_movers");
  if (!r.contains(list) || !r.at(list).is_array()) return v;
  for (auto& m : r.at(list))
    v.push_back({io::number_at(m, "/id"), io::number_at(m, "/time_s"), io::number_at(m, "/x_over_H"),
                 io::number_at(m, "/inlet_velocity_m_per_s")});
  return v;
}

std::string mover_line(const Mover& m) {
  char b[200];
  std::snprintf(b, sizeof b, "grain %.0f at t = %.4f s, x/H = %+.2f, inlet velocity U = %.3f m/s", m.id, m.t,
                m.x_over_H, m.u);
  return b;
}

void print_results(const sim::Simulation& sim, const io::Json& r, const std::string& stop_reason) {
  const auto& s = sim.spec();
  std::printf("results (t = %.6g s)\n", sim.time());
  bool any = false;
  if (r.contains("onset")) {
    any = true;
    const auto mv = first_movers(r);
    if (mv.empty())
      std::printf("  onset: no grain moved (threshold %.3g of its diameter; %.0f candidates)\n", s.onset.threshold,
                  scalar(sim, "onset.candidate_count", 0));
    for (std::size_t k = 0; k < mv.size() && k < 3; ++k)
      std::printf("  %s mover: %s\n", k == 0 ? "first " : k == 1 ? "second" : "third ", mover_line(mv[k]).c_str());
    const double rp = scalar(sim, "onset.runner_up_progress");
    if (!mv.empty() && std::isfinite(rp))
      std::printf("  runner-up at the first mover's detection: grain %.0f at %.0f %% of the threshold\n",
                  scalar(sim, "onset.runner_up_id"), 100 * rp);
    const double tm = scalar(sim, "onset.time_margin_s");
    if (std::isfinite(tm)) std::printf("  time margin between the first two movers: %.4g s\n", tm);
  }
  if (std::isfinite(scalar(sim, "free_jet.exponent"))) {
    any = true;
    std::printf("  free jet: centreline decay exponent %.4f +- %.4f (standard error; Bickley theory -1/3)\n",
                scalar(sim, "free_jet.exponent"), io::number_at(r, "/free_jet/exponent_se"));
    std::printf("  free jet: virtual origin lambda = %.4g m (%.3g nozzle widths)\n", scalar(sim, "free_jet.lambda_m"),
                scalar(sim, "free_jet.lambda_over_b"));
  }
  if (std::isfinite(scalar(sim, "bed.peak_wall_shear_Pa"))) {
    any = true;
    std::printf("  bed: peak wall shear %.4g Pa at x/H = %+.2f\n", scalar(sim, "bed.peak_wall_shear_Pa"),
                scalar(sim, "bed.peak_wall_shear_x_over_H"));
    std::printf("  bed: peak pressure %.4g Pa at x/H = %+.2f\n", scalar(sim, "bed.peak_pressure_Pa"),
                scalar(sim, "bed.peak_pressure_x_over_H"));
  }
  if (std::isfinite(scalar(sim, "obstacles.drag_coefficient"))) {
    any = true;
    std::printf("  obstacles: drag coefficient c_D = %.4f, lift coefficient c_L = %.4f (per unit depth, mean inlet "
                "velocity %.4g m/s)\n",
                scalar(sim, "obstacles.drag_coefficient"), scalar(sim, "obstacles.lift_coefficient"),
                io::number_at(r, "/obstacles/reference_velocity_m_per_s"));
  }
  if (std::isfinite(scalar(sim, "steady.reached")))
    std::printf("  steady state: %s (watched value %.6g)\n", scalar(sim, "steady.reached") > 0 ? "reached" : "not reached",
                scalar(sim, "steady.value"));
  if (std::isfinite(scalar(sim, "grains.max_speed_m_per_s"))) {
    any = true;
    std::printf("  grains: fastest %.4g m/s; %.0f left the domain\n", scalar(sim, "grains.max_speed_m_per_s"),
                scalar(sim, "grains.left_domain_count", 0));
  }
  if (!any) std::printf("  (this scene has no analysis; see series/ and summary.json)\n");
  std::printf("  stop reason: %s\n", stop_reason.c_str());
}

// The domain snapped to whole cells is expected (a size that is not a multiple of dx) and
// harmless; Simulation lists it with its warnings, the run prints it as a note (as `check` does).
bool is_note(const std::string& w) { return w.rfind("domain snapped to whole cells", 0) == 0; }
std::vector<std::string> build_notes(const sim::Simulation& sim) {
  std::vector<std::string> v;
  for (auto& w : sim.warnings())
    if (is_note(w)) v.push_back(w);
  return v;
}
std::vector<std::string> run_warnings(const sim::Simulation& sim) {
  std::vector<std::string> v;
  for (auto& w : sim.warnings())
    if (!is_note(w)) v.push_back(w);
  return v;
}

// `check`: the grains the run will have. A bed file or [[grain]] list is counted (the file is
// read, nothing is built); a generated bed is estimated from its area and size distribution as
// preflight's memory estimate does (sim/units/preflight.cpp estimate_memory: bed area x packing
// fraction 0.85 / mean disk area), since check deposits no bed.
double generated_bed_estimate(const scene::SceneSpec& s) {
  const double d = s.grains.mean_diameter, pd = s.grains.polydispersity;
  const double dmin = 2 * d / (1 + pd), dmax = pd * dmin;
  const double area = 0.25 * std::numbers::pi * (d * d + (dmax - dmin) * (dmax - dmin) / 12);
  return 0.85 * s.lx * s.grains.bed_height / area;
}

double print_grain_count(const scene::SceneSpec& s) {
  double n = 0;
  const bool generated = s.grains.mean_diameter > 0 && s.grains.bed_file.empty();
  auto estimate_line = [&](const char* what, std::size_t explicit_n) {
    std::printf("%s: about %.0f (estimated from the generated bed's area %.4g x %.4g m and its sizes: mean diameter "
                "%.4g m, polydispersity %.3g%s; `run` deposits the bed and counts them)\n",
                what, generated_bed_estimate(s) + double(explicit_n), s.lx, s.grains.bed_height, s.grains.mean_diameter,
                s.grains.polydispersity, explicit_n ? ", plus the explicit entries" : "");
  };
  if (s.has(scene::Effect::Grains)) {
    if (generated) {
      estimate_line("grains", s.grains.list.size());
      n = generated_bed_estimate(s) + double(s.grains.list.size());
    } else {  // a bed file and/or [[grain]] entries: counted (no generation on this path)
      n = double(sim::load_grains(s).size());
      std::printf("grains: %.0f (%s)\n", n,
                  s.grains.bed_file.empty() ? "[[grain]] entries" : ("bed file " + s.grains.bed_file).c_str());
    }
  }
  if (s.has(scene::Effect::Obstacles)) {
    if (s.obstacle_bed.empty() && s.grains.mean_diameter > 0 && !s.has(scene::Effect::Grains))
      estimate_line("fixed disks", s.obstacles.size());  // a generated fixed bed
    else
      std::printf("fixed disks: %zu (%s)\n", sim::load_fixed_disks(s).size(),
                  s.obstacle_bed.empty() ? "[[obstacle]] entries" : ("bed file " + s.obstacle_bed).c_str());
  }
  return n;
}

// `check`: the lattice has whole cells; the run snaps the domain to them (sim/simulation), and
// check says so beforehand. A note, not a warning.
void print_snapping(const scene::SceneSpec& s) {
  if (!s.has(scene::Effect::Fluid)) return;
  const double lx = std::lround(s.lx / s.dx) * s.dx, ly = std::lround(s.ly / s.dx) * s.dx;
  if (std::abs(lx - s.lx) > 1e-9 * s.lx || std::abs(ly - s.ly) > 1e-9 * s.ly)
    std::printf("domain: snapped to whole cells, %.6g x %.6g m (was %.6g x %.6g m; %ld x %ld cells of %.6g m)\n", lx, ly,
                s.lx, s.ly, std::lround(s.lx / s.dx), std::lround(s.ly / s.dx), s.dx);
  else
    std::printf("domain: %.6g x %.6g m = %ld x %ld whole cells of %.6g m (no snapping)\n", s.lx, s.ly,
                std::lround(s.lx / s.dx), std::lround(s.ly / s.dx), s.dx);
}

}  // namespace je::app::run_parts
