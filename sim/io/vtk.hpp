#pragma once
// VTK XML output for ParaView/VisIt (no GL here). SI units; 2D data as one cell layer.
//   write_vti: ImageData, one cell per lattice cell (WholeExtent 0..nx x 0..ny x 0..1,
//              Spacing dx, Origin 0), CellData = the fields present in the view, Float32,
//              appended raw binary (UInt64 headers): 4 B/cell/field, NaN (solid) kept as NaN.
//   write_vtp: PolyData, one vertex per disk at (x, y, 0) with PointData radius (m),
//              speed (m/s), displacement (m), kind (0 obstacle, 1 grain), prominent,
//              first_mover; ASCII (small). Render in ParaView with the "Point Gaussian"
//              representation scaled by radius.
// Both write path + ".tmp" then rename; throw std::runtime_error on I/O failure.
#include <string>

#include "sim/view.hpp"

namespace je::io {

void write_vti(const std::string& path, const FrameView& v);
void write_vtp(const std::string& path, const FrameView& v);

}  // namespace je::io
