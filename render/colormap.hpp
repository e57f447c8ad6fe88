#pragma once
// Colour maps as 256-entry sRGB look-up tables, computed once from published anchors.
//   viridis  (van der Walt & Smith 2015, matplotlib): perceptually uniform, sequential;
//            for speed. Built by linear interpolation between its 9 published class
//            colours (max deviation from the full table ~3/255).
//   coolwarm (Moreland 2009, "Diverging Color Maps for Scientific Visualization"):
//            diverging, white-ish at the centre; for pressure, vorticity, ux, uy.
//            Built with Moreland's Msh interpolation between (59,76,192) and (180,4,38).
// Cost: computed on first use (microseconds), 768 B each.
#include <array>
#include <string_view>

#include "render/image.hpp"

namespace je::render {

struct Colormap {
  std::array<Rgb, 256> lut;
  // t in [0, 1] (clamped; NaN -> 0) -> nearest LUT entry, the same rule as the shader.
  Rgb at(double t) const { return lut[index(t)]; }
  static int index(double t) {
    if (!(t > 0)) return 0;
    if (t >= 1) return 255;
    return static_cast<int>(t * 255.0 + 0.5);
  }
};

const Colormap& viridis();
const Colormap& coolwarm();
// greys: dark (40) to light (230) grey; the muted grain colour in diverging-field frames and
// the background speed of the hot-spots frame (colour is kept for what the frame is about).
const Colormap& greys();
// grain_map: cream -> orange -> dark red; the grain fill (displacement, speed or hydraulic
// force) on sequential fields, chosen apart from viridis so grain and fluid never share colours.
const Colormap& grain_map();

// Map for a field name: "speed", "shear" -> viridis; signed fields (pressure, vorticity, ux,
// uy) -> coolwarm, centred on 0 by the range chosen in fix_range.
const Colormap& colormap_for(std::string_view field);
bool is_diverging(std::string_view field);

}  // namespace je::render
