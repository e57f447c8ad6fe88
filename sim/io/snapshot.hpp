#pragma once
// Snapshots: a compact binary copy of one FrameView (SI), so any saved frame can be
// re-rendered, re-coloured or converted later without re-running the simulation
// (architecture guideline 12: "a frame renders from a saved snapshot"). No GL here.
//
// Format, little-endian, version 1 (all counts u32, strings u32 length + bytes):
//   "JESNAP\0\0" (8 B) | u32 version
//   str scene_name | str effects | f64 time_s, inlet_velocity, lx, ly, dx, jet_axis_x
//   u32 n_fields, each: str name | str unit | i32 nx, ny | f32[nx*ny] data (NaN = solid)
//   u32 n_disks,  each: f32 x, y, r | u8 kind | f32 speed, displacement | u8 prominent, first_mover
//   u32 n_nozzles, each: f32 x0, y0, x1, y1
//   "JEEND\0\0\0" (8 B)
// Size ~ 4 B/cell/field + 23 B/disk: a 512x256 speed field with 2000 grains is 0.57 MB.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/view.hpp"

namespace je::io {

inline constexpr std::uint32_t kSnapshotVersion = 1;

// Writes path + ".tmp" and renames it (a crash never leaves half a snapshot).
// Only the non-empty fields are stored. Throws std::runtime_error on I/O failure.
void write_snapshot(const std::string& path, const FrameView& v);

class Snapshot {
 public:
  // Throws je::InputError(path, ...) for a missing, foreign ("bad magic"), newer
  // ("unsupported version"), truncated ("truncated at byte N") or inconsistent file.
  static Snapshot read(const std::string& path);
  // Views into this snapshot's storage: valid while the Snapshot lives and is not moved.
  FrameView view() const;

  struct Field {
    std::string name, unit;
    int nx = 0, ny = 0;
    std::vector<float> data;
  };
  std::string scene_name, effects;
  double time_s = 0, inlet_velocity = 0, lx = 0, ly = 0, dx = 0, jet_axis_x = 0;
  std::vector<Field> fields;
  std::vector<DiskDraw> disks;
  std::vector<Segment> nozzles;
};

}  // namespace je::io
