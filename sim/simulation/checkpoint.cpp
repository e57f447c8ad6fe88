// Simulation checkpoint: the full state for `jeterosion run SCENE --restart CHECKPOINT`.
// A restarted run takes the same steps on the same numbers as the straight run, so it ends in
// the same bits (tests/simulation/test_checkpoint.cpp, at 1 and 2 threads).
//
// FILE: "JECHECKPOINT\n", format version, scene fingerprint, lattice size and precision, grain
// and fixed-disk counts, time and step, the scene's key lines (all read before any state is
// touched, for the refusal messages, which name the keys that differ), the driver's bytes, the
// state (Archive, sim/io/checkpoint.hpp), and an FNV-1a checksum of everything before it.
// Cost: one copy of the state into memory and one file write: for a lattice
// 9 x (nx + 2)(ny + 2) x sizeof(T) bytes of populations, plus about 2-3 kB per grain (its
// contacts, cover cells and links); `check` states the size for a scene.
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <cstdio>
#include <stdexcept>

#include "sim/io/checkpoint.hpp"
#include "sim/io/files.hpp"
#include "sim/probe/first_motion.hpp"
#include "sim/scene/write.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/simulation/simulation_impl.hpp"

namespace je::sim {

namespace {

constexpr char kMagic[] = "JECHECKPOINT\n";
// 2: the fingerprint walks the scene-key table and the header carries its key lines (version 1
// listed SceneSpec fields by hand and missed grains.tangential, boundary.outlet_pressure_relaxation).
constexpr std::uint32_t kVersion = 2;

struct Header {
  std::uint32_t version = kVersion;
  std::uint64_t fingerprint = 0;
  std::int32_t nx = 0, ny = 0, precision_bytes = 0;
  std::uint64_t grains = 0, fixed = 0, steps = 0;
  std::uint64_t disks = 0;  // fingerprint of the built disks (a bed file's content, the deposited bed)
  double time = 0;
  std::string keys;  // restart_key_lines() of the scene: the refusal names the keys that differ
  template <class A>
  void checkpoint(A& a) {
    a(version, fingerprint, nx, ny, precision_bytes, grains, fixed, steps, disks, time, keys);
  }
};

// The resolved scene as "key = value" lines, one per key of the scene-key table (every entry of
// the [[inlet]], [[obstacle]] and [[grain]] arrays numbered), in table order, values as the
// resolved scene writes them (shortest round-trip text: equal text, equal bits). Walking the
// table rather than listing SceneSpec fields means a key added to the format is compared on
// restart without anyone remembering to add it here. Left out, because they cannot change the
// simulated state or the series: scene.duration (a run may be continued longer), the bed file
// paths (the built disks are compared instead, Header::disks, so a moved bed file is fine) and
// the output keys that only choose what is written to disk and how frames look.
bool may_differ(const std::string& key) {
  static const char* const kKeys[] = {"scene.duration",   "grains.bed",          "obstacles.bed",
                                      "output.frames",    "output.snapshots",    "output.vtk",
                                      "output.frame_width", "output.frame_height", "output.arrows",
                                      "output.grain_colour", "output.theme"};
  for (const char* k : kKeys)
    if (key == k) return true;
  return false;
}

}  // namespace

std::string restart_key_lines(const scene::SceneSpec& s) {
  std::string out;
  scene::walk_values(s, {}, [&](const scene::SectionInfo& sec, std::size_t i, const scene::Key& k, scene::Value v) {
    if (may_differ(k.dotted())) return;
    out += std::string(sec.name) + (sec.array ? "[" + std::to_string(i + 1) + "]." : ".") + k.name + " = " +
           scene::toml_text(v) + "\n";
  });
  return out;
}

namespace {

// "key = value" lines -> key -> value
std::map<std::string, std::string> key_values(const std::string& text) {
  std::map<std::string, std::string> m;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t eol = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, eol - at);
    const std::size_t eq = line.find(" = ");
    if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 3);
    at = eol + 1;
  }
  return m;
}

// A key line "section.name" or "section[i].name" of this scene that the checkpoint lacks, at
// the key's default: a key added to the format after the checkpoint was written, at the value
// that keeps the earlier behaviour (a new key's default keeps the earlier bits: the rule every
// added key follows), so the checkpoint's run had it too.
bool added_at_default(const std::string& line_key, const std::string& value, const scene::SceneSpec& s) {
  const std::size_t dot = line_key.rfind('.');
  if (dot == std::string::npos) return false;
  std::string section = line_key.substr(0, dot);
  const std::string name = line_key.substr(dot + 1);
  std::size_t entry = 0;
  if (const std::size_t br = section.find('['); br != std::string::npos) {
    entry = std::size_t(std::max(1, std::atoi(section.c_str() + br + 1)) - 1);
    section = section.substr(0, br);
  }
  const scene::Key* k = scene::find_key(section, name);
  if (!k || k->presence != scene::Presence::Default) return false;
  if (k->dyn_def) return scene::toml_text(k->dyn_def(s, entry)) == value;
  return k->def && scene::toml_text(*k->def) == value;
}

}  // namespace

std::vector<std::string> restart_key_differences(const std::string& theirs, const std::string& mine,
                                                 const scene::SceneSpec& s) {
  const auto a = key_values(theirs), b = key_values(mine);
  std::set<std::string> keys;
  for (auto& [k, v] : a) keys.insert(k);
  for (auto& [k, v] : b) keys.insert(k);
  std::vector<std::string> d;
  for (const auto& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    if (ia != a.end() && ib != b.end() && ia->second == ib->second) continue;
    if (ia == a.end() && added_at_default(k, ib->second, s)) continue;
    d.push_back(k + " (checkpoint " + (ia == a.end() ? std::string("not set") : ia->second) + ", this scene " +
                (ib == b.end() ? std::string("not set") : ib->second) + ")");
  }
  return d;
}

namespace {

std::string joined(const std::vector<std::string>& d, std::size_t most) {
  std::string out;
  for (std::size_t i = 0; i < d.size() && i < most; ++i) out += (i ? "; " : "") + d[i];
  if (d.size() > most) out += "; and " + std::to_string(d.size() - most) + " more";
  return out;
}

InputError refuse(const std::string& path, const std::string& why) {
  return InputError(path, "--restart", why);
}

}  // namespace

std::uint64_t scene_fingerprint(const scene::SceneSpec& s) {
  return io::fnv1a(restart_key_lines(s));
}

namespace {

Header header_of(const Simulation& sim, const Simulation::Impl& I) {
  Header h;
  h.keys = restart_key_lines(sim.spec());
  h.fingerprint = io::fnv1a(h.keys);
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
                           std::to_string(kVersion) + "; rerun the scene from its start with this build");
  if (io::fnv1a(a.bytes()) != sum)
    throw refuse(path, "the checkpoint is corrupt or truncated (its checksum does not match); use another one, "
                       "e.g. RUNDIR/checkpoints/last_good.jeck");
  // Keys: equal, or new in this build at their default (a checkpoint of an earlier build
  // continues under this build's code); anything else is another scene.
  const std::vector<std::string> differ = h.fingerprint == mine.fingerprint
                                              ? std::vector<std::string>{}
                                              : restart_key_differences(h.keys, mine.keys, spec_);
  if (!differ.empty() || h.nx != mine.nx || h.ny != mine.ny ||
      h.precision_bytes != mine.precision_bytes || h.grains != mine.grains || h.fixed != mine.fixed ||
      h.disks != mine.disks) {
    char b[600];
    std::snprintf(b, sizeof b,
                  "the checkpoint belongs to another scene: it was written by a run with scene fingerprint %016llx "
                  "(lattice %d x %d, %llu grains, %llu fixed disks), this scene (%s with its --set overrides) has "
                  "%016llx (lattice %d x %d, %llu grains, %llu fixed disks)%s",
                  (unsigned long long)h.fingerprint, h.nx, h.ny, (unsigned long long)h.grains,
                  (unsigned long long)h.fixed, spec_.file.c_str(), (unsigned long long)mine.fingerprint, mine.nx,
                  mine.ny, (unsigned long long)mine.grains, (unsigned long long)mine.fixed,
                  h.disks != mine.disks ? ", and its disks (bed) differ" : "");
    std::string why = b;
    if (!differ.empty()) why += "; keys that differ: " + joined(differ, 6);
    why += "; restart with the scene the run used (its RUNDIR/scene.toml) and the same --set options "
           "(scene.duration and the output keys that only choose files and frames may differ)";
    throw refuse(path, why);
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
