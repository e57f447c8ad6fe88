#pragma once
// [SECTION] Plot plans (private to render/plot*.cpp): everything about a panel decided before
// drawing (axes, ticks, every text and its box, the legend's place). plot_layout.cpp plans,
// plot.cpp draws the plan; figure_text reports the boxes from the same plan, so what the
// tests check is what is drawn.
#include <imgui.h>

#include <string>
#include <vector>

#include "render/plot.hpp"

namespace je::render::detail {

constexpr float kMarker = 4.5f;  // marker half-size, px
constexpr float kGap = 8;        // between texts and the axes, px
inline const ImU32 kInk = IM_COL32(20, 20, 20, 255);
inline const ImU32 kGrid = IM_COL32(225, 225, 225, 255);

ImVec2 text_size(ImFont* f, const std::string& s);

struct Tick {
  double v;
  std::string label;
};

struct PlacedText {
  ImVec2 pos;          // top-left of the unrotated text
  std::string s;
  bool title_font = false, vertical = false;
  TextBox::Kind kind = TextBox::Title;
  PixelRect box;       // where it lands
};

// Everything about one panel that is decided before drawing: the axes, ticks, every text,
// the legend's place. draw_panel only draws it; figure_text reports its boxes.
struct PanelPlan {
  PanelGeometry g;
  std::vector<Tick> xt, yt;
  std::vector<PlacedText> texts;
  std::vector<const PlotSeries*> named;
  bool legend = false;
  ImVec2 legend_pos;
  float legend_w = 0, legend_h = 0, legend_row = 0;
  float left = 0, right = 0;  // margins used (stacked panels share the widest, so x axes align)
};

// The plans of every panel of `f` (stacked panels share the widest margins, so x axes align).
// Throws InputError for a figure without panels or of an impossible size.
std::vector<PanelPlan> plan_figure(const Figure& f);

}  // namespace je::render::detail
