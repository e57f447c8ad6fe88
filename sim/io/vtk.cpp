#include "sim/io/vtk.hpp"

#include "sim/io/files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace je::io {

namespace {

// every VTK file through the one checked atomic writer (files.hpp), its error naming the format
void write_atomic_binary(const std::string& path, const std::string& data) {
  try {
    write_file_atomic(path, data);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("vtk: ") + e.what());
  }
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

void write_vti(const std::string& path, const FrameView& v) {
  const FieldView* scalars[] = {&v.speed, &v.pressure, &v.vorticity, &v.shear};
  const char* names[] = {"speed", "pressure", "vorticity", "shear"};
  int nx = 0, ny = 0;
  auto take = [&](const FieldView& f) {
    if (f.empty()) return false;
    if (nx == 0 && ny == 0) { nx = f.nx; ny = f.ny; }
    ensure(f.nx == nx && f.ny == ny, "write_vti: fields of different sizes");
    ensure(f.data.size() >= static_cast<std::size_t>(nx) * ny, "write_vti: field data too short");
    return true;
  };
  std::vector<int> present;
  for (int k = 0; k < 4; ++k)
    if (take(*scalars[k])) present.push_back(k);
  const bool vel_ux = take(v.ux), vel_uy = take(v.uy);
  const bool velocity = vel_ux && vel_uy;
  const double dx = v.dx > 0 ? v.dx : (nx > 0 ? v.lx / nx : 1.0);
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  std::ostringstream x;
  x.precision(9);
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <!-- jeterosion frame: scene " << xml_escape(v.scene_name) << ", t = " << v.time_s
    << " s, inlet " << v.inlet_velocity << " m/s; SI units, NaN = solid cell -->\n"
    << "  <ImageData WholeExtent=\"0 " << nx << " 0 " << ny << " 0 1\" Origin=\"0 0 0\" Spacing=\""
    << dx << ' ' << dx << ' ' << dx << "\">\n"
    << "    <FieldData>\n"
    << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
    << v.time_s << "</DataArray>\n"
    << "    </FieldData>\n"
    << "    <Piece Extent=\"0 " << nx << " 0 " << ny << " 0 1\">\n"
    << "      <CellData" << (present.empty() ? "" : std::string(" Scalars=\"") + names[present[0]] + "\"")
    << (velocity ? " Vectors=\"velocity\"" : "") << ">\n";
  const std::uint64_t bytes = cells * sizeof(float), vbytes = 3 * bytes;
  std::uint64_t offset = 0;
  for (int k : present) {
    x << "        <DataArray type=\"Float32\" Name=\"" << names[k]
      << "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"" << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + bytes;
  }
  if (velocity) {
    x << "        <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" offset=\""
      << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + vbytes;
  }
  x << "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = x.str();
  out.reserve(out.size() + offset + 64);
  for (int k : present) {
    out.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    out.append(reinterpret_cast<const char*>(scalars[k]->data.data()), bytes);
  }
  if (velocity) {
    std::vector<float> xyz(3 * cells);
    for (std::size_t c = 0; c < cells; ++c) {
      xyz[3 * c] = v.ux.data[c];
      xyz[3 * c + 1] = v.uy.data[c];
      xyz[3 * c + 2] = 0.0f;
    }
    out.append(reinterpret_cast<const char*>(&vbytes), sizeof vbytes);
    out.append(reinterpret_cast<const char*>(xyz.data()), vbytes);
  }
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_atomic_binary(path, out);
}

void write_vtp(const std::string& path, const FrameView& v) {
  const std::size_t n = v.disks.size();
  std::ostringstream x;
  x.precision(9);
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <!-- jeterosion disks: scene " << xml_escape(v.scene_name) << ", t = " << v.time_s
    << " s; SI units, forces per unit depth -->\n"
    << "  <PolyData>\n"
    << "    <FieldData>\n"
    << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
    << v.time_s << "</DataArray>\n"
    << "    </FieldData>\n"
    << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  auto array = [&](const char* type, const char* name, auto get) {
    x << "        <DataArray type=\"" << type << "\" Name=\"" << name
      << "\" NumberOfComponents=\"1\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) x << (k % 8 == 0 ? "          " : " ") << get(v.disks[k]) << (k % 8 == 7 || k + 1 == n ? "\n" : "");
    x << "        </DataArray>\n";
  };
  auto vector = [&](const char* name, auto get) {  // 3 components, z = 0
    x << "        <DataArray type=\"Float32\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const DiskDraw& d : v.disks) {
      const auto [a, b] = get(d);
      x << "          " << a << ' ' << b << " 0\n";
    }
    x << "        </DataArray>\n";
  };
  array("Float32", "radius", [](const DiskDraw& d) { return d.r; });
  array("Int32", "id", [](const DiskDraw& d) { return static_cast<long long>(d.id); });
  array("Int32", "kind", [](const DiskDraw& d) { return static_cast<int>(d.kind); });
  vector("velocity", [](const DiskDraw& d) { return std::pair{d.vx, d.vy}; });
  array("Float32", "angular_velocity", [](const DiskDraw& d) { return d.omega; });
  vector("hydraulic_force", [](const DiskDraw& d) { return std::pair{d.hfx, d.hfy}; });
  vector("contact_force", [](const DiskDraw& d) { return std::pair{d.cfx, d.cfy}; });
  array("Float32", "speed", [](const DiskDraw& d) { return d.speed; });
  array("Float32", "displacement", [](const DiskDraw& d) { return d.displacement; });
  array("Int32", "surface", [](const DiskDraw& d) { return d.surface ? 1 : 0; });
  array("Int32", "prominent", [](const DiskDraw& d) { return d.prominent ? 1 : 0; });
  // onset rank; a first mover of unknown rank (an old snapshot) is written as 1
  array("Int32", "first_mover", [](const DiskDraw& d) { return d.first_mover ? std::max(1, d.first_mover_rank) : 0; });
  x << "      </PointData>\n      <Points>\n"
    << "        <DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const DiskDraw& d : v.disks) x << "          " << d.x << ' ' << d.y << " 0\n";
  x << "        </DataArray>\n      </Points>\n      <Verts>\n"
    << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) x << (k % 16 == 0 ? "          " : " ") << k << (k % 16 == 15 || k + 1 == n ? "\n" : "");
  x << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) x << (k % 16 == 0 ? "          " : " ") << k + 1 << (k % 16 == 15 || k + 1 == n ? "\n" : "");
  x << "        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  write_atomic_binary(path, x.str());
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::ostringstream x;
  x.precision(12);
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const PvdEntry& e : entries)
    x << "    <DataSet timestep=\"" << e.time_s << "\" group=\"\" part=\"0\" file=\"" << xml_escape(e.file)
      << "\"/>\n";
  x << "  </Collection>\n</VTKFile>\n";
  write_atomic_binary(path, x.str());
}

VtkSeries::VtkSeries(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("vtk: cannot create " + dir_ + ": " + ec.message());
}

void VtkSeries::write(const FrameView& v, int index) {
  char name[64];
  const bool fields = !v.speed.empty() || !v.pressure.empty() || !v.vorticity.empty() || !v.shear.empty() ||
                      (!v.ux.empty() && !v.uy.empty());
  if (fields) {
    std::snprintf(name, sizeof name, "fluid_%05d.vti", index);
    write_vti(dir_ + "/" + name, v);
    fluid_.push_back({v.time_s, name});
    write_pvd(dir_ + "/fluid.pvd", fluid_);
  }
  if (!v.disks.empty()) {
    std::snprintf(name, sizeof name, "grains_%05d.vtp", index);
    write_vtp(dir_ + "/" + name, v);
    grains_.push_back({v.time_s, name});
    write_pvd(dir_ + "/grains.pvd", grains_);
  }
}

}  // namespace je::io
