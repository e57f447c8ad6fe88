// Simulation checkpoint: the full state for `jeterosion run SCENE --restart CHECKPOINT`.
// A restarted run takes the same steps on the same numbers as the straight run, so it ends in
// the same bits (tests/simulation/test_checkpoint.cpp, at 1 and 2 threads).
//
// FILE: "JECHECKPOINT\n", format version, scene fingerprint, lattice size and precision, grain
// and fixed-disk counts, time and step (all read before any state is touched, for the refusal
// messages), the driver's bytes, the state (Archive, sim/io/checkpoint.hpp), and an FNV-1a
// checksum of everything before it. Cost: one copy of the state into memory and one file
// write: for a lattice 9 x (nx + 2)(ny + 2) x sizeof(T) bytes of populations, plus about 2-3 kB
// per grain (its contacts, cover cells and links); `check` states the size for a scene.
#include <chrono>
#include <cstring>
#include <cstdio>
#include <stdexcept>

#include "sim/io/checkpoint.hpp"
#include "sim/io/files.hpp"
#include "sim/probe/first_motion.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/simulation/simulation_impl.hpp"

namespace je::sim {

namespace {

constexpr char kMagic[] = "JECHECKPOINT\n";
constexpr std::uint32_t kVersion = 1;

struct Header {
  std::uint32_t version = kVersion;
  std::uint64_t fingerprint = 0;
  std::int32_t nx = 0, ny = 0, precision_bytes = 0;
  std::uint64_t grains = 0, fixed = 0, steps = 0;
  std::uint64_t disks = 0;  // fingerprint of the built disks (a bed file's content, the deposited bed)
  double time = 0;
  template <class A>
  void checkpoint(A& a) {
    a(version, fingerprint, nx, ny, precision_bytes, grains, fixed, steps, disks, time);
  }
};

// The spec through an Archive, field by field (no struct padding in the bytes).
void fingerprint_fields(io::Archive& a, const scene::SceneSpec& s) {
  a.out(s.name, s.effects.names(), s.seed, s.lx, s.ly, s.dx);
  const auto& f = s.fluid;
  a.out(f.density, f.viscosity, f.collision, f.lattice_speed, f.precision, f.trt_magic, f.s_e, f.s_eps, f.s_q,
        f.mrt_magic_sq, f.body_force.x, f.body_force.y, f.initial_velocity, s.sides);
  for (auto& in : s.inlets)
    a.out(in.side, in.center, in.width, in.profile, in.velocity, in.ramp, in.ramp_start, in.smooth_start);
  for (auto& o : s.obstacles) a.out(o.center.x, o.center.y, o.radius);
  const auto& g = s.grains;
  a.out(g.mean_diameter, g.polydispersity, g.bed_height, g.density, g.hydraulic_radius_factor, g.dt_safety,
        g.settle_time, g.contain_at_outlets);
  for (auto& e : g.list) a.out(e.center.x, e.center.y, e.velocity.x, e.velocity.y, e.radius, e.angular_velocity);
  const auto& c = g.contact;
  a.out(c.kn, c.ks, c.kt, c.eta_n.has_value(), c.eta_n.value_or(0.0), c.restitution, c.friction, c.rolling_friction,
        c.rolling_viscosity);
  a.out(s.gravity.x, s.gravity.y, s.coupling.wall, s.coupling.max_subcycles, s.coupling.max_cell_fraction,
        s.coupling.relink_tolerance);
  a.out(s.output.every, s.output.fields, s.output.series, s.output.track);
  a.out(s.onset.threshold, s.onset.stop_at_onset, s.onset.record, s.onset.candidates, s.onset.edge_margin);
  const auto& an = s.analysis;
  a.out(an.kind, an.jet_height, an.prominence, an.profile_heights, an.fit_from, an.fit_to, an.steady_tolerance,
        an.steady_window);
}

InputError refuse(const std::string& path, const std::string& why) {
  return InputError(path, "--restart", why);
}

}  // namespace

std::uint64_t scene_fingerprint(const scene::SceneSpec& s) {
  io::Archive a = io::Archive::writer();
  fingerprint_fields(a, s);
  return io::fnv1a(a.bytes());
}

namespace {

Header header_of(const Simulation& sim, const Simulation::Impl& I) {
  Header h;
  h.fingerprint = scene_fingerprint(sim.spec());
  if (I.fluid) {
    h.nx = I.fluid->nx();
    h.ny = I.fluid->ny();
    h.precision_bytes = sim.spec().fluid.precision == scene::Precision::Float ? 4 : 8;
  }
  h.grains = I.disks ? I.disks->size() : 0;
  h.fixed = I.fixed.size();
  io::Archive d = io::Archive::writer();
  d.out(I.fixed.x, I.fixed.y, I.fixed.r, I.fixed.rh, I.settled_x, I.settled_y);
  if (I.disks) d.out(I.disks->r);
  h.disks = io::fnv1a(d.bytes());
  h.steps = sim.steps();
  h.time = sim.time();
  return h;
}

// Every field later steps read, in one order for both directions. What is not here is rebuilt
// identically by the constructor from the scene (configuration, static links of fixed disks and
// walls, the kernel choice, gravity and buoyancy loads) or recomputed before it is read.
void checkpoint_state(io::Archive& a, Simulation::Impl& I, double& time, std::uint64_t& steps) {
  a(time, steps, I.stopped, I.next_steady_sample, I.settled_x, I.settled_y);
  if (I.disks) {
    auto& d = *I.disks;
    a(d.x, d.y, d.vx, d.vy, d.theta, d.omega, d.r, d.inv_mass, d.inv_inertia, d.material, d.fx_ext, d.fy_ext,
      d.tz_ext);
  }
  if (I.dem) a(*I.dem);
  if (I.fluid) I.fluid->checkpoint(a);
  a(*I.analysis);
  if (I.steady) a(*I.steady);
  I.fields_valid = false;
}

}  // namespace

Simulation::CheckpointCost Simulation::write_checkpoint(const std::string& path, const std::string& app_state) {
  const auto t0 = std::chrono::steady_clock::now();
  auto& I = *impl_;
  io::Archive a = io::Archive::writer();
  std::string magic = kMagic;
  a(magic);
  Header h = header_of(*this, I);
  a(h);
  std::string app = app_state;
  a(app);
  double t = time_;
  std::uint64_t n = steps_;
  checkpoint_state(a, I, t, n);
  std::uint64_t sum = io::fnv1a(a.bytes());
  a(sum);
  io::write_file_atomic(path, a.bytes());
  return {a.bytes().size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

std::string Simulation::read_checkpoint(const std::string& path) {
  auto& I = *impl_;
  std::string bytes;
  try {
    bytes = io::read_file(path);
  } catch (const std::exception& e) {
    throw refuse(path, std::string("cannot read the checkpoint: ") + e.what());
  }
  const std::string not_one = "'" + path + "' is not a jeterosion checkpoint (RUNDIR/checkpoints/*.jeck)";
  if (bytes.size() < sizeof(std::uint64_t)) throw refuse(path, not_one);
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
  bytes.resize(bytes.size() - sizeof sum);
  io::Archive a = io::Archive::reader(std::move(bytes));
  Header h, mine = header_of(*this, I);
  std::string magic, app;
  try {
    a(magic);
    if (magic != kMagic) throw refuse(path, not_one);
    a(h);
  } catch (const std::runtime_error&) {
    throw refuse(path, not_one);
  }
  if (h.version != kVersion)
    throw refuse(path, "checkpoint format version " + std::to_string(h.version) + ", this build reads version " +
                           std::to_string(kVersion));
  if (io::fnv1a(a.bytes()) != sum)
    throw refuse(path, "the checkpoint is corrupt or truncated (its checksum does not match); use another one, "
                       "e.g. RUNDIR/checkpoints/last_good.jeck");
  if (h.fingerprint != mine.fingerprint || h.nx != mine.nx || h.ny != mine.ny ||
      h.precision_bytes != mine.precision_bytes || h.grains != mine.grains || h.fixed != mine.fixed ||
      h.disks != mine.disks) {
    char b[600];
    std::snprintf(b, sizeof b,
                  "the checkpoint belongs to another scene: it was written by a run with scene fingerprint %016llx "
                  "(lattice %d x %d, %llu grains, %llu fixed disks), this scene (%s with its --set overrides) has "
                  "%016llx (lattice %d x %d, %llu grains, %llu fixed disks)%s; restart with the scene the run used "
                  "(its RUNDIR/scene.toml) and the same --set options (scene.duration may differ)",
                  (unsigned long long)h.fingerprint, h.nx, h.ny, (unsigned long long)h.grains,
                  (unsigned long long)h.fixed, spec_.file.c_str(), (unsigned long long)mine.fingerprint, mine.nx,
                  mine.ny, (unsigned long long)mine.grains, (unsigned long long)mine.fixed,
                  h.disks != mine.disks ? ", and its disks (bed) differ" : "");
    throw refuse(path, b);
  }
  try {
    a(app);
    double t = 0;
    std::uint64_t n = 0;
    checkpoint_state(a, I, t, n);
    if (a.remaining() != 0) throw std::runtime_error("checkpoint has bytes after its state");
    time_ = t;
    steps_ = n;
  } catch (const std::runtime_error& e) {
    // the checksum matched, so this is a checkpoint of another build of the state layout
    throw refuse(path, std::string("the checkpoint does not match this build's state layout (") + e.what() +
                           "); the Simulation state is now undefined");
  }
  return app;
}

}  // namespace je::sim
