#pragma once
// [SECTION] Benchmark API (wired into `jeterosion bench` by the app). No test asserts timings.
#include "sim/lbm/collision.hpp"

namespace je::lbm {

// STREAM-like triad a = b + s c on three arrays of 2^25 doubles (3 x 256 MiB >> cache),
// OpenMP static with `threads` threads, STREAM byte counting (24 B per element), best of 5.
double stream_triad_bandwidth_gbs(int threads);

// Million lattice updates per second of the fused kernel (NoForce) on a periodic n x n box
// with `threads` threads: warm-up, then repeated timed blocks for about `seconds`, best block.
double measure_mlups(Collision model, bool float_precision, int n, int threads, double seconds);

}  // namespace je::lbm
