#pragma once
// [SECTION] FrameView: the only thing render/ sees of a simulation (render reads, sim writes).
// Plain const views in SI units. Built by sim (Simulation::view) or by the snapshot reader,
// so a frame renders the same from a live run and from a saved snapshot.
#include <cstdint>
#include <span>
#include <string>

#include "sim/core/core.hpp"

namespace je {

// A cell-centred scalar field: value of cell (i, j) at data[j * nx + i]; cell centre at
// ((i + 0.5) dx, (j + 0.5) dx); j = 0 is the bottom row. Solid cells hold NaN (drawn as solid).
struct FieldView {
  std::span<const float> data;
  int nx = 0, ny = 0;
  std::string name;  // "speed", "pressure", "vorticity", "ux", "uy"
  std::string unit;  // "m/s", "Pa", "1/s"
  bool empty() const { return data.empty(); }
};

enum class DiskKind : std::uint8_t { Obstacle, Grain };

struct DiskDraw {
  float x = 0, y = 0, r = 0;    // m (contact radius R)
  DiskKind kind = DiskKind::Obstacle;
  float speed = 0;              // m/s (grains): shading
  float displacement = 0;       // m since the settled position (grains)
  bool prominent = false;       // prominent surface grain (red circle, paper Fig. 8)
  bool first_mover = false;     // among the first grains to move (persistent marker)
};

struct Segment {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // m
};

struct FrameView {
  std::string scene_name;
  std::string effects;           // "fluid obstacles" ...
  double time_s = 0;
  double inlet_velocity = 0;     // peak inlet velocity now (m/s)
  double lx = 0, ly = 0, dx = 0; // domain size and cell size (m)
  double jet_axis_x = 0;         // m; x of the jet axis (for x/H labels)
  FieldView speed, pressure, vorticity, ux, uy;  // any may be empty
  std::span<const DiskDraw> disks;
  std::span<const Segment> nozzles;              // inlet segments
};

}  // namespace je
