#include "sim/dem/bed_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim/core/core.hpp"
#include "sim/io/files.hpp"

namespace je::dem {

namespace {
constexpr const char* kMagic = "# jeterosion bed v1";
constexpr const char* kColumns = "id x_m y_m r_m";
}  // namespace

void write_bed(const std::string& path, const Bed& bed) {
  const Disks& d = bed.disks;
  std::string text;
  char line[256];
  std::snprintf(line, sizeof line, "%s\n# units: SI (m)\n# seed: %llu\n# mean_diameter_m: %.17g\n", kMagic,
                static_cast<unsigned long long>(bed.seed), bed.mean_diameter);
  text += line;
  std::snprintf(line, sizeof line, "# polydispersity: %.17g\n# width_m: %.17g\n# density_kg_m3: %.17g\n",
                bed.polydispersity, bed.width, bed.density);
  text += line;
  std::snprintf(line, sizeof line, "# count: %zu\n# columns: %s\n", d.size(), kColumns);
  text += line;
  for (std::size_t i = 0; i < d.size(); ++i) {
    std::snprintf(line, sizeof line, "%zu %.17g %.17g %.17g\n", i, d.x[i], d.y[i], d.r[i]);
    text += line;
  }
  try {
    io::write_file_atomic(path, text);  // checked, atomic: an earlier bed file survives a failure
  } catch (const std::runtime_error& e) {
    throw InputError(path, "bed.file", e.what());
  }
}

Bed read_bed(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "bed.file", "cannot open bed file");
  Bed bed;
  bed.density = -1;
  long count = -1;
  bool have_columns = false;
  std::string line;
  int ln = 0;
  auto fail = [&](const std::string& msg) -> void {
    throw InputError(path + ":" + std::to_string(ln), "bed.file", msg);
  };
  auto number = [&](const std::string& s) {
    std::size_t pos = 0;
    double v = 0;
    try {
      v = std::stod(s, &pos);
    } catch (...) {
      fail("not a number: '" + s + "'");
    }
    if (pos != s.size() || !std::isfinite(v)) fail("not a finite number: '" + s + "'");
    return v;
  };
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (ln == 1) {
      if (line != kMagic) fail("not a jeterosion bed file (first line must be '" + std::string(kMagic) + "')");
      continue;
    }
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon == std::string::npos || line.size() < 2 || line[1] != ' ') fail("bad header line");
      const std::string key = line.substr(2, colon - 2);
      std::string val = line.substr(colon + 1);
      while (!val.empty() && val.front() == ' ') val.erase(0, 1);
      if (have_columns) fail("header line after the column line");
      if (key == "units") {
        if (val != "SI (m)") fail("unsupported units '" + val + "' (expected 'SI (m)')");
      } else if (key == "seed") {
        std::size_t pos = 0;
        try {
          bed.seed = static_cast<std::uint64_t>(std::stoull(val, &pos));
        } catch (...) {
          pos = std::string::npos;
        }
        if (pos != val.size()) fail("bad seed '" + val + "'");
      } else if (key == "mean_diameter_m") {
        bed.mean_diameter = number(val);
      } else if (key == "polydispersity") {
        bed.polydispersity = number(val);
      } else if (key == "width_m") {
        bed.width = number(val);
      } else if (key == "density_kg_m3") {
        bed.density = number(val);
        if (!(bed.density > 0)) fail("density must be > 0");
      } else if (key == "count") {
        count = static_cast<long>(number(val));
      } else if (key == "columns") {
        if (val != kColumns) fail("unexpected columns '" + val + "' (expected '" + kColumns + "')");
        have_columns = true;
      } else {
        fail("unknown header key '" + key + "'");
      }
      continue;
    }
    if (!have_columns || bed.density <= 0) fail("data before the '# columns:' / '# density_kg_m3:' header");
    std::istringstream ss(line);
    std::string f[5];
    int nf = 0;
    while (nf < 5 && ss >> f[nf]) ++nf;
    if (nf != 4) fail("expected 4 columns (" + std::string(kColumns) + "), got " + std::to_string(nf));
    if (number(f[0]) != static_cast<double>(bed.disks.size())) fail("ids must be 0, 1, 2, ... in order");
    const double x = number(f[1]), y = number(f[2]), r = number(f[3]);
    if (!(r > 0)) fail("radius must be > 0");
    bed.disks.add(x, y, r, bed.density);
  }
  if (ln == 0) throw InputError(path + ":1", "bed.file", "empty file");
  if (count < 0 || static_cast<std::size_t>(count) != bed.disks.size()) {
    ln = ln + 1;
    fail("count header " + std::to_string(count) + " does not match " +
         std::to_string(bed.disks.size()) + " data lines (truncated file?)");
  }
  for (std::size_t i = 0; i < bed.disks.size(); ++i)
    bed.surface_height = std::max(bed.surface_height, bed.disks.y[i] + bed.disks.r[i]);
  return bed;
}

}  // namespace je::dem
