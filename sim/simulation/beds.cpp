// Disk sources of a scene: explicit lists, bed files, generated beds.
#include <cmath>
#include <filesystem>

#include "sim/dem/bed.hpp"
#include "sim/dem/bed_io.hpp"
#include "sim/simulation/simulation.hpp"

namespace fs = std::filesystem;

namespace je::sim {

namespace {
std::string resolve(const scene::SceneSpec& s, const std::string& file) {
  fs::path p(file);
  if (p.is_absolute() || fs::exists(p)) return p.string();
  fs::path rel = fs::path(s.file).parent_path() / p;
  return rel.string();
}

void check_inside(const scene::SceneSpec& s, const DiskSet& d, const std::string& where, const char* key) {
  // A settled bed presses into its walls by the contact overlap: allowed up to half a radius (the
  // disk's centre stays at least R/2 inside). Measured, deepest grain into a wall over R: the
  // shipped 3 mm paper bed 0.089, the Table-1 1 mm beds (~80 grain layers on the floor, soft
  // kn of Table 1) of seeds 2 and 3 0.117 and 0.090, so the 10 % allowed before refused a bed that
  // `jeterosion bed` had just deposited. What this check is for, a bed file made for another box,
  // puts grains many radii out.
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double tol = 0.5 * d.r[i];
    if (d.x[i] - d.r[i] < -tol || d.x[i] + d.r[i] > s.lx + tol || d.y[i] - d.r[i] < -tol ||
        d.y[i] + d.r[i] > s.ly + tol)
      throw InputError(where, key, "disk " + std::to_string(i) + " at (" + std::to_string(d.x[i]) + ", " +
                                       std::to_string(d.y[i]) + ") m, radius " + std::to_string(d.r[i]) +
                                       " m lies outside the domain [0, " + std::to_string(s.lx) + "] x [0, " +
                                       std::to_string(s.ly) + "] m");
  }
}

DiskSet from_bed(const dem::Bed& b, double hydraulic) {
  DiskSet d;
  for (std::size_t i = 0; i < b.disks.size(); ++i) {
    d.x.push_back(b.disks.x[i]);
    d.y.push_back(b.disks.y[i]);
    d.r.push_back(b.disks.r[i]);
    d.rh.push_back(b.disks.r[i] * hydraulic);
  }
  return d;
}

dem::Bed generate(const scene::SceneSpec& s, const dem::BedProgressFn& progress) {
  const dem::BedSpec b = bed_spec_of(s);
  try {
    return dem::build_bed(b, progress);
  } catch (const InstabilityError& e) {
    throw InstabilityError(std::string(kPhaseBedGeneration) + ": " + e.what());
  } catch (const InputError& e) {
    // dem/bed.cpp names its own keys ("bed.width"); point at the scene's [grains] block instead
    throw InputError(s.file, "grains", std::string("the generated bed is refused: ") + e.what() + " (" + e.key + ")");
  }
}
}  // namespace

std::string generated_bed_key(const scene::SceneSpec& s) {
  if (!(s.grains.mean_diameter > 0)) return "";
  if (s.has(scene::Effect::Grains)) return s.grains.bed_file.empty() ? "grains.bed" : "";
  return s.obstacle_bed.empty() ? "obstacles.bed" : "";
}

dem::BedSpec bed_spec_of(const scene::SceneSpec& s) {
  dem::BedSpec b;
  b.width = s.lx;
  b.height = s.grains.bed_height;
  b.mean_diameter = s.grains.mean_diameter;
  b.polydispersity = s.grains.polydispersity;
  b.density = s.grains.density;
  b.seed = s.seed;
  b.contact.kn = s.grains.contact.kn;
  b.contact.ks = s.grains.contact.ks;
  b.contact.mu = s.grains.contact.friction;
  b.contact.viscous_cap = s.grains.deposition_viscous_cap;
  b.contact.has_rolling = false;
  // settled when the fastest grain stays below 2 % of sqrt(g D_mean) (~3.4 mm/s for 3 mm grains)
  // for 0.02 s: the residual creep of the regularised friction is ~1e-3 m/s (dem/bed.hpp).
  b.settle_speed_fraction = 0.02;
  b.max_time = 20.0;
  b.local_damping = s.grains.deposition_damping;
  return b;
}

// Fixed disks: [[obstacle]] entries keep their radius in the fluid (a cylinder is a cylinder);
// beds (file or generated) are seen with the hydraulic radius factor * R (paper Table 1).
DiskSet load_fixed_disks(const scene::SceneSpec& s, const dem::BedProgressFn& progress) {
  DiskSet d;
  for (auto& o : s.obstacles) {
    d.x.push_back(o.center.x);
    d.y.push_back(o.center.y);
    d.r.push_back(o.radius);
    d.rh.push_back(o.radius);
  }
  const double hf = s.grains.hydraulic_radius_factor;
  DiskSet bed;
  std::string where = s.file;
  if (!s.obstacle_bed.empty()) {
    where = resolve(s, s.obstacle_bed);
    bed = from_bed(dem::read_bed(where), hf);
    check_inside(s, bed, where, "obstacles.bed");
  } else if (generated_bed_key(s) == "obstacles.bed") {
    bed = from_bed(generate(s, progress), hf);
  }
  for (std::size_t i = 0; i < bed.size(); ++i) {
    d.x.push_back(bed.x[i]);
    d.y.push_back(bed.y[i]);
    d.r.push_back(bed.r[i]);
    d.rh.push_back(bed.rh[i]);
  }
  return d;
}

DiskSet load_grains(const scene::SceneSpec& s, const dem::BedProgressFn& progress) {
  DiskSet d;
  const double hf = s.grains.hydraulic_radius_factor;
  if (!s.grains.bed_file.empty()) {
    std::string where = resolve(s, s.grains.bed_file);
    d = from_bed(dem::read_bed(where), hf);
    check_inside(s, d, where, "grains.bed");
  } else if (generated_bed_key(s) == "grains.bed") {
    d = from_bed(generate(s, progress), hf);
  }
  for (auto& g : s.grains.list) {
    d.x.push_back(g.center.x);
    d.y.push_back(g.center.y);
    d.r.push_back(g.radius);
    d.rh.push_back(g.radius * hf);
  }
  return d;
}

}  // namespace je::sim
