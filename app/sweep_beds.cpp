// Shared beds of a study: cases that would deposit the same generated bed (same seed, size,
// width, height and deposition law: every field of the dem::BedSpec their scene gives) get it
// deposited once, by one `jeterosion bed` child, into OUT/beds/, and read it as a bed file.
// Why: in the paper studies the grid crosses each bed with two viscosities, and a 1 mm bed's
// deposition (~22,000 grains, 800-870 s on one core) costs ~1.8x the onset run it prepares
// (~470 s); sharing pays it once per bed instead of once per case. A bed file holds the
// positions in %.17g (bed_io.cpp), so a case reading it starts from the same bits as a case that
// deposits it (tested: summary scalars and step counts the same with and without sharing).
// Cost: one scene parse per pending case at the start (the study loader already parses each).
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/sweep_parts.hpp"
#include "sim/scene/parse.hpp"
#include "sim/dem/bed.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::app {
namespace fs = std::filesystem;

namespace {
// Every field of the deposition's input, in full precision: equal texts, equal beds.
std::string bed_key(const dem::BedSpec& b, int threads) {
  const dem::ContactParams& c = b.contact;
  char t[1024];
  std::snprintf(t, sizeof t,
                "w=%.17g h=%.17g D=%.17g p=%.17g rho=%.17g seed=%" PRIu64
                " g=%.17g fill=%.17g settle=%.17g hold=%.17g tmax=%.17g damp=%.17g kn=%.17g zeta=%.17g law=%d ks=%.17g "
                "kt=%.17g mu=%.17g mur=%.17g kr=%.17g cap=%.17g shear=%d roll=%d threads=%d",
                b.width, b.height, b.mean_diameter, b.polydispersity, b.density, std::uint64_t(b.seed), b.gravity,
                b.fill_factor, b.settle_speed_fraction, b.settle_hold_time, b.max_time, b.local_damping, c.kn,
                c.damping_ratio, int(c.tangential), c.ks, c.kt, c.mu, c.mu_roll, c.k_roll, c.viscous_cap,
                int(c.has_shear), int(c.has_rolling), threads);
  return t;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}
}  // namespace

BedPlan plan_shared_beds(const Study& study, const std::vector<Case>& cases, const std::vector<int>& pending,
                         const std::string& out, int threads) {
  // Every case of the study is keyed, not only the pending ones: a bed that two cases of the
  // study read is shared even when --only runs one of them now (the other finds it in OUT/beds).
  struct Need { std::string key, set_key; std::uint64_t seed; double diameter; };
  std::vector<Need> need(cases.size());
  std::map<std::string, int> users;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const scene::SceneSpec spec = scene::load_scene(study.base_scene, case_overrides(study, cases[k]));
    const std::string set_key = sim::generated_bed_key(spec);
    if (set_key.empty()) continue;
    const dem::BedSpec b = sim::bed_spec_of(spec);
    need[k] = {bed_key(b, threads), set_key, std::uint64_t(b.seed), b.mean_diameter};
    ++users[need[k].key];
  }
  BedPlan plan;
  std::map<std::string, int> group_of_key;
  for (const int k : pending) {
    const std::size_t i = std::size_t(k);
    if (need[i].key.empty() || users[need[i].key] < 2) continue;  // a bed of one case: it deposits its own, as before
    auto [it, fresh] = group_of_key.emplace(need[i].key, int(plan.groups.size()));
    if (fresh) {
      BedGroup g;
      g.key = need[i].key;
      char name[160];
      std::snprintf(name, sizeof name, "bed_seed%" PRIu64 "_D%.4gmm_%016" PRIx64, need[i].seed, need[i].diameter * 1e3,
                    fnv1a(g.key));
      g.name = name;
      g.file = fs::absolute(fs::path(out) / "beds" / (g.name + ".txt")).lexically_normal().string();
      g.set_key = need[i].set_key;
      g.overrides = case_overrides(study, cases[i]);
      plan.groups.push_back(std::move(g));
    }
    plan.groups[std::size_t(it->second)].case_ids.push_back(cases[i].id);
    plan.group_of[k] = it->second;
  }
  return plan;
}

std::vector<int> deal_to_rank(const std::vector<int>& pending, const BedPlan& plan, int rank, int size) {
  // Units in pending order: a shared bed's cases together (one rank deposits it and runs them,
  // so ranks need no shared file system), every other case alone; unit u goes to rank u % size.
  std::map<int, int> unit_of_group;
  std::vector<int> mine;
  int units = 0;
  for (const int k : pending) {
    int u;
    const auto g = plan.group_of.find(k);
    if (g == plan.group_of.end()) {
      u = units++;
    } else {
      auto [it, fresh] = unit_of_group.emplace(g->second, units);
      if (fresh) ++units;
      u = it->second;
    }
    if (u % size == rank) mine.push_back(k);
  }
  return mine;
}

}  // namespace je::app
