#include "sim/io/vtk.hpp"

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

void write_atomic_binary(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("vtk " + path + ": cannot open " + tmp + ": " + std::strerror(errno));
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error("vtk " + path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("vtk " + path + ": rename failed: " + ec.message());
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
  const FieldView* all[] = {&v.speed, &v.pressure, &v.vorticity, &v.ux, &v.uy};
  const char* names[] = {"speed", "pressure", "vorticity", "ux", "uy"};
  int nx = 0, ny = 0;
  std::vector<int> present;
  for (int k = 0; k < 5; ++k) {
    const FieldView& f = *all[k];
    if (f.empty()) continue;
    if (present.empty()) { nx = f.nx; ny = f.ny; }
    ensure(f.nx == nx && f.ny == ny, "write_vti: fields of different sizes");
    ensure(f.data.size() >= static_cast<std::size_t>(nx) * ny, "write_vti: field data too short");
    present.push_back(k);
  }
  const double dx = v.dx > 0 ? v.dx : (nx > 0 ? v.lx / nx : 1.0);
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
    << "      <CellData" << (present.empty() ? "" : std::string(" Scalars=\"") + names[present[0]] + "\"") << ">\n";
  const std::uint64_t bytes = static_cast<std::uint64_t>(nx) * ny * sizeof(float);
  std::uint64_t offset = 0;
  for (int k : present) {
    x << "        <DataArray type=\"Float32\" Name=\"" << names[k] << "\" format=\"appended\" offset=\""
      << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + bytes;
  }
  x << "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = x.str();
  out.reserve(out.size() + offset + 64);
  for (int k : present) {
    out.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    out.append(reinterpret_cast<const char*>(all[k]->data.data()), bytes);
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
    << " s; SI units -->\n"
    << "  <PolyData>\n"
    << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    << "      <PointData Scalars=\"radius\">\n";
  auto array = [&](const char* type, const char* name, auto get) {
    x << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) x << (k % 8 == 0 ? "          " : " ") << get(v.disks[k]) << (k % 8 == 7 || k + 1 == n ? "\n" : "");
    x << "        </DataArray>\n";
  };
  array("Float32", "radius", [](const DiskDraw& d) { return d.r; });
  array("Float32", "speed", [](const DiskDraw& d) { return d.speed; });
  array("Float32", "displacement", [](const DiskDraw& d) { return d.displacement; });
  array("Int32", "kind", [](const DiskDraw& d) { return static_cast<int>(d.kind); });
  array("Int32", "prominent", [](const DiskDraw& d) { return d.prominent ? 1 : 0; });
  array("Int32", "first_mover", [](const DiskDraw& d) { return d.first_mover ? 1 : 0; });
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

}  // namespace je::io
