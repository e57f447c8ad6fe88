#pragma once
// VTK XML output for ParaView/VisIt (no GL here). SI units; 2D data as one cell layer, z = 0.
//   write_vti: ImageData, one cell per lattice cell (WholeExtent 0..nx x 0..ny x 0..1,
//              Spacing dx, Origin 0). CellData: the scalar fields present in the view (speed,
//              pressure, vorticity, shear) and "velocity" as a 3-component vector (ux, uy, 0:
//              VTK's vectors have 3 components, so Glyph and Stream Tracer work on it).
//              Float32, appended raw binary (UInt64 headers): 4 B/cell per scalar, 12 B/cell
//              for the velocity; NaN (solid) kept as NaN. FieldData TimeValue = t (s).
//   write_vtp: PolyData, one vertex per disk at (x, y, 0). PointData: radius (m), id (index
//              within its kind), kind (0 fixed obstacle, 1 grain), velocity (m/s, 3 comp.),
//              angular_velocity (rad/s, CCW), hydraulic_force and contact_force (N/m per unit
//              depth, 3 comp.), speed (m/s), displacement (m), surface, prominent,
//              first_mover (onset rank 1, 2, ..., 0 = not a first mover). ASCII (small).
//              Render with the "Point Gaussian" representation scaled by radius.
//   write_pvd: a ParaView collection (.pvd) listing (time, file) pairs, so the files of one
//              output kind open as one time series with the right times.
//   VtkSeries: what a run uses: RUNDIR/vtk/fluid_NNNNN.vti + fluid.pvd and
//              RUNDIR/vtk/grains_NNNNN.vtp + grains.pvd, the .pvd rewritten after each frame
//              (an interrupted run still leaves a valid collection).
// All files: written to path + ".tmp", then renamed; std::runtime_error on I/O failure.
#include <string>
#include <utility>
#include <vector>

#include "sim/view.hpp"

namespace je::io {

void write_vti(const std::string& path, const FrameView& v);
void write_vtp(const std::string& path, const FrameView& v);

struct PvdEntry {
  double time_s = 0;
  std::string file;  // relative to the .pvd's folder
  template <class A>
  void checkpoint(A& a) {
    a(time_s, file);
  }
};
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

class VtkSeries {
 public:
  explicit VtkSeries(std::string dir);  // creates dir (std::runtime_error if it cannot)
  // Writes the fluid file when the view has fields and the disk file when it has disks.
  void write(const FrameView& v, int index);
  const std::string& dir() const { return dir_; }

  template <class A>
  void checkpoint(A& a) {  // restart: the .pvd collections go on with the entries written so far
    a(fluid_, grains_);
  }

 private:
  std::string dir_;
  std::vector<PvdEntry> fluid_, grains_;
};

}  // namespace je::io
