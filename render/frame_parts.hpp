#pragma once
// [SECTION] Frame pieces (private to render/frame_*.cpp): text helpers, the marks a view
// carries, the first movers in onset order, the colour bar with its clipping triangles.
#include <imgui.h>

#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/colour_range.hpp"
#include "render/frame_renderer.hpp"
#include "render/pixel_rect.hpp"

namespace je::render::detail {

inline ImU32 col(Rgb c, int a = 255) { return IM_COL32(c.r, c.g, c.b, a); }

inline void set4(float* d, Rgb c, float a = 1) {
  d[0] = c.r / 255.0f; d[1] = c.g / 255.0f; d[2] = c.b / 255.0f; d[3] = a;
}

// Text in a given font at its native size (crisp; no scaling of the atlas).
inline void text(ImDrawList* dl, ImFont* f, ImVec2 p, ImU32 c, const char* s) {
  dl->AddText(f, f->FontSize, p, c, s);
}

inline ImVec2 text_size(ImFont* f, const char* s) {
  return f->CalcTextSizeA(f->FontSize, 1e9f, 0.0f, s);
}

// Vertical text reading bottom to top, centred at c (laid out horizontally where it is surely
// on screen, then its vertices rotated by -90 degrees).
void text_vertical(ImDrawList* dl, ImFont* f, ImVec2 c, ImU32 colour, const char* s, float screen_w);

struct Marks {
  bool grains = false, prominent = false, movers = false, nozzles = false, any_surface = false;
};
Marks marks_of(const FrameView& v);
// The first movers in onset order (rank; unknown ranks last, by id).
std::vector<const DiskDraw*> first_movers(const FrameView& v);
std::string mover_label(const DiskDraw& d);  // "1: grain 258, 0.123 s"
// Finite min and max of a field (for the colour bar's clipping triangles); false if none.
bool field_extent(const FieldView& f, float* lo, float* hi);
// A vertical colour bar with ticks, a two-line title above it and a triangle at each end
// whose values fall outside [lo, hi] in this frame (the colour of that end: "clipped").
void colour_bar(ImDrawList* dl, ImFont* font, const PixelRect& b, const Colormap& map, ColourRange r,
                bool clip_lo, bool clip_hi, const std::string& title1, const std::string& title2, ImU32 ink);

}  // namespace je::render::detail
