#pragma once
// [SECTION] Surface of a bed: the grains exposed to the fluid from above, the elevation
// profile, and the prominent grains (paper Section 4, Fig. 8: onset starts at grains that
// stand out of the surface near the jet axis).
// Method: vertical rays from above at x samples spaced sample_dx (default D_min/10); a ray
// hits the disk with the highest chord top y + sqrt(R^2 - (x - x_c)^2). Surface grains are the
// disks hit first by at least one ray; elevation(x) is that top. A grain narrower than the
// spacing can be missed, hence the fine default. Cost O(N * 2R/sample_dx) (~20 per grain).
// Prominence of a surface grain = (y_c + R) - mean elevation over |x - x_c| <= window/2
// (window = window_diameters * D_mean, default 5); prominent if prominence >
// prominence_fraction * D_mean (default 0.25) and |x_c - axis_x| < half_range (paper: H).
#include <cstddef>
#include <limits>
#include <vector>

#include "sim/core/disk_view.hpp"

namespace je::dem {

struct SurfaceSpec {
  double x_begin = 0, x_end = 0;  // sampled range (m), e.g. [0, bed width]
  double mean_diameter = 3e-3;    // m
  double sample_dx = 0;           // m; 0 = D_mean / 15 (about D_min/10 at polydispersity 1.5)
  double window_diameters = 5;    // running-mean window, in D_mean
  double prominence_fraction = 0.25;
  double axis_x = 0;              // jet axis (m)
  double half_range = std::numeric_limits<double>::infinity();  // m (paper: H)
};

struct SurfaceGrain {
  std::size_t id = 0;     // index into the DiskView
  double x = 0;           // centre x (m)
  double top = 0;         // y_c + R (m)
  double prominence = 0;  // top - local mean elevation (m)
};

struct Surface {
  std::vector<double> xs, elevation;  // samples; elevation = -inf where no grain
  std::vector<SurfaceGrain> grains;   // surface grains, by increasing x
  std::vector<SurfaceGrain> prominent;  // subset (within the axis range), by increasing x
};

// Throws InputError for x_end <= x_begin or a non-positive mean diameter.
Surface detect_surface(const DiskView& disks, const SurfaceSpec& spec);

}  // namespace je::dem
