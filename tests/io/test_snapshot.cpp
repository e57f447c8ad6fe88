// Snapshot round trip (bit-identical view) and the errors a corrupt file must raise.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "sim/io/snapshot.hpp"

using namespace je;
namespace fs = std::filesystem;

namespace {
// per-process names: ctest may run the same test from two build trees at once
fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}
struct Owned {
  std::vector<float> speed, vort;
  std::vector<DiskDraw> disks;
  std::vector<Segment> nozzles;
  FrameView v;
};

Owned sample() {
  Owned o;
  const int nx = 13, ny = 7;
  for (int k = 0; k < nx * ny; ++k) {
    o.speed.push_back(0.01f * k);
    o.vort.push_back(k % 5 == 0 ? std::nanf("") : -3.5f + 0.1f * k);
  }
  o.disks = {{0.1f, 0.2f, 0.01f, DiskKind::Obstacle, 0, 0, false, false},
             {0.3f, 0.05f, 0.02f, DiskKind::Grain, 0.7f, 1e-4f, true, false},
             {0.4f, 0.06f, 0.02f, DiskKind::Grain, 0.1f, 2e-4f, false, true}};
  o.nozzles = {{0.2f, 0.5f, 0.25f, 0.5f}};
  o.v.scene_name = "05_jet";
  o.v.effects = "fluid grains coupling";
  o.v.time_s = 1.25;
  o.v.inlet_velocity = 0.8;
  o.v.lx = 0.65; o.v.ly = 0.35; o.v.dx = 0.05; o.v.jet_axis_x = 0.225;
  o.v.speed = {o.speed, nx, ny, "speed", "m/s"};
  o.v.vorticity = {o.vort, nx, ny, "vorticity", "1/s"};
  o.v.disks = o.disks;
  o.v.nozzles = o.nozzles;
  return o;
}

bool same_bits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<char> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}
std::string error_of(const fs::path& p) {
  try {
    io::Snapshot::read(p.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("snapshot round trip gives an identical view", "[unit]") {
  const fs::path dir = temp_path("je_test_snapshot");
  fs::create_directories(dir);
  const fs::path p = dir / "frame.jesnap";
  Owned o = sample();
  io::write_snapshot(p.string(), o.v);
  CHECK_FALSE(fs::exists(p.string() + ".tmp"));
  const io::Snapshot s = io::Snapshot::read(p.string());
  const FrameView v = s.view();
  CHECK(v.scene_name == "05_jet");
  CHECK(v.effects == o.v.effects);
  CHECK(v.time_s == o.v.time_s);
  CHECK(v.inlet_velocity == o.v.inlet_velocity);
  CHECK(v.lx == o.v.lx);
  CHECK(v.ly == o.v.ly);
  CHECK(v.dx == o.v.dx);
  CHECK(v.jet_axis_x == o.v.jet_axis_x);
  CHECK(v.speed.nx == 13);
  CHECK(v.speed.ny == 7);
  CHECK(v.speed.unit == "m/s");
  CHECK(same_bits(v.speed.data, o.v.speed.data));
  CHECK(same_bits(v.vorticity.data, o.v.vorticity.data));  // NaN (solid) bits preserved
  CHECK(v.vorticity.unit == "1/s");
  CHECK(v.pressure.empty());
  CHECK(v.ux.empty());
  REQUIRE(v.disks.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(v.disks[k].x == o.disks[k].x);
    CHECK(v.disks[k].r == o.disks[k].r);
    CHECK(v.disks[k].kind == o.disks[k].kind);
    CHECK(v.disks[k].speed == o.disks[k].speed);
    CHECK(v.disks[k].displacement == o.disks[k].displacement);
    CHECK(v.disks[k].prominent == o.disks[k].prominent);
    CHECK(v.disks[k].first_mover == o.disks[k].first_mover);
  }
  REQUIRE(v.nozzles.size() == 1);
  CHECK(v.nozzles[0].x1 == 0.25f);
  // writing the re-read view gives the same bytes (format is canonical)
  const fs::path p2 = dir / "again.jesnap";
  io::write_snapshot(p2.string(), v);
  CHECK(slurp(p) == slurp(p2));
  fs::remove_all(dir);
}

TEST_CASE("corrupt, truncated and foreign snapshots throw InputError naming the problem", "[unit]") {
  const fs::path dir = temp_path("je_test_snapshot_bad");
  fs::create_directories(dir);
  const fs::path good = dir / "good.jesnap";
  Owned o = sample();
  io::write_snapshot(good.string(), o.v);
  const std::vector<char> bytes = slurp(good);

  const fs::path bad = dir / "bad.jesnap";
  spit(bad, {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0, 0});
  std::string e = error_of(bad);
  CHECK(e.find("bad magic") != std::string::npos);
  CHECK(e.find("bad.jesnap") != std::string::npos);

  std::vector<char> v2 = bytes;
  v2[8] = 99;  // version 99
  spit(bad, v2);
  CHECK(error_of(bad).find("unsupported version 99") != std::string::npos);

  for (std::size_t cut : {std::size_t{4}, std::size_t{20}, bytes.size() / 2, bytes.size() - 3}) {
    spit(bad, std::vector<char>(bytes.begin(), bytes.begin() + cut));
    e = error_of(bad);
    INFO("cut at " << cut << ": " << e);
    CHECK(e.find("truncated at byte " + std::to_string(cut)) != std::string::npos);
  }

  std::vector<char> huge = bytes;
  // field count sits after magic, version, two strings and six doubles
  const std::size_t nf_at = 8 + 4 + 4 + o.v.scene_name.size() + 4 + o.v.effects.size() + 48;
  REQUIRE(huge[nf_at] == 2);
  const std::uint32_t big = 0x7fffffff;
  std::memcpy(&huge[nf_at], &big, 4);
  spit(bad, huge);
  CHECK(error_of(bad).find("truncated") != std::string::npos);  // no huge allocation

  CHECK(error_of(dir / "missing.jesnap").find("cannot open") != std::string::npos);
  fs::remove_all(dir);
}
