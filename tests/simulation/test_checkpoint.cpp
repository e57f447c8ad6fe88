// Checkpoint and restart (sim/simulation/checkpoint.cpp): a run continued from a checkpoint
// ends in the same bits as the straight run (populations, flags, grains, DEM contact history,
// coupling state, onset tracker, series), at 1 and at 2 OpenMP threads; a checkpoint of another
// scene, or a damaged one, is refused with InputError naming --restart.
#include <omp.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "sim/io/files.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {

// A small coupled jet-on-bed scene (the main job shrunk: 87 x 54 cells, ~60 grains): the jet
// reaches the bed inside the run, so grains move, contacts open and close, cells are covered
// and released and the onset tracker and series see it.
std::vector<std::string> small_onset(double duration) {
  return {"scene.duration=" + std::to_string(duration), "domain.size=[0.04, 0.025]", "inlet.center=0.02",
          "grains.bed_height=0.012", "grains.settle_time=0.01", "output.every=0.01", "onset.threshold=0.02"};
}

scene::SceneSpec spec_of(double duration, std::vector<std::string> extra = {}) {
  auto ov = small_onset(duration);
  for (auto& e : extra) ov.push_back(e);
  return scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/erosion_onset.toml", ov);
}

// the driver's part: step, and sample the series at the output cadence as `run` does
void advance(sim::Simulation& s, std::uint64_t to_step, std::uint64_t every) {
  while (s.steps() < to_step && !s.finished()) {
    s.step();
    if (s.steps() % every == 0) s.sample_series();
  }
}

std::string tmp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("je_test_") + name + "_" +
                                                    std::to_string(::getpid()) + ".jeck"))
      .string();
}

// The whole state as bytes: a checkpoint of it (header, state and checksum; nothing in it
// depends on the process or the wall clock).
std::string state_bytes(sim::Simulation& s, const char* name) {
  const std::string p = tmp_path(name);
  s.write_checkpoint(p, "");
  std::string b = io::read_file(p);
  std::remove(p.c_str());
  return b;
}

void straight_equals_restarted(int threads) {
  omp_set_num_threads(threads);
  const auto spec = spec_of(0.05);
  const std::uint64_t every = 100, t1 = 450, t2 = 900;

  sim::Simulation straight(spec);
  advance(straight, t2, every);

  sim::Simulation first(spec);
  advance(first, t1, every);
  const std::string ck = tmp_path("restart");
  const auto cost = first.write_checkpoint(ck, "driver bytes");
  CHECK(cost.bytes > 9 * std::size_t(89 * 56) * sizeof(double));  // the populations at least

  sim::Simulation restarted(spec);
  CHECK(restarted.read_checkpoint(ck) == "driver bytes");
  CHECK(restarted.steps() == t1);
  CHECK(restarted.time() == first.time());
  advance(restarted, t2, every);
  std::remove(ck.c_str());

  REQUIRE(straight.steps() == t2);
  REQUIRE(restarted.steps() == t2);
  // something happened between t1 and t2 (the test would be empty on a frozen state)
  REQUIRE(first.grain_count() > 20);
  const FrameView a = straight.view(), b = restarted.view(), c = first.view();
  double moved = 0;
  for (std::size_t i = 0; i < a.disks.size(); ++i) moved = std::max<double>(moved, std::abs(a.disks[i].x - c.disks[i].x));
  CHECK(moved > 0);
  // grain state, series and fields, bit for bit
  for (std::size_t i = 0; i < a.disks.size(); ++i) {
    INFO("grain " << i);
    REQUIRE(a.disks[i].x == b.disks[i].x);
    REQUIRE(a.disks[i].y == b.disks[i].y);
    REQUIRE(a.disks[i].omega == b.disks[i].omega);
  }
  for (auto& [name, table] : straight.series()) {
    INFO("series " << name);
    CHECK(table.rows() == t2 / every + 0);
    CHECK(table.str() == restarted.series().at(name).str());
  }
  CHECK(a.speed.data.size() > 0);
  CHECK(std::equal(a.speed.data.begin(), a.speed.data.end(), b.speed.data.begin(), b.speed.data.end(),
                   [](float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; }));
  // and everything else: the full state (populations, flags, contact history, pair list,
  // covers and links, onset tracker, steady detector) as the checkpoint writes it
  CHECK(state_bytes(straight, "a") == state_bytes(restarted, "b"));
}

}  // namespace

TEST_CASE("a restarted run ends in the same bits as the straight run, 1 thread", "[checkpoint]") {
  straight_equals_restarted(1);
}

TEST_CASE("a restarted run ends in the same bits as the straight run, 2 threads", "[checkpoint]") {
  straight_equals_restarted(2);
}

TEST_CASE("a checkpoint of another scene or a damaged one is refused", "[checkpoint]") {
  omp_set_num_threads(1);
  sim::Simulation s(spec_of(0.05));
  advance(s, 50, 100);
  const std::string ck = tmp_path("refuse");
  s.write_checkpoint(ck, "");

  SECTION("another viscosity: refused, and the Simulation is untouched") {
    sim::Simulation other(spec_of(0.05, {"fluid.viscosity=6e-5"}));
    try {
      other.read_checkpoint(ck);
      FAIL("accepted a checkpoint of another scene");
    } catch (const InputError& e) {
      CHECK(e.key == "--restart");
      CHECK(std::string(e.what()).find("another scene") != std::string::npos);
    }
    CHECK(other.steps() == 0);
  }
  SECTION("another contact-law reading or outlet relaxation: refused, naming the key and both values") {
    // Version 1 of the format listed SceneSpec fields by hand and accepted both of these.
    struct Case {
      std::vector<std::string> set;
      std::string key, value;
    };
    for (const Case& c : {Case{{"grains.tangential=spring", "grains.kt=0"}, "grains.tangential", "\"spring\""},
                          Case{{"boundary.outlet_pressure_relaxation=0.05"}, "boundary.outlet_pressure_relaxation",
                               "0.05"}}) {
      sim::Simulation other(spec_of(0.05, c.set));
      try {
        other.read_checkpoint(ck);
        FAIL("accepted a checkpoint of another scene: " << c.key);
      } catch (const InputError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("keys that differ: ") != std::string::npos);
        CHECK(what.find(c.key + " (checkpoint ") != std::string::npos);
        CHECK(what.find("this scene " + c.value + ")") != std::string::npos);
      }
      CHECK(other.steps() == 0);
    }
  }
  SECTION("the output keys that only choose files and frames may differ") {
    sim::Simulation more(spec_of(0.05, {"output.vtk=true", "output.frame_width=320"}));
    more.read_checkpoint(ck);
    CHECK(more.steps() == 50);
  }
  SECTION("a longer scene.duration is the same scene: the run may be continued longer") {
    sim::Simulation longer(spec_of(0.2));
    longer.read_checkpoint(ck);
    CHECK(longer.steps() == 50);
  }
  SECTION("a truncated file is refused") {
    std::string b = io::read_file(ck);
    io::write_file_atomic(ck, b.substr(0, b.size() / 2));
    sim::Simulation again(spec_of(0.05));
    CHECK_THROWS_AS(again.read_checkpoint(ck), InputError);
    CHECK(again.steps() == 0);
  }
  SECTION("a file that is not a checkpoint is refused") {
    io::write_file_atomic(ck, "[scene]\nname = \"x\"\n");
    sim::Simulation again(spec_of(0.05));
    CHECK_THROWS_AS(again.read_checkpoint(ck), InputError);
  }
  std::remove(ck.c_str());
}


// A checkpoint of an earlier build lacks the keys added since; at their defaults (which keep the
// earlier behaviour) they do not make it another scene, so a study run over several sessions
// survives a build that adds keys. Anything else that differs is named.
TEST_CASE("restart keys: a key new at its default is accepted, any other difference named", "[unit]") {
  const scene::SceneSpec s = spec_of(0.05);
  const std::string mine = sim::restart_key_lines(s);
  CHECK(sim::restart_key_differences(mine, mine, s).empty());
  auto without = [&](const std::string& key) {
    const std::size_t at = mine.find(key + " = ");
    REQUIRE(at != std::string::npos);
    std::string t = mine;
    t.erase(at, mine.find('\n', at) + 1 - at);
    return t;
  };
  // boundary.outlet_pressure_relaxation was added at 0.005, the earlier behaviour: accepted
  REQUIRE(mine.find("boundary.outlet_pressure_relaxation = 0.005\n") != std::string::npos);
  CHECK(sim::restart_key_differences(without("boundary.outlet_pressure_relaxation"), mine, s).empty());
  // a dynamic default (onset.edge_margin: one mean grain diameter) counts the same way
  if (mine.find("onset.edge_margin = ") != std::string::npos)
    CHECK(sim::restart_key_differences(without("onset.edge_margin"), mine, s).empty());
  // the same key absent from the checkpoint but set away from its default here: refused
  const scene::SceneSpec k = spec_of(0.05, {"boundary.outlet_pressure_relaxation=0.05"});
  const std::string mine_k = sim::restart_key_lines(k);
  const auto d = sim::restart_key_differences(without("boundary.outlet_pressure_relaxation"), mine_k, k);
  REQUIRE(d.size() == 1);
  CHECK(d[0] == "boundary.outlet_pressure_relaxation (checkpoint not set, this scene 0.05)");
  // a value that differs, and a key this build does not have: named
  const scene::SceneSpec v = spec_of(0.05, {"fluid.viscosity=6e-5"});
  const auto dv = sim::restart_key_differences(mine, sim::restart_key_lines(v), v);
  REQUIRE(dv.size() == 1);
  CHECK(dv[0].find("fluid.viscosity (checkpoint ") == 0);
  const auto dx = sim::restart_key_differences(mine + "fluid.old_key = 1\n", mine, s);
  REQUIRE(dx.size() == 1);
  CHECK(dx[0] == "fluid.old_key (checkpoint 1, this scene not set)");
}
