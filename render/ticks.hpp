#pragma once
// Axis ticks shared by plots, the colour bar and the frame axes: "nice" steps
// 1, 2, 5 x 10^k (Heckbert 1990, Graphics Gems "Nice numbers for graph labels").
#include <string>
#include <vector>

namespace je::render {

// Ticks inside [lo, hi] (inclusive with a small tolerance), about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// Decades 10^k inside [lo, hi] (lo, hi > 0); falls back to nice_ticks in log10 space
// mapped back when the range spans less than one decade.
std::vector<double> log_ticks(double lo, double hi);
// Short label: "%.4g" with -0 printed as 0 and exponent trimmed ("1e-03" -> "1e-3").
std::string format_tick(double v);
// Labels for one axis's ticks in one format with the decimals the steps need and no more
// (0, 0.25, 0.5 -> "0", "0.25", "0.50"; 0.6, 0.62 -> "0.60", "0.62"): the fewest decimals at
// which every tick prints exactly. Scientific with a common exponent when the largest |tick|
// is >= 1e5 or < 1e-3 ("1.5e-4"). Adjacent labels always differ.
std::vector<std::string> format_ticks(const std::vector<double>& ticks);

}  // namespace je::render
