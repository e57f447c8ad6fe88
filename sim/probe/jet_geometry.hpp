#pragma once
// [SECTION] JetGeometry: where the nozzle is and which velocity the jet probes read.
// The nozzle is a segment of width b centred at x = axis_x in the top wall y = y_nozzle; the
// jet goes down (-y); h = y_nozzle - y is the distance from the nozzle (paper Fig. 2).
#include "sim/probe/cell_field.hpp"

namespace je::probe {

struct JetGeometry {
  double axis_x = 0;    // m
  double y_nozzle = 0;  // m (top wall)
  double b = 0;         // nozzle width (m)
};

// Which field the caller hands to the jet probes. Decided once per analysis, applied per
// sample (a sign, no branch in any solver loop).
enum class JetVelocity {
  Speed,    // |u| field: what the paper plots (Figs. 3-5, 7)
  MinusUy,  // uy field, read as -uy: the axial component, exact for the Bickley comparison
};

// Along-jet velocity at an SI point (bilinear, NaN in solids).
inline double jet_velocity_at(const CellField& f, JetVelocity c, double x, double y) {
  const double v = sample_bilinear(f, x, y);
  return c == JetVelocity::MinusUy ? -v : v;
}

}  // namespace je::probe
