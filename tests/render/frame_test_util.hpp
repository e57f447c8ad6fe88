#pragma once
// Small helpers for render tests: a synthetic FrameView that owns its storage.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "sim/view.hpp"

namespace je::render::test {

struct OwnedFrame {
  std::vector<float> speed, pressure, ux, uy;
  std::vector<DiskDraw> disks;
  std::vector<Segment> nozzles;
  FrameView v;
};

// lx x ly domain, nx x ny cells; speed = linear ramp in x: value(i) = i / (nx - 1).
inline OwnedFrame ramp_frame(int nx, int ny, double lx, double ly) {
  OwnedFrame o;
  o.speed.resize(static_cast<std::size_t>(nx) * ny);
  o.pressure.resize(o.speed.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      o.speed[j * nx + i] = static_cast<float>(i) / (nx - 1);
      o.pressure[j * nx + i] = static_cast<float>(j) / (ny - 1) * 2.0f - 1.0f;
    }
  o.v.scene_name = "ramp";
  o.v.effects = "fluid";
  o.v.time_s = 0.125;
  o.v.inlet_velocity = 1.5;
  o.v.lx = lx;
  o.v.ly = ly;
  o.v.dx = lx / nx;
  o.v.speed = {o.speed, nx, ny, "speed", "m/s"};
  o.v.pressure = {o.pressure, nx, ny, "pressure", "Pa"};
  return o;
}

// A per-process scratch directory: ctest may run the same test from two build trees at once.
inline std::filesystem::path temp_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

inline int channel_diff(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

}  // namespace je::render::test
