#pragma once
// [SECTION] FrameView: the only thing render/ sees of a simulation (render reads, sim writes).
// Plain const views in SI units. Built by sim (Simulation::view) or by the snapshot reader,
// so a frame renders the same from a live run and from a saved snapshot.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "sim/core/core.hpp"

namespace je {

// A cell-centred scalar field: value of cell (i, j) at data[j * nx + i]; cell centre at
// ((i + 0.5) dx, (j + 0.5) dx); j = 0 is the bottom row. Solid cells hold NaN (drawn as solid).
struct FieldView {
  std::span<const float> data;
  int nx = 0, ny = 0;
  std::string name;  // one of kFieldNames
  std::string unit;  // "m/s", "Pa", "1/s"
  bool empty() const { return data.empty(); }
};

// The one list of cell fields a run can compute, frame, save and re-render: scene validation
// (output.fields, output.frames), the renderer (select_field) and `jeterosion render --field`
// all check names against it, so a name passes `check` exactly when it can be drawn.
//   speed |u| (m/s); pressure p - p0 (Pa); vorticity dv/dx - du/dy (1/s);
//   shear: the largest in-plane shear stress of the viscous stress, rho nu |S| (Pa);
//   ux, uy: the velocity components (m/s).
inline constexpr std::array<std::string_view, 6> kFieldNames = {"speed", "pressure", "vorticity",
                                                                "shear", "ux", "uy"};
inline bool is_field_name(std::string_view n) {
  for (std::string_view f : kFieldNames)
    if (f == n) return true;
  return false;
}
// Frame kinds: every field, plus "hot_spots" (the hydraulic force on each surface disk, drawn
// on the disks over the speed field in greys).
inline constexpr std::string_view kHotSpotsFrame = "hot_spots";
inline bool is_frame_name(std::string_view n) { return is_field_name(n) || n == kHotSpotsFrame; }
// "speed, pressure, vorticity, shear, ux or uy" for messages.
inline std::string field_names_joined() {
  std::string s;
  for (std::size_t k = 0; k < kFieldNames.size(); ++k)
    s += std::string(k == 0 ? "" : k + 1 == kFieldNames.size() ? " or " : ", ") + std::string(kFieldNames[k]);
  return s;
}

enum class DiskKind : std::uint8_t { Obstacle, Grain };

struct DiskDraw {
  float x = 0, y = 0, r = 0;    // m (contact radius R)
  DiskKind kind = DiskKind::Obstacle;
  float speed = 0;              // m/s (grains): shading
  float displacement = 0;       // m since the settled position (grains)
  bool prominent = false;       // prominent surface grain (red circle, paper Fig. 8)
  bool first_mover = false;     // among the first grains to move (persistent marker)
  // Additions (all optional: a snapshot written before they existed leaves the defaults).
  std::uint32_t id = 0;         // index within its kind (grain id as in the series and summary)
  float vx = 0, vy = 0;         // m/s (grains)
  float omega = 0;              // rad/s, counter-clockwise (grains)
  float hfx = 0, hfy = 0;       // hydraulic force from the fluid, N/m (per unit depth)
  float cfx = 0, cfy = 0;       // contact force from the other disks and walls, N/m (grains)
  bool surface = false;         // a surface disk of the bed (exposed to the flow)
  int first_mover_rank = 0;     // 1, 2, ...: order of onset among the first movers; 0: none/unknown
  float first_mover_time = 0;   // s: onset time of this first mover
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
  double jet_height = 0;         // H (m) of a jet scene, for the x/H axis; 0: not a jet scene
  double reference_velocity = 0; // m/s: the run's peak inlet velocity (fixed grain colour scales)
  double fluid_density = 0;      // kg/m^3 (0: dry scene)
  FieldView speed, pressure, vorticity, ux, uy;  // any may be empty
  FieldView shear;                               // may be empty
  std::span<const DiskDraw> disks;
  std::span<const Segment> nozzles;              // inlet segments
};

}  // namespace je
