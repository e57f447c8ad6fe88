// FluidPart<T>: the fluid side of a Simulation, templated on precision (see fluid_part.hpp).
#include "sim/simulation/fluid_part.hpp"

#include <cmath>

#include "sim/coupling/body_force.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"
#include "sim/coupling/static_fill.hpp"
#include "sim/lbm/boundary.hpp"
#include "sim/lbm/collision.hpp"
#include "sim/lbm/fields.hpp"

namespace je::sim {

using scene::Effect;

namespace {

template <class T>
struct FluidPart final : FluidBase {
  lbm::Lattice<T> lat;
  lbm::CollisionParams cp;
  lbm::StreamCollideFn<T> kernel = nullptr;
  lbm::DomainBoundary<T> boundary;
  bool periodic_x = false, periodic_y = false;
  std::vector<scene::InletSpec> inlets;
  std::vector<double> inlet_lu;
  LatticeScale scale;
  // coupling (allocated only with obstacles / coupling)
  std::unique_ptr<coupling::CoupledStepper<T>> stepper;
  std::unique_ptr<coupling::StaticFill<T>> fixed_fill;  // only with obstacles
  coupling::BodyMotion fixed_motion, grain_motion;
  coupling::BodyForces fixed_forces, grain_forces;
  std::unique_ptr<coupling::MovingGrains<T>> grains;
  double hydraulic = 0.8;

  FluidPart(const scene::SceneSpec& s, const units::Preflight& p, const DiskSet& fixed,
            const dem::Disks* moving)
      : lat(p.nx, p.ny), scale(p.scale) {
    cp = units::collision_params(s, p);
    kernel = lbm::pick_stream_collide<T>(cp);  // decide once
    hydraulic = s.grains.hydraulic_radius_factor;

    auto kind = [](scene::SideKind k) {
      return k == scene::SideKind::Wall     ? lbm::SideKind::Wall
             : k == scene::SideKind::Outlet ? lbm::SideKind::Outlet
                                            : lbm::SideKind::Periodic;
    };
    lbm::SideSpec sides;
    sides.left = kind(s.sides[0]);
    sides.right = kind(s.sides[1]);
    sides.bottom = kind(s.sides[2]);
    sides.top = kind(s.sides[3]);
    sides.outlet_pressure_relaxation = s.outlet_pressure_relaxation;
    periodic_x = s.sides[0] == scene::SideKind::Periodic;
    periodic_y = s.sides[2] == scene::SideKind::Periodic;
    std::vector<lbm::InletSpec> lin;
    for (auto& in : s.inlets) {
      lbm::InletSpec l;
      l.side = int(in.side);
      l.start = scale.to_lattice_length(in.center - in.width / 2);
      l.end = scale.to_lattice_length(in.center + in.width / 2);
      l.profile = in.profile == scene::Profile::Uniform ? lbm::Profile::Uniform : lbm::Profile::Poiseuille;
      lin.push_back(l);
    }
    inlets = s.inlets;
    inlet_lu.assign(inlets.size(), 0.0);

    coupling::Grid grid{p.nx, p.ny, periodic_x, periodic_y};
    const coupling::WallScheme wall =
        s.coupling.wall == scene::WallScheme::Simple ? coupling::WallScheme::Simple : coupling::WallScheme::Bouzidi;
    // the general per-body fill: moving grains only (fixed disks use StaticFill below)
    if (s.has(Effect::Coupling)) stepper = std::make_unique<coupling::CoupledStepper<T>>(wall);
    if (s.has(Effect::Obstacles) && fixed.size()) {
      DiskView v;
      v.n = fixed.size();
      v.x = fixed.x.data();
      v.y = fixed.y.data();
      v.r = fixed.rh.data();  // already the hydraulic radius where it applies
      fixed_motion.assign(v, scale, 1.0);
      // links built once, compiled into per-direction streams (static_fill.hpp), then dropped
      const coupling::LinkSet links = coupling::build_fixed_disks(grid, lat.flags(), fixed_motion, &warnings);
      fixed_fill = std::make_unique<coupling::StaticFill<T>>(links, fixed_motion, wall);
      fixed_forces.resize(fixed.size());
      fixed_fx.assign(fixed.size(), 0);
      fixed_fy.assign(fixed.size(), 0);
    }
    boundary.build(p.nx, p.ny, sides, lin, lat.flags());
    lbm::init_equilibrium(lat, 1.0, scale.to_lattice_velocity(s.fluid.initial_velocity), 0.0);
    if (s.has(Effect::Coupling) && moving) {
      coupling::MovingGrainsOptions opt;
      opt.max_cells_per_step = s.coupling.max_cell_fraction;
      opt.relink_tolerance = s.coupling.relink_tolerance;
      opt.scale = scale;  // the guard's message converts lattice speeds to m/s with it
      for (auto& in : s.inlets) {
        double a = scale.to_lattice_length(in.center - in.width / 2), b = scale.to_lattice_length(in.center + in.width / 2);
        double nxl = p.nx, nyl = p.ny;
        switch (in.side) {
          case scene::Side::Top: opt.inlets.push_back({a, nyl, b, nyl}); break;
          case scene::Side::Bottom: opt.inlets.push_back({a, 0, b, 0}); break;
          case scene::Side::Left: opt.inlets.push_back({0, a, 0, b}); break;
          case scene::Side::Right: opt.inlets.push_back({nxl, a, nxl, b}); break;
        }
      }
      grains = std::make_unique<coupling::MovingGrains<T>>(grid, opt);
      grain_motion.assign(moving->view(), scale, hydraulic);
      grains->initialise(lat, grain_motion);
      grain_forces.resize(moving->size());
    }
  }

  void boundary_static(double t) override {
    for (std::size_t k = 0; k < inlets.size(); ++k) inlet_lu[k] = scale.to_lattice_velocity(inlets[k].peak_at(t));
    boundary.apply(lat, inlet_lu);  // wraps the periodic halo first (boundary.hpp): once per step
  }
  void fixed_links() override { fixed_fill->fill(lat); }
  // Momentum exchange on the fixed disks from the current populations, on request only (series,
  // results, tests): nothing in the step reads it. Read-only on the lattice.
  void update_fixed_forces() override {
    if (!fixed_fill) return;
    fixed_fill->forces(lat, fixed_forces);
    for (std::size_t i = 0; i < fixed_forces.size(); ++i) {
      fixed_fx[i] = scale.force_si(fixed_forces.fx[i]);
      fixed_fy[i] = scale.force_si(fixed_forces.fy[i]);
    }
  }
  void grain_links(dem::Disks& d) override {
    grain_forces.zero();
    stepper->links(lat, *grains, grain_motion, grain_forces);
    grain_forces.write_si(d.loads(), scale);
  }
  void stream_collide() override {
    kernel(lat, cp);
    lat.swap();
  }
  void update_solid_map(const dem::Disks& d) override {
    grain_motion.assign(d.view(), scale, hydraulic);
    stepper->update_solid_map(lat, *grains, grain_motion);
  }
  lbm::GuardReport guard() const override { return lbm::check(lat, lbm::kGuardMachLimit); }
  void fields(FluidFields& out, const LatticeScale& s) const override {
    const int nx = lat.nx(), ny = lat.ny();
    const std::size_t n = std::size_t(nx) * ny;
    std::vector<float> rho(n);
    out.nx = nx;
    out.ny = ny;
    out.dx = s.dx;
    out.ux.assign(n, 0);
    out.uy.assign(n, 0);
    lbm::macroscopic(lat, cp, rho.data(), out.ux.data(), out.uy.data());
    out.vorticity.assign(n, 0);
    lbm::vorticity(nx, ny, lat.flags(), out.ux.data(), out.uy.data(), out.vorticity.data());
    std::vector<float> sxx(n), sxy(n);
    lbm::deviatoric_stress(lat, cp, sxx.data(), sxy.data());
    out.speed.resize(n);
    out.pressure.resize(n);
    out.shear.resize(n);
    const float vel = float(s.dx / s.dt), inv_t = float(1 / s.dt), st = float(s.stress_si(1.0));
    for (std::size_t i = 0; i < n; ++i) {
      float ux = out.ux[i] * vel, uy = out.uy[i] * vel;
      out.ux[i] = ux;
      out.uy[i] = uy;
      out.speed[i] = std::sqrt(ux * ux + uy * uy);
      out.pressure[i] = float(s.pressure_si(rho[i]));
      out.vorticity[i] *= inv_t;
      // largest in-plane shear stress of the deviatoric stress (2D: syy = -sxx)
      out.shear[i] = st * std::sqrt(sxx[i] * sxx[i] + sxy[i] * sxy[i]);
    }
  }
  double mass() const override { return lbm::total_mass(lat); }
  double flux_row(int y) const override { return lbm::mass_flux_row(lat, cp, y); }
  double flux_column(int x) const override { return lbm::mass_flux_column(lat, cp, x); }
  std::size_t bytes_lattice() const override { return lat.bytes_allocated(); }
  std::size_t bytes_boundary() const override { return boundary.bytes_allocated(); }
  std::size_t bytes_coupling() const override {
    std::size_t b = (fixed_fill ? fixed_fill->bytes_allocated() : 0) + fixed_motion.bytes_allocated() + fixed_forces.bytes_allocated() +
                    grain_motion.bytes_allocated() + grain_forces.bytes_allocated();
    if (grains) b += grains->bytes_allocated();
    return b;
  }
  const std::uint8_t* flags() const override { return lat.flags(); }
  int nx() const override { return lat.nx(); }
  int ny() const override { return lat.ny(); }
  void checkpoint(io::Archive& a) override {
    std::uint64_t n = lat.cells_with_halo(), bytes = sizeof(T);
    const std::uint64_t want_n = n, want_bytes = bytes;
    a(n, bytes);
    if (n != want_n || bytes != want_bytes)
      throw std::runtime_error("checkpoint lattice differs from this scene's (cells or precision)");
    // the post-collision populations f* are the state (Lattice<T> contract); the other copy is
    // overwritten by the next stream_collide before anything reads it (the restart test
    // compares every byte of the state after the restart with the straight run's)
    for (int q = 0; q < lbm::kQ; ++q) a.raw(lat.src(q), n * sizeof(T));
    a.raw(lat.flags(), n);
    a(grain_motion.x, grain_motion.y, grain_motion.ux, grain_motion.uy, grain_motion.omega, grain_motion.r);
    a(grain_forces.fx, grain_forces.fy, grain_forces.tz, inlet_lu, boundary);
    if (grains) a(*grains);
  }
};

}  // namespace

std::unique_ptr<FluidBase> make_fluid_part(const scene::SceneSpec& s, const units::Preflight& p, const DiskSet& fixed,
                                           const dem::Disks* moving) {
  if (s.fluid.precision == scene::Precision::Float) return std::make_unique<FluidPart<float>>(s, p, fixed, moving);
  return std::make_unique<FluidPart<double>>(s, p, fixed, moving);
}

}  // namespace je::sim
