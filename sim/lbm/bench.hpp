#pragma once
// [SECTION] Benchmark API (wired into `jeterosion bench` by the app). No test asserts timings.
#include <cstddef>

#include "sim/lbm/collision.hpp"

namespace je::lbm {

// STREAM-like triad a = b + s c on three arrays of `elements` doubles (default 2^25: 3 x 256 MiB
// >> cache), OpenMP static with `threads` threads, STREAM byte counting (24 B per element), best
// of 5.
// With regular stores the hardware also reads each written line first (write-allocate), so the
// bus carries 32 B per element while 24 B are counted.
double stream_triad_bandwidth_gbs(int threads, std::size_t elements = std::size_t(1) << 25);
// The same triad with streaming (non-temporal) stores: no write-allocate, so the 24 B per
// element counted are the bytes moved. Returns 0 where the build has no streaming-store
// instruction (no SSE2/AVX/AVX-512).
double stream_triad_nt_bandwidth_gbs(int threads, std::size_t elements = std::size_t(1) << 25);

// Million lattice updates per second of the fused kernel (NoForce) on a periodic n x n box
// with `threads` threads: warm-up, then repeated timed blocks for about `seconds`, best block.
double measure_mlups(Collision model, bool float_precision, int n, int threads, double seconds);

// One side-by-side measurement on a periodic nx x ny box: the plain reference kernel (see
// reference_step in bench.cpp) and the product kernels, unforced, timed in interleaved blocks
// (ref, BGK, TRT, MRT, [BGK, MRT with streaming stores], repeated) in the same process, best
// block of each. MLUPS.
struct KernelRates {
  double reference = 0;
  double model[3] = {0, 0, 0};     // Collision::Bgk, Trt, Mrt
  double streaming[3] = {0, 0, 0}; // the same with streaming stores (0: not built)
};
KernelRates measure_kernels(bool float_precision, int nx, int ny, int threads, double seconds);

}  // namespace je::lbm
