// VTK XML writers: well-formed headers and the right number of values per array.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "sim/io/vtk.hpp"

using namespace je;
namespace fs = std::filesystem;

namespace {
// per-process names: ctest may run the same test from two build trees at once
fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("write_vti: ImageData with appended raw cell fields", "[unit]") {
  const int nx = 10, ny = 4;
  std::vector<float> speed(nx * ny), pressure(nx * ny);
  for (int k = 0; k < nx * ny; ++k) { speed[k] = 0.5f * k; pressure[k] = k == 3 ? std::nanf("") : -1.0f * k; }
  FrameView v;
  v.scene_name = "a<b";
  v.lx = 1.0; v.ly = 0.4; v.dx = 0.1;
  v.speed = {speed, nx, ny, "speed", "m/s"};
  v.pressure = {pressure, nx, ny, "pressure", "Pa"};
  const fs::path p = temp_path("je_test.vti");
  io::write_vti(p.string(), v);
  const std::string s = slurp(p);
  CHECK(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\"", 0) == 0);
  CHECK(s.find("WholeExtent=\"0 10 0 4 0 1\"") != std::string::npos);
  CHECK(s.find("Spacing=\"0.1 0.1 0.1\"") != std::string::npos);
  CHECK(s.find("a&lt;b") != std::string::npos);
  CHECK(count(s, "<DataArray type=\"Float32\"") == 2);
  CHECK(s.size() > 12);
  CHECK(s.substr(s.size() - 11) == "</VTKFile>\n");
  // appended block: "_" then per array a UInt64 byte count (nx*ny*4) and the raw floats
  const std::size_t us = s.find("_", s.find("<AppendedData"));
  REQUIRE(us != std::string::npos);
  std::uint64_t n0 = 0, n1 = 0;
  std::memcpy(&n0, s.data() + us + 1, 8);
  CHECK(n0 == nx * ny * 4u);
  std::memcpy(&n1, s.data() + us + 1 + 8 + n0, 8);
  CHECK(n1 == nx * ny * 4u);
  float f7 = 0;
  std::memcpy(&f7, s.data() + us + 1 + 8 + 7 * 4, 4);
  CHECK(f7 == 3.5f);
  // the second array's offset attribute matches the layout
  CHECK(s.find("offset=\"" + std::to_string(8 + n0) + "\"") != std::string::npos);
  fs::remove(p);
}

TEST_CASE("write_vtp: one point per disk with its attributes", "[unit]") {
  std::vector<DiskDraw> disks;
  for (int k = 0; k < 11; ++k)
    disks.push_back({0.1f * k, 0.01f, 0.005f, k % 2 ? DiskKind::Grain : DiskKind::Obstacle,
                     0.2f, 0.0f, k == 3, k == 4});
  FrameView v;
  v.disks = disks;
  const fs::path p = temp_path("je_test.vtp");
  io::write_vtp(p.string(), v);
  const std::string s = slurp(p);
  CHECK(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0) == 0);
  CHECK(s.find("NumberOfPoints=\"11\"") != std::string::npos);
  CHECK(s.find("NumberOfVerts=\"11\"") != std::string::npos);
  // every ascii array holds 11 values (points: 33)
  std::regex arr("<DataArray type=\"(\\w+)\" (?:Name=\"(\\w+)\" )?(?:NumberOfComponents=\"3\" )?format=\"ascii\">([^<]*)</DataArray>");
  int arrays = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), arr); it != std::sregex_iterator(); ++it) {
    std::istringstream vals((*it)[3].str());
    std::string tok;
    int n = 0;
    while (vals >> tok) ++n;
    INFO("array " << (*it)[2].str());
    CHECK(n == ((*it)[2].str().empty() ? 33 : 11));
    ++arrays;
  }
  CHECK(arrays == 9);  // 6 point-data arrays + points + connectivity + offsets
  CHECK(s.find("</VTKFile>") != std::string::npos);
  fs::remove(p);
}
