#pragma once
// ColourRange: the value range a colour map spans. Fixed once from the first frames of a
// run so a movie does not flicker (colours mean the same value in every frame).
//   speed: [0, max]            (sequential map, 0 = still water)
//   signed fields: [-a, a] with a = 99th percentile of |v| (diverging map centred on 0;
//   the percentile ignores the few extreme cells next to the nozzle lips and grain edges)
// Cost: one pass + nth_element over at most 262144 samples (strided), ~2 ms.
#include <string_view>

#include "sim/view.hpp"

namespace je::render {

struct ColourRange {
  float lo = 0, hi = 0;
  bool valid() const { return hi > lo; }
};

ColourRange fix_range(const FieldView& f, std::string_view field_kind, double quantile = 0.99);
// Union of two ranges (an invalid range is ignored): widen over the first frames.
ColourRange merge(ColourRange a, ColourRange b);

}  // namespace je::render
