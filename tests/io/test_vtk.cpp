// VTK XML writers, read back: a small XML reader (elements, attributes, text) parses each
// file; the tests check the element structure VTK's XML readers expect (VTKFile type,
// ImageData/PolyData/Collection, Piece sizes), every array's name, type and component
// count, the appended-binary layout (UInt64 byte count + data at the stated offsets), and
// the values themselves (velocity as (ux, uy, 0), grain attributes, collection times).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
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

// ---- a minimal XML reader: enough for VTK's XML formats (no entities beyond the five,
// no CDATA). Stops at <AppendedData>: its raw block is returned separately. ----
struct Node {
  std::string name, text;
  std::map<std::string, std::string> attr;
  std::vector<std::unique_ptr<Node>> kids;
  const Node* child(const std::string& n) const {
    for (auto& k : kids)
      if (k->name == n) return k.get();
    return nullptr;
  }
  std::vector<const Node*> all(const std::string& n) const {
    std::vector<const Node*> o;
    for (auto& k : kids)
      if (k->name == n) o.push_back(k.get());
    return o;
  }
};
struct Doc {
  std::unique_ptr<Node> root;
  std::string appended;  // bytes after the '_' marker of a raw AppendedData block
};
std::string unescape(std::string s) {
  const std::pair<const char*, const char*> ents[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}};
  for (auto [e, c] : ents)
    for (auto k = s.find(e); k != std::string::npos; k = s.find(e, k + 1)) s.replace(k, std::strlen(e), c);
  return s;
}
Doc parse_xml(const std::string& s) {
  Doc d;
  std::size_t i = 0;
  std::vector<Node*> stack;
  auto fail = [&](const char* why) { FAIL("XML: " << why << " at byte " << i); };
  while (i < s.size()) {
    if (s[i] != '<') {
      const std::size_t j = s.find('<', i);
      if (!stack.empty()) stack.back()->text += s.substr(i, j - i);
      if (j == std::string::npos) break;
      i = j;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) { i = s.find("-->", i) + 3; continue; }
    if (s.compare(i, 2, "<?") == 0) { i = s.find("?>", i) + 2; continue; }
    if (s.compare(i, 2, "</") == 0) {
      const std::size_t j = s.find('>', i);
      const std::string name = s.substr(i + 2, j - i - 2);
      if (stack.empty() || stack.back()->name != name) fail("mismatched end tag");
      stack.pop_back();
      i = j + 1;
      continue;
    }
    auto n = std::make_unique<Node>();
    std::size_t j = i + 1;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j])) && s[j] != '>' && s[j] != '/') ++j;
    n->name = s.substr(i + 1, j - i - 1);
    bool closed = false;
    for (;;) {
      while (std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (s[j] == '/') { closed = true; j += 2; break; }
      if (s[j] == '>') { ++j; break; }
      const std::size_t eq = s.find('=', j);
      const std::string key = s.substr(j, eq - j);
      if (s[eq + 1] != '"') fail("unquoted attribute");
      const std::size_t q = s.find('"', eq + 2);
      if (n->attr.count(key)) fail("duplicate attribute");
      n->attr[key] = unescape(s.substr(eq + 2, q - eq - 2));
      j = q + 1;
    }
    Node* raw = n.get();
    if (stack.empty()) {
      if (d.root) fail("two root elements");
      d.root = std::move(n);
    } else {
      stack.back()->kids.push_back(std::move(n));
    }
    i = j;
    if (!closed) stack.push_back(raw);
    if (raw->name == "AppendedData" && !closed) {
      const std::size_t us = s.find('_', i);
      const std::size_t end = s.rfind("</AppendedData>");
      if (us == std::string::npos || end == std::string::npos || end < us) fail("bad AppendedData");
      d.appended = s.substr(us + 1, end - us - 1);
      i = end;
    }
  }
  if (!stack.empty()) fail("unclosed element");
  if (!d.root) fail("no root element");
  return d;
}
std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}
// appended array at `offset`: UInt64 byte count then that many bytes of float32
std::vector<float> appended_floats(const Doc& d, std::uint64_t offset) {
  REQUIRE(offset + 8 <= d.appended.size());
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, d.appended.data() + offset, 8);
  REQUIRE(offset + 8 + bytes <= d.appended.size());
  std::vector<float> v(bytes / 4);
  std::memcpy(v.data(), d.appended.data() + offset + 8, bytes);
  return v;
}
}  // namespace

TEST_CASE("write_vti: ImageData with scalar fields and velocity as a 3-vector, read back", "[unit]") {
  const int nx = 10, ny = 4, n = nx * ny;
  std::vector<float> speed(n), pressure(n), shear(n), ux(n), uy(n);
  for (int k = 0; k < n; ++k) {
    ux[k] = 0.01f * k;
    uy[k] = -0.02f * k;
    speed[k] = std::hypot(ux[k], uy[k]);
    pressure[k] = k == 3 ? std::nanf("") : -1.0f * k;
    shear[k] = 0.5f + k;
  }
  FrameView v;
  v.scene_name = "a<b";
  v.time_s = 0.25;
  v.lx = 1.0; v.ly = 0.4; v.dx = 0.1;
  v.speed = {speed, nx, ny, "speed", "m/s"};
  v.pressure = {pressure, nx, ny, "pressure", "Pa"};
  v.shear = {shear, nx, ny, "shear", "Pa"};
  v.ux = {ux, nx, ny, "ux", "m/s"};
  v.uy = {uy, nx, ny, "uy", "m/s"};
  const fs::path p = temp_path("je_test.vti");
  io::write_vti(p.string(), v);
  const Doc d = parse_xml(slurp(p));
  REQUIRE(d.root->name == "VTKFile");
  CHECK(d.root->attr.at("type") == "ImageData");
  CHECK(d.root->attr.at("header_type") == "UInt64");
  CHECK(d.root->attr.at("byte_order") == "LittleEndian");
  const Node* img = d.root->child("ImageData");
  REQUIRE(img);
  CHECK(img->attr.at("WholeExtent") == "0 10 0 4 0 1");
  CHECK(numbers(img->attr.at("Spacing")) == std::vector<double>{0.1, 0.1, 0.1});
  const Node* fd = img->child("FieldData");
  REQUIRE(fd);
  REQUIRE(fd->child("DataArray"));
  CHECK(fd->child("DataArray")->attr.at("Name") == "TimeValue");
  CHECK(numbers(fd->child("DataArray")->text) == std::vector<double>{0.25});
  const Node* piece = img->child("Piece");
  REQUIRE(piece);
  const Node* cd = piece->child("CellData");
  REQUIRE(cd);
  CHECK(cd->attr.at("Vectors") == "velocity");
  std::map<std::string, const Node*> arrays;
  for (const Node* a : cd->all("DataArray")) arrays[a->attr.at("Name")] = a;
  // scalars present in the view, the velocity vector; no loose ux / uy
  CHECK(arrays.size() == 4);
  for (const char* name : {"speed", "pressure", "shear", "velocity"}) {
    INFO(name);
    REQUIRE(arrays.count(name));
    CHECK(arrays[name]->attr.at("type") == "Float32");
    CHECK(arrays[name]->attr.at("format") == "appended");
  }
  CHECK(arrays["speed"]->attr.at("NumberOfComponents") == "1");
  CHECK(arrays["velocity"]->attr.at("NumberOfComponents") == "3");
  // values at their offsets
  const auto sp = appended_floats(d, std::stoull(arrays["speed"]->attr.at("offset")));
  const auto pr = appended_floats(d, std::stoull(arrays["pressure"]->attr.at("offset")));
  const auto sh = appended_floats(d, std::stoull(arrays["shear"]->attr.at("offset")));
  const auto vel = appended_floats(d, std::stoull(arrays["velocity"]->attr.at("offset")));
  REQUIRE(sp.size() == std::size_t(n));
  REQUIRE(pr.size() == std::size_t(n));
  REQUIRE(sh.size() == std::size_t(n));
  REQUIRE(vel.size() == std::size_t(3 * n));
  CHECK(sp[7] == speed[7]);
  CHECK(std::isnan(pr[3]));
  CHECK(pr[5] == -5.0f);
  CHECK(sh[12] == 12.5f);
  for (int k : {0, 7, 39}) {
    CHECK(vel[3 * k] == ux[k]);
    CHECK(vel[3 * k + 1] == uy[k]);
    CHECK(vel[3 * k + 2] == 0.0f);
  }
  CHECK(d.root->child("AppendedData")->attr.at("encoding") == "raw");
  fs::remove(p);
}

TEST_CASE("write_vtp: grains as points with id, vectors and forces, read back", "[unit]") {
  std::vector<DiskDraw> disks;
  for (int k = 0; k < 11; ++k) {
    DiskDraw d{0.1f * k, 0.01f, 0.005f + 0.001f * k, k % 2 ? DiskKind::Grain : DiskKind::Obstacle,
               0.2f, 0.001f * k, k == 3, k == 5};
    d.id = std::uint32_t(100 + k);
    d.vx = 0.5f * k;
    d.vy = -0.25f * k;
    d.omega = 2.0f * k;
    d.hfx = 1.5f * k;
    d.hfy = -3.0f;
    d.cfx = 0.125f;
    d.cfy = 4.0f * k;
    d.surface = k > 8;
    if (k == 5) d.first_mover_rank = 2;
    disks.push_back(d);
  }
  FrameView v;
  v.time_s = 0.5;
  v.disks = disks;
  const fs::path p = temp_path("je_test.vtp");
  io::write_vtp(p.string(), v);
  const Doc d = parse_xml(slurp(p));
  REQUIRE(d.root->name == "VTKFile");
  CHECK(d.root->attr.at("type") == "PolyData");
  const Node* poly = d.root->child("PolyData");
  REQUIRE(poly);
  REQUIRE(poly->child("FieldData"));
  CHECK(numbers(poly->child("FieldData")->child("DataArray")->text) == std::vector<double>{0.5});
  const Node* piece = poly->child("Piece");
  REQUIRE(piece);
  CHECK(piece->attr.at("NumberOfPoints") == "11");
  CHECK(piece->attr.at("NumberOfVerts") == "11");
  std::map<std::string, std::pair<int, std::vector<double>>> arrays;  // name -> components, values
  for (const Node* a : piece->child("PointData")->all("DataArray"))
    arrays[a->attr.at("Name")] = {std::stoi(a->attr.at("NumberOfComponents")), numbers(a->text)};
  const std::map<std::string, int> want = {{"radius", 1},          {"id", 1},
                                           {"kind", 1},            {"velocity", 3},
                                           {"angular_velocity", 1}, {"hydraulic_force", 3},
                                           {"contact_force", 3},   {"speed", 1},
                                           {"displacement", 1},    {"surface", 1},
                                           {"prominent", 1},       {"first_mover", 1}};
  CHECK(arrays.size() == want.size());
  for (auto& [name, comps] : want) {
    INFO(name);
    REQUIRE(arrays.count(name));
    CHECK(arrays[name].first == comps);
    CHECK(arrays[name].second.size() == std::size_t(11 * comps));
  }
  for (int k : {0, 4, 10}) {
    INFO("disk " << k);
    CHECK(arrays["radius"].second[k] == Approx(0.005 + 0.001 * k));
    CHECK(arrays["id"].second[k] == 100 + k);
    CHECK(arrays["kind"].second[k] == (k % 2));
    CHECK(arrays["velocity"].second[3 * k] == Approx(0.5 * k));
    CHECK(arrays["velocity"].second[3 * k + 1] == Approx(-0.25 * k));
    CHECK(arrays["velocity"].second[3 * k + 2] == 0);
    CHECK(arrays["angular_velocity"].second[k] == Approx(2.0 * k));
    CHECK(arrays["hydraulic_force"].second[3 * k] == Approx(1.5 * k));
    CHECK(arrays["hydraulic_force"].second[3 * k + 1] == Approx(-3.0));
    CHECK(arrays["contact_force"].second[3 * k] == Approx(0.125));
    CHECK(arrays["contact_force"].second[3 * k + 1] == Approx(4.0 * k));
    CHECK(arrays["surface"].second[k] == (k > 8 ? 1 : 0));
  }
  CHECK(arrays["prominent"].second[3] == 1);
  CHECK(arrays["first_mover"].second[5] == 2);  // onset rank
  CHECK(arrays["first_mover"].second[4] == 0);
  const Node* pts = piece->child("Points")->child("DataArray");
  CHECK(pts->attr.at("NumberOfComponents") == "3");
  const auto xyz = numbers(pts->text);
  REQUIRE(xyz.size() == 33);
  CHECK(xyz[3 * 7] == Approx(0.7));
  CHECK(xyz[3 * 7 + 2] == 0);
  std::map<std::string, std::vector<double>> verts;
  for (const Node* a : piece->child("Verts")->all("DataArray")) verts[a->attr.at("Name")] = numbers(a->text);
  REQUIRE(verts["connectivity"].size() == 11);
  REQUIRE(verts["offsets"].size() == 11);
  CHECK(verts["connectivity"][10] == 10);
  CHECK(verts["offsets"][10] == 11);
  fs::remove(p);
}

TEST_CASE("VtkSeries: vtk/ files and one .pvd collection per kind with the times", "[unit]") {
  const fs::path dir = temp_path("je_test_vtk_series");
  fs::remove_all(dir);
  const int nx = 4, ny = 3;
  std::vector<float> f(nx * ny, 1.0f);
  std::vector<DiskDraw> disks(2);
  {
    io::VtkSeries series((dir / "vtk").string());
    for (int k = 0; k < 3; ++k) {
      FrameView v;
      v.time_s = 0.1 * k;
      v.lx = 0.4; v.ly = 0.3; v.dx = 0.1;
      v.speed = {f, nx, ny, "speed", "m/s"};
      v.ux = {f, nx, ny, "ux", "m/s"};
      v.uy = {f, nx, ny, "uy", "m/s"};
      if (k > 0) v.disks = disks;  // the disk collection starts at the second frame
      series.write(v, k);
    }
  }
  for (const char* kind : {"fluid", "grains"}) {
    INFO(kind);
    const fs::path pvd = dir / "vtk" / (std::string(kind) + ".pvd");
    REQUIRE(fs::exists(pvd));
    const Doc d = parse_xml(slurp(pvd));
    CHECK(d.root->attr.at("type") == "Collection");
    const Node* c = d.root->child("Collection");
    REQUIRE(c);
    const auto sets = c->all("DataSet");
    const std::size_t want = std::string(kind) == "fluid" ? 3 : 2;
    REQUIRE(sets.size() == want);
    for (std::size_t k = 0; k < sets.size(); ++k) {
      const int index = int(k + 3 - want);
      CHECK(std::stod(sets[k]->attr.at("timestep")) == Approx(0.1 * index));
      const fs::path file = dir / "vtk" / sets[k]->attr.at("file");
      CHECK(fs::exists(file));
      CHECK(file.extension() == (std::string(kind) == "fluid" ? ".vti" : ".vtp"));
      CHECK(parse_xml(slurp(file)).root->name == "VTKFile");
    }
  }
  fs::remove_all(dir);
}
