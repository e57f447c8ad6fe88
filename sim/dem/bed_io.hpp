#pragma once
// [SECTION] Bed files: plain text, versioned, SI units stated in the header.
//   # jeterosion bed v1
//   # units: SI (m)
//   # seed: 1
//   # mean_diameter_m: 0.003
//   # polydispersity: 1.5
//   # width_m: 0.263
//   # density_kg_m3: 2230
//   # count: 2417
//   # columns: id x_m y_m r_m
//   0 1.6e-03 1.7e-03 1.4e-03
// Numbers are written with 17 significant digits, so a round trip is bit-exact.
// Velocities are not stored (a bed file is a settled state). Any other "# key: value" line is
// rejected, as is a missing first line, a wrong column count, a non-consecutive id, r <= 0,
// a non-finite number or a count mismatch: InputError with where = "file:line".
#include <string>

#include "sim/dem/bed.hpp"

namespace je::dem {

void write_bed(const std::string& path, const Bed& bed);
Bed read_bed(const std::string& path);

}  // namespace je::dem
