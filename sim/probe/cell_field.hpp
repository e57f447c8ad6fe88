#pragma once
// [SECTION] CellField: a read-only cell-centred SI field and its bilinear sampler.
// Layout is the product-wide FieldView convention (sim/view.hpp): cell (i, j) at data[j*nx+i],
// centre ((i + 0.5) dx, (j + 0.5) dx), y up, NaN in solid cells. A view never owns.
#include <cstddef>
#include <span>
#include <vector>

namespace je::probe {

struct CellField {
  std::span<const float> data;
  int nx = 0, ny = 0;
  double dx = 0;  // m
  float at(int i, int j) const { return data[std::size_t(j) * std::size_t(nx) + std::size_t(i)]; }
  bool empty() const { return data.empty(); }
};

// Throws je::InputError if the sizes are inconsistent (data.size() != nx*ny, nx or ny < 2,
// dx <= 0). `what` names the field in the message ("pressure").
void check_field(const CellField& f, const char* what);

// Bilinear interpolation between the 4 surrounding cell centres, at SI point (x, y).
// NaN (solid) corners are dropped and the remaining weights renormalised: next to a grain the
// value is a weighted mean of the fluid neighbours, never an extrapolation through the solid
// (so a no-slip value 0 at the wall is NOT imposed; keep >= 1 cell of clearance when that
// matters). Returns NaN when the point is outside [0, nx dx] x [0, ny dx] or when every corner
// with non-zero weight is solid. Within half a cell of the domain edge the edge cell's value
// is held constant (no extrapolation). Cost: 4 loads.
double sample_bilinear(const CellField& f, double x, double y);

}  // namespace je::probe
