#pragma once
// [SECTION] derived fields for the surface probes: |grad p| and the shear stress from the
// velocity gradient. Computed once per analysed frame (not per step), O(nx ny), one pass,
// 4 B per cell of output. Serial and order-fixed, so bit-identical for identical input.
//
// Differences: central (2nd order) where both neighbours are fluid; one-sided (1st order)
// where one neighbour is solid (NaN) or outside the domain, so the cells touching a grain
// still get a value; NaN where the cell itself is solid or both neighbours are missing.
#include <vector>

#include "sim/probe/cell_field.hpp"

namespace je::probe {

// |grad p| in Pa/m from a cell-centred pressure field (Pa).
std::vector<float> gradient_magnitude(const CellField& p);

// Shear stress tau_xy = mu (d ux/dy + d uy/dx) in Pa, returned as |tau_xy|. For a horizontal
// granular surface this is the wall-parallel shear the paper plots in Fig. 8 (its "shear
// stress ... derived from macroscopic magnitudes of fluid velocity"). mu = rho_f * nu (Pa s).
// Use it when the solver does not export its deviatoric stress; when it does, pass that
// field to the samplers directly (it includes no differencing error).
std::vector<float> shear_stress_from_velocity(const CellField& ux, const CellField& uy,
                                              double mu);

}  // namespace je::probe
