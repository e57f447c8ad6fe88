// Simulation: builds State + StepPlan from the scene's effects and runs it.
// [SECTION] Build  [SECTION] Step (the fluid part, templated on precision: fluid_part.hpp)
// The observers (fields, view, series, results) are in simulation_observers.cpp, the state
// (Simulation::Impl) in simulation_impl.hpp, the checkpoint in checkpoint.cpp.
#include "sim/simulation/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/coupling/body_force.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/time_step.hpp"
#include "sim/lbm/guard.hpp"
#include "sim/probe/steady.hpp"
#include "sim/simulation/analysis.hpp"
#include "sim/simulation/fluid_part.hpp"
#include "sim/simulation/simulation_impl.hpp"

namespace je::sim {

using scene::Effect;

namespace {
// A stage is in the plan when every effect it needs is declared by the scene.
bool called_for(const StageInfo& st, const scene::SceneSpec& s) {
  for (auto e : st.needs)
    if (!s.has(e)) return false;
  return true;
}
}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] Build
// ---------------------------------------------------------------------------------------
Simulation::Simulation(scene::SceneSpec spec, const dem::BedProgressFn& bed_progress) : spec_(std::move(spec)), impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  const auto& s = spec_;
  const bool fluid = s.has(Effect::Fluid), grains = s.has(Effect::Grains);

  if (s.has(Effect::Fluid)) {
    // The lattice has a whole number of cells: the domain the DEM walls, the analysis and the
    // frames use is snapped to it, so the grains' walls and the lattice walls coincide.
    const double lx = std::lround(s.lx / s.dx) * s.dx, ly = std::lround(s.ly / s.dx) * s.dx;
    if (std::abs(lx - s.lx) > 1e-9 * s.lx || std::abs(ly - s.ly) > 1e-9 * s.ly) {
      char b[200];
      std::snprintf(b, sizeof b, "domain snapped to whole cells: %.6g x %.6g m (was %.6g x %.6g m)", lx, ly, s.lx, s.ly);
      impl_->warnings.push_back(b);
      spec_.lx = lx;
      spec_.ly = ly;
    }
  }
  DiskSet moving;
  if (s.has(Effect::Obstacles)) I.fixed = load_fixed_disks(s, bed_progress);
  if (grains) moving = load_grains(s, bed_progress);
  units::GrainRange gr = units::grain_range(s);
  auto widen = [&](const DiskSet& d) {
    for (double r : d.r) {
      gr.rmin = gr.rmin > 0 ? std::min(gr.rmin, r) : r;
      gr.rmax = std::max(gr.rmax, r);
    }
  };
  if (gr.rmin <= 0) { widen(I.fixed); widen(moving); }
  else if (!moving.r.empty() || !I.fixed.r.empty()) { widen(I.fixed); widen(moving); }
  pre_ = units::preflight(s, gr);

  if (grains) {
    I.disks = std::make_unique<dem::Disks>();
    I.disks->reserve(moving.size());
    for (std::size_t i = 0; i < moving.size(); ++i) I.disks->add(moving.x[i], moving.y[i], moving.r[i], s.grains.density);
    for (std::size_t i = 0; i < s.grains.list.size() && i < I.disks->size(); ++i) {
      I.disks->vx[i] = s.grains.list[i].velocity.x;
      I.disks->vy[i] = s.grains.list[i].velocity.y;
      I.disks->omega[i] = s.grains.list[i].angular_velocity;
    }
    dem::DemConfig cfg;
    const auto& ct = s.grains.contact;
    cfg.grain.kn = ct.kn;
    cfg.grain.ks = ct.ks;
    cfg.grain.kt = ct.kt;
    cfg.grain.tangential = ct.tangential == "spring" ? dem::TangentialLaw::Spring
                                                                       : dem::TangentialLaw::ViscousRegularised;
    cfg.grain.mu = ct.friction;
    cfg.grain.has_shear = ct.friction > 0 && ct.ks > 0;
    cfg.grain.mu_roll = ct.rolling_friction;
    cfg.grain.k_roll = ct.rolling_viscosity;
    cfg.grain.viscous_cap = ct.viscous_cap;
    cfg.grain.has_rolling = s.has(Effect::RollingFriction) && ct.rolling_friction > 0;
    if (ct.eta_n) {
      double m_star = dem::smallest_pair_mass(gr.rmin, s.grains.density);
      cfg.grain.damping_ratio = *ct.eta_n / (2 * std::sqrt(ct.kn * m_star));
    } else {
      cfg.grain.damping_ratio = dem::damping_ratio_for_restitution(ct.restitution);
    }
    cfg.wall = cfg.grain;
    // DEM walls: the domain sides that are walls, and the outlets unless grains.contain_at_outlets
    // is false (the fluid leaves through an open side, the grains are held as by the rig's mould;
    // without it the bed's edge grains roll out through the side as soon as the run starts).
    // Periodic sides are open.
    auto grain_wall = [&](int k) {
      return s.sides[k] == scene::SideKind::Wall ||
             (s.sides[k] == scene::SideKind::Outlet && s.grains.contain_at_outlets);
    };
    cfg.walls = dem::Walls::box(s.lx, s.ly, grain_wall(0), grain_wall(1), grain_wall(2), grain_wall(3));
    if (s.has(Effect::Gravity) && !s.has(Effect::Coupling)) cfg.gravity = s.gravity;
    I.dem = std::make_unique<dem::DemSolver>(*I.disks, cfg);
    I.dem_dt = pre_.dem_dt;
    if (s.has(Effect::Coupling) && s.has(Effect::Gravity)) {
      // the fluid carries no gravity: grains get (rho_s - rho_f) pi R^2 g explicitly
      I.body_fx.assign(I.disks->size(), 0);
      I.body_fy.assign(I.disks->size(), 0);
      coupling::add_gravity_buoyancy(I.disks->r, s.grains.density, s.fluid.density, s.gravity, I.body_fx, I.body_fy);
    }
    // Settling before the jet starts: DEM only, buoyant weight (the fluid is still, so at rest only
    // buoyancy acts), for grains.settle_time; positions after it are the "settled" reference.
    if (s.grains.settle_time > 0) {
      dem::DemConfig settle = cfg;
      settle.gravity = s.has(Effect::Gravity)
                           ? (s.has(Effect::Coupling) ? s.gravity * ((s.grains.density - s.fluid.density) / s.grains.density)
                                                      : s.gravity)
                           : Vec2{};
      dem::DemSolver pre(*I.disks, settle);
      double dt = pre_.dem_dt > 0 ? pre_.dem_dt : 1e-5;
      try {
        for (double t = 0; t < s.grains.settle_time; t += dt) pre.step(dt);
      } catch (const InstabilityError& e) {
        throw InstabilityError(std::string(kPhaseSettling) + ": " + e.what());
      }
      for (std::size_t i = 0; i < I.disks->size(); ++i) I.disks->vx[i] = I.disks->vy[i] = I.disks->omega[i] = 0;
      I.dem->invalidate_neighbours();
    }
    I.settled_x = I.disks->x;
    I.settled_y = I.disks->y;
  }

  if (fluid) {
    I.fluid = make_fluid_part(s, pre_, I.fixed, I.disks.get());
    for (auto& w : I.fluid->warnings) I.warnings.push_back(w);
    dt_ = pre_.scale.dt;
  } else {
    dt_ = pre_.dem_dt;
  }
  for (auto& w : pre_.warnings) I.warnings.push_back(w);
  I.analysis = std::make_unique<Analysis>(s, pre_, I.fixed, I.settled_x, I.settled_y,
                                          I.disks ? I.disks->r : std::vector<double>{});

  // ---- the plan: walk stage_table() (order, needs, sub-cycle block) and take each stage's
  // callable from one name -> callable map; a stage whose effects are not all declared is not
  // in the plan (nothing allocated, nothing run). A table row without a callable, or a callable
  // without a row, is a programming error caught here at the first build of any scene.
  Impl* ip = impl_.get();
  const std::map<std::string, std::function<void()>> run = {
      {"lbm.boundary", [this, ip] { ip->fluid->boundary_static(time_); }},
      {"coupling.fixed_links", [ip] { ip->fluid->fixed_links(); }},
      {"coupling.grain_links", [ip] { ip->fluid->grain_links(*ip->disks); }},
      {"lbm.stream_collide", [ip] { ip->fluid->stream_collide(); }},
      {"dem.body_force",
       [ip] {
         auto& d = *ip->disks;
         for (std::size_t i = 0; i < d.size(); ++i) {
           d.fx_ext[i] += ip->body_fx[i];
           d.fy_ext[i] += ip->body_fy[i];
         }
       }},
      {"dem.neighbours", [ip] { ip->dem->update_neighbours(); }},
      {"dem.contacts", [ip] { ip->dem->compute_contacts(ip->dem_dt); }},
      {"dem.integrate", [ip] { ip->dem->integrate(ip->dem_dt); }},
      {"coupling.solid_map", [ip] { ip->fluid->update_solid_map(*ip->disks); }},
      {"probe.onset",
       [this, ip] {
         if (ip->analysis->update_onset(time_ + dt_, ip->disks->x.data(), ip->disks->y.data(), inlet_velocity()) &&
             spec_.onset.stop_at_onset)
           ip->stopped = true;
       }},
      {"probe.guard",
       [this, ip] {
         if ((steps_ + 1) % ip->guard_every == 0) check_health();
       }},
  };
  ensure(run.size() == stage_table().size(), "Simulation: stage table and stage callables differ in number");
  for (const StageInfo& row : stage_table()) {
    const auto it = run.find(row.name);
    ensure(it != run.end(), "Simulation: a stage_table() row has no callable");
    if (called_for(row, s)) plan_.add(Stage{row.name, row.needs, it->second, row.repeat_block});
  }
  plan_.set_subcycles(fluid && grains ? std::max(1, pre_.subcycles) : 1);
  if (fluid && s.analysis.steady_tolerance > 0)
    I.steady = std::make_unique<probe::SteadyDetector>(s.analysis.steady_tolerance, s.analysis.steady_window);
}

Simulation::~Simulation() = default;

const std::vector<StageInfo>& stage_table() {
  static const std::vector<StageInfo> t = {
      {"lbm.boundary", {Effect::Fluid}, 0},
      {"coupling.fixed_links", {Effect::Obstacles}, 0},
      {"coupling.grain_links", {Effect::Coupling}, 0},
      {"lbm.stream_collide", {Effect::Fluid}, 0},
      {"dem.body_force", {Effect::Coupling, Effect::Gravity}, 0},
      {"dem.neighbours", {Effect::Grains}, 1},
      {"dem.contacts", {Effect::Grains}, 1},
      {"dem.integrate", {Effect::Grains}, 1},
      {"coupling.solid_map", {Effect::Coupling}, 0},
      {"probe.onset", {Effect::Grains}, 0},
      {"probe.guard", {}, 0},
  };
  return t;
}

std::vector<std::string> planned_stages(const scene::SceneSpec& s) {
  std::vector<std::string> v;
  for (auto& st : stage_table())
    if (called_for(st, s)) v.push_back(st.name);
  return v;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Step
// ---------------------------------------------------------------------------------------
void Simulation::step() {
  plan_.run_step();
  ++steps_;
  time_ = double(steps_) * dt_;
  impl_->fields_valid = false;
  auto& I = *impl_;
  if (I.steady && time_ >= I.next_steady_sample) {
    I.next_steady_sample = time_ + I.steady->sample_interval();
    if (I.steady->update(time_, steady_quantity())) I.stopped = true;
  }
}

// ---------------------------------------------------------------------------------------
// [SECTION] Steady-state stop: the quantity the scene's steady result is read from.
// Scenes with fixed obstacles: the hydraulic force on them along the first inlet's direction
// (the drag; |F| without an inlet). Other fluid scenes (the free jet): the mean speed along the
// jet axis (column or row through the first inlet's centre; the domain's centre line without
// one). Cost: a force reduction over the fixed links, or one derived-field pass (about one LBM
// step), per sample (20 samples per window).
// ---------------------------------------------------------------------------------------
double Simulation::steady_quantity() {
  auto& I = *impl_;
  const scene::InletSpec* in = spec_.inlets.empty() ? nullptr : &spec_.inlets[0];
  if (spec_.has(Effect::Obstacles) && I.fixed.size()) {
    double fx = fixed_force_x(), fy = fixed_force_y();
    if (!in) return std::hypot(fx, fy);
    switch (in->side) {
      case scene::Side::Left: return fx;
      case scene::Side::Right: return -fx;
      case scene::Side::Bottom: return fy;
      case scene::Side::Top: return -fy;
    }
  }
  const auto& f = compute_fields();
  const bool vertical = !in || in->side == scene::Side::Top || in->side == scene::Side::Bottom;
  const double c = in ? in->center : (vertical ? spec_.lx : spec_.ly) / 2;
  double sum = 0;
  int n = 0;
  if (vertical) {
    int i = std::clamp(int(c / f.dx), 0, f.nx - 1);
    for (int j = 0; j < f.ny; ++j)
      if (float v = f.speed[std::size_t(j) * f.nx + i]; std::isfinite(v)) { sum += v; ++n; }
  } else {
    int j = std::clamp(int(c / f.dx), 0, f.ny - 1);
    for (int i = 0; i < f.nx; ++i)
      if (float v = f.speed[std::size_t(j) * f.nx + i]; std::isfinite(v)) { sum += v; ++n; }
  }
  return n ? sum / n : 0.0;
}

bool Simulation::finished() const { return impl_->stopped || time_ >= spec_.duration - 0.5 * dt_; }
std::uint64_t Simulation::cells() const {
  return impl_->fluid ? std::uint64_t(impl_->fluid->nx()) * impl_->fluid->ny() : 0;
}

double Simulation::inlet_velocity() const {
  double u = 0;
  for (auto& in : spec_.inlets) u = std::max(u, in.peak_at(time_));
  return u;
}

Simulation::OnsetLeader Simulation::onset_leader() const {
  const auto& I = *impl_;
  if (!I.analysis) return {};
  const auto l = I.analysis->onset_leader();
  return {l.progress, l.grain};
}

std::string Simulation::fluid_health() const {
  auto& I = *impl_;
  if (!I.fluid) return {};
  auto g = I.fluid->guard();
  if (g.ok) return {};
  char b[256];
  std::snprintf(b, sizeof b, "at t = %.6g s (step %llu), cell (%d, %d) = (%.4g, %.4g) m: ", time_,
                (unsigned long long)steps_, g.x, g.y, (g.x + 0.5) * spec_.dx, (g.y + 0.5) * spec_.dx);
  return std::string(b) + g.diagnosis();
}

void Simulation::check_health() {
  auto& I = *impl_;
  if (auto d = fluid_health(); !d.empty()) throw InstabilityError(d);
  if (I.disks) {
    for (std::size_t i = 0; i < I.disks->size(); ++i) {
      double x = I.disks->x[i], y = I.disks->y[i], v = I.disks->vx[i] * I.disks->vx[i] + I.disks->vy[i] * I.disks->vy[i];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(v)) {
        char b[256];
        std::snprintf(b, sizeof b, "grain %zu has a non-finite position or velocity at t = %.6g s (step %llu); "
                      "likely cause: DEM step too large for the contact stiffness; fix: raise grains.dt_safety "
                      "or lower grains.kn", i, time_, (unsigned long long)steps_);
        throw InstabilityError(b);
      }
    }
  }
}

}  // namespace je::sim
