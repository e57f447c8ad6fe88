#pragma once
// [SECTION] `jeterosion bench --only coupled`: the grain fill and the bulk kernel of the
// paper-scale bed, side by side (app/bench_fill.cpp, docs/benchmarks.md).
#include <cstddef>

namespace je::app {

// Milliseconds per call, best block, on the paper bed geometry (1144 x 661 double lattice, the
// 2,494 grains of assets/beds/bed_paper.bed, hydraulic radius factor 0.8, MRT), interleaved in
// one process: the bulk kernel alone, the plain grain fill alone, the plain fill then the
// kernel, and the fused sweep (fill + kernel, coupling/wall_fill.hpp). No solid-map update runs
// between calls, so no re-fractioning is pending (the scene run's lbm.stream_collide includes it).
struct FillSplit {
  double kernel_ms = 0, fill_ms = 0, plain_ms = 0, fused_ms = 0;
  std::size_t links = 0, grains = 0;
  int nx = 0, ny = 0;
};
FillSplit measure_fill_split(double seconds);

}  // namespace je::app
