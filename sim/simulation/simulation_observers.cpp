// Simulation observers: derived fields, the frame view, the time series, results and counts
// (called by app at output cadence and at the end; see simulation.hpp).
#include "sim/simulation/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "sim/dem/dem_solver.hpp"
#include "sim/probe/steady.hpp"
#include "sim/simulation/analysis.hpp"
#include "sim/simulation/fluid_part.hpp"
#include "sim/simulation/simulation_impl.hpp"

namespace je::sim {

using scene::Effect;

// ---------------------------------------------------------------------------------------
// [SECTION] Observers
// ---------------------------------------------------------------------------------------
const FluidFields& Simulation::compute_fields() {
  auto& I = *impl_;
  if (I.fluid && !I.fields_valid) {
    I.fluid->fields(I.fields, pre_.scale);
    I.fields_valid = true;
  }
  return I.fields;
}

FrameView Simulation::view() {
  auto& I = *impl_;
  FrameView v;
  v.scene_name = spec_.name;
  v.effects = spec_.effects.joined();
  v.time_s = time_;
  v.inlet_velocity = inlet_velocity();
  v.lx = spec_.lx;
  v.ly = spec_.ly;
  v.dx = spec_.dx;
  v.jet_axis_x = spec_.inlets.empty() ? spec_.lx / 2 : spec_.inlets[0].center;
  if (I.fluid) {
    compute_fields();
    auto fv = [&](const std::vector<float>& d, const char* name, const char* unit) {
      FieldView f;
      f.data = d;
      f.nx = I.fields.nx;
      f.ny = I.fields.ny;
      f.name = name;
      f.unit = unit;
      return f;
    };
    v.speed = fv(I.fields.speed, "speed", "m/s");
    v.pressure = fv(I.fields.pressure, "pressure", "Pa");
    v.vorticity = fv(I.fields.vorticity, "vorticity", "1/s");
    v.ux = fv(I.fields.ux, "ux", "m/s");
    v.uy = fv(I.fields.uy, "uy", "m/s");
    v.shear = fv(I.fields.shear, "shear", "Pa");
  }
  for (auto& in : spec_.inlets) v.reference_velocity = std::max(v.reference_velocity, in.max_over(spec_.duration));
  if (spec_.has(Effect::Fluid)) v.fluid_density = spec_.fluid.density;
  if (!spec_.inlets.empty())  // jet scenes: the frames get an x/H axis, H as the analysis takes it
    v.jet_height = spec_.analysis.jet_height > 0 ? spec_.analysis.jet_height : spec_.ly;
  I.draw.clear();
  auto prominent = I.analysis->prominent_fixed();
  auto has = [](const std::vector<std::size_t>& ids, std::size_t i) {
    return std::find(ids.begin(), ids.end(), i) != ids.end();
  };
  // hydraulic force on the fixed disks (the surface hot spots of a fixed bed): one pass over
  // the fixed links, as sample_series does
  const bool fixed_forces = I.fluid && spec_.has(Effect::Obstacles) && !I.fixed.r.empty();
  if (fixed_forces) I.fluid->update_fixed_forces();
  for (std::size_t i = 0; i < I.fixed.size(); ++i) {
    DiskDraw d;
    d.x = float(I.fixed.x[i]);
    d.y = float(I.fixed.y[i]);
    d.r = float(I.fixed.r[i]);
    d.kind = DiskKind::Obstacle;
    d.prominent = has(prominent, i);
    d.id = std::uint32_t(i);
    d.surface = has(I.analysis->surface_fixed(), i);
    if (fixed_forces && i < I.fluid->fixed_fx.size()) {
      d.hfx = float(I.fluid->fixed_fx[i]);
      d.hfy = float(I.fluid->fixed_fy[i]);
    }
    I.draw.push_back(d);
  }
  if (I.disks) {
    auto movers = I.analysis->mover_ids();
    auto mover_t = I.analysis->mover_times();
    auto prom = I.analysis->prominent_grains();
    const auto cfx = I.dem ? I.dem->contact_fx() : std::span<const double>{};
    const auto cfy = I.dem ? I.dem->contact_fy() : std::span<const double>{};
    for (std::size_t i = 0; i < I.disks->size(); ++i) {
      DiskDraw d;
      d.x = float(I.disks->x[i]);
      d.y = float(I.disks->y[i]);
      d.r = float(I.disks->r[i]);
      d.kind = DiskKind::Grain;
      d.speed = float(std::hypot(I.disks->vx[i], I.disks->vy[i]));
      d.displacement = float(std::hypot(I.disks->x[i] - I.settled_x[i], I.disks->y[i] - I.settled_y[i]));
      const auto m = std::find(movers.begin(), movers.end(), i);
      d.first_mover = m != movers.end();
      if (d.first_mover) {
        d.first_mover_rank = int(m - movers.begin()) + 1;
        d.first_mover_time = float(mover_t[std::size_t(m - movers.begin())]);
      }
      d.prominent = has(prom, i);
      d.id = std::uint32_t(i);
      d.vx = float(I.disks->vx[i]);
      d.vy = float(I.disks->vy[i]);
      d.omega = float(I.disks->omega[i]);
      // fx_ext holds the fluid's load plus gravity and buoyancy (dem.body_force): take those off
      const double bx = i < I.body_fx.size() ? I.body_fx[i] : 0, by = i < I.body_fy.size() ? I.body_fy[i] : 0;
      if (spec_.has(Effect::Coupling)) {
        d.hfx = float(I.disks->fx_ext[i] - bx);
        d.hfy = float(I.disks->fy_ext[i] - by);
      }
      if (i < cfx.size()) {
        d.cfx = float(cfx[i]);
        d.cfy = float(cfy[i]);
      }
      d.surface = has(I.analysis->surface_grains(), i);
      I.draw.push_back(d);
    }
  }
  v.disks = I.draw;
  I.nozzles.clear();
  for (auto& in : spec_.inlets) {
    float a = float(in.center - in.width / 2), b = float(in.center + in.width / 2);
    float lx = float(spec_.lx), ly = float(spec_.ly);
    switch (in.side) {
      case scene::Side::Top: I.nozzles.push_back({a, ly, b, ly}); break;
      case scene::Side::Bottom: I.nozzles.push_back({a, 0, b, 0}); break;
      case scene::Side::Left: I.nozzles.push_back({0, a, 0, b}); break;
      case scene::Side::Right: I.nozzles.push_back({lx, a, lx, b}); break;
    }
  }
  v.nozzles = I.nozzles;
  return v;
}

void Simulation::sample_series() {
  auto& I = *impl_;
  SeriesSample smp;
  smp.t = time_;
  smp.inlet_velocity = inlet_velocity();
  if (I.fluid) {
    smp.mass = I.fluid->mass();
    if (spec_.has(Effect::Obstacles)) {
      I.fluid->update_fixed_forces();
      smp.fixed_fx = &I.fluid->fixed_fx;
      smp.fixed_fy = &I.fluid->fixed_fy;
    }
    // inflow through the inlet rows/columns and outflow through the outlets (lattice mass per step)
    const int nx = I.fluid->nx(), ny = I.fluid->ny();
    double out = 0;
    if (spec_.sides[2] == scene::SideKind::Outlet) out += -I.fluid->flux_row(0);
    if (spec_.sides[3] == scene::SideKind::Outlet) out += I.fluid->flux_row(ny - 1);
    if (spec_.sides[0] == scene::SideKind::Outlet) out += -I.fluid->flux_column(0);
    if (spec_.sides[1] == scene::SideKind::Outlet) out += I.fluid->flux_column(nx - 1);
    const double to_si = pre_.scale.rho0 * pre_.scale.dx * pre_.scale.dx / pre_.scale.dt;  // kg/(m s)
    smp.outflow = out * to_si;
    double in = 0;
    for (auto& inl : spec_.inlets) {
      double u = inl.peak_at(time_);
      in += (inl.profile == scene::Profile::Poiseuille ? 2.0 / 3.0 : 1.0) * u * inl.width * spec_.fluid.density;
    }
    smp.inflow = in;
  }
  if (I.disks) {
    smp.kinetic_energy = I.dem->stats().kinetic_energy;
    smp.max_overlap = I.dem->stats().max_overlap_ratio;
    smp.disks = I.disks.get();
  }
  I.analysis->sample(smp);
}

std::map<std::string, io::CsvTable> Simulation::series() const { return impl_->analysis->series(); }

io::Json Simulation::results() {
  auto& I = *impl_;
  const FluidFields* f = I.fluid ? &compute_fields() : nullptr;
  if (I.fluid) I.fluid->update_fixed_forces();
  io::Json r = I.analysis->results(f, I.fluid ? &I.fluid->fixed_fx : nullptr, I.fluid ? &I.fluid->fixed_fy : nullptr,
                                   I.disks.get(), time_);
  if (I.steady) {
    io::Json& st = r["steady"];
    st["quantity"] = spec_.has(Effect::Obstacles) && I.fixed.size() ? "hydraulic force on the obstacles along the inflow (N/m)"
                                                                     : "mean speed along the jet axis (m/s)";
    st["tolerance"] = spec_.analysis.steady_tolerance;
    st["window_s"] = spec_.analysis.steady_window;
    st["reached"] = I.steady->steady();
    st["time_s"] = I.steady->steady_time();
    st["relative_change_over_window"] = I.steady->relative_change();
    st["value"] = I.steady->last_value();
    I.analysis->add_scalar("steady.reached", I.steady->steady() ? 1.0 : 0.0);
    I.analysis->add_scalar("steady.value", I.steady->last_value());
  }
  return r;
}

std::map<std::string, io::CsvTable> Simulation::result_tables() { return impl_->analysis->tables(); }
const std::vector<std::pair<std::string, double>>& Simulation::scalars() const { return impl_->analysis->scalars(); }

std::map<std::string, std::size_t> Simulation::bytes_by_module() const {
  auto& I = *impl_;
  std::map<std::string, std::size_t> b;
  b["lattice"] = I.fluid ? I.fluid->bytes_lattice() : 0;
  b["boundary"] = I.fluid ? I.fluid->bytes_boundary() : 0;
  b["coupling"] = I.fluid ? I.fluid->bytes_coupling() : 0;
  b["dem"] = (I.disks ? I.disks->bytes_allocated() : 0) + (I.dem ? I.dem->bytes_allocated() : 0);
  b["fields"] = I.fields.ux.capacity() * sizeof(float) * 6;
  return b;
}

std::vector<std::string> Simulation::warnings() const { return impl_->warnings; }
std::size_t Simulation::grain_count() const { return impl_->disks ? impl_->disks->size() : 0; }
std::size_t Simulation::fixed_disk_count() const { return impl_->fixed.size(); }
double Simulation::fixed_force_x() const {
  double f = 0;
  if (impl_->fluid) impl_->fluid->update_fixed_forces();
  if (impl_->fluid)
    for (double v : impl_->fluid->fixed_fx) f += v;
  return f;
}
double Simulation::fixed_force_y() const {
  double f = 0;
  if (impl_->fluid) impl_->fluid->update_fixed_forces();
  if (impl_->fluid)
    for (double v : impl_->fluid->fixed_fy) f += v;
  return f;
}
double Simulation::total_fluid_mass() const { return impl_->fluid ? impl_->fluid->mass() : 0; }

}  // namespace je::sim
