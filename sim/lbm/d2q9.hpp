#pragma once
// D2Q9 velocity set in the Lallemand & Luo (2000, PRE 61:6546) order, which the MRT matrix
// in collision_mrt is tied to. Lattice units: dx = dt = 1, c_s^2 = 1/3.
//   i   : 0     1     2     3      4      5     6      7       8
//   c_i : (0,0) (1,0) (0,1) (-1,0) (0,-1) (1,1) (-1,1) (-1,-1) (1,-1)
namespace je::lbm {

inline constexpr int kQ = 9;
inline constexpr int kCx[kQ] = {0, 1, 0, -1, 0, 1, -1, -1, 1};
inline constexpr int kCy[kQ] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
inline constexpr int kOpp[kQ] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
inline constexpr double kW[kQ] = {4.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9, 1.0 / 9,
                                  1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
inline constexpr double kCs2 = 1.0 / 3.0;

}  // namespace je::lbm
