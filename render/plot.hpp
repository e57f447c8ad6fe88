#pragma once
// Figures: 2D line/marker/bar plots to PNG through the same OSMesa + ImGui context as the
// frames (ImGui draw lists: anti-aliased lines, text). One quantity per axis: a figure with
// several units uses several panels. Shapes needed for the paper's
// Figures 3-11: log-log centreline decay against analytic laws, profiles at several
// heights, normalised collapse, two stacked panels sharing the width (Fig. 8/9), scatter
// with error bars (Fig. 11; a second, outer bar per point for a resolution error, caption
// notes), and bars for the per-stage time breakdown.
// Cost: a few ms per figure (dominated by PNG encoding).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "render/image.hpp"
#include "render/pixel_rect.hpp"

namespace je::render {

struct PlotSeries {
  enum Style { Line, Dashed, Markers, LineMarkers, Bars };
  enum Marker { Square, Triangle, Circle, Cross, Diamond };
  std::string name;                 // legend entry; empty: not in the legend
  std::vector<double> x, y, yerr;   // yerr empty or one per point (+- half-length)
  Style style = Line;
  std::uint32_t rgb = 0x1f77b4;     // 0xRRGGBB
  Marker marker = Circle;
  // A second error bar per point (empty or one per point, +- half-length; NaN or 0: none),
  // drawn behind yerr, wider and lighter with wide caps: e.g. a resolution error around a
  // scatter over seeds. outer_dashed (empty or one per point): that point's outer bar dashed
  // (e.g. only an upper bound). hollow (empty or one per point): that point's marker open.
  // Last, so positional initialisers {name, x, y, yerr, style, rgb, marker} keep their meaning.
  std::vector<double> yerr_outer;
  std::vector<bool> outer_dashed, hollow;
};

struct Plot {
  static constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
  std::string title, xlabel, ylabel;  // labels carry units: "z/H (-)", "u (m/s)"
  std::vector<PlotSeries> series;
  double xmin = kAuto, xmax = kAuto, ymin = kAuto, ymax = kAuto;  // NaN = from the data
  bool logx = false, logy = false;
  std::vector<double> vlines;                       // reference lines x = const (e.g. +-H)
  std::vector<std::pair<double, double>> circles;   // marked points: red circles at (x, y)
  std::vector<std::string> categories;              // non-empty: x tick k is categories[k]
  std::vector<std::string> notes;  // caption lines under the x label (and a legend below it), wrapped
  bool legend = true;
  // Bars drawn horizontally: categories[k] labels row k (top to bottom), the bar's value runs
  // along x (long category names stay legible, as in the per-stage time breakdown).
  bool horizontal = false;
  // Grouped error bars: series with yerr are shifted sideways by (k - (n-1)/2) * dodge_px so
  // markers and bars at the same x do not hide each other (k: index among those series).
  float dodge_px = 0;
  bool dodge_markers = false;   // dodge every Markers series too (scatter of groups at equal values)
  bool dodge_vertical = false;  // dodge along y (groups sharing a y value, e.g. one grain size)
};

struct Figure {
  std::vector<Plot> panels;  // stacked vertically, shared width
  int w = 1000, h = 700;
};

// Resolved axes of one panel (pixels: top-left origin, y down), for callers and tests.
struct PanelGeometry {
  PixelRect area;                // the axes box
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range shown (data units, not log)
  bool logx = false, logy = false;
  float to_px_x(double x) const;
  float to_px_y(double y) const;
};

// Every piece of text the figure draws, where it lands (pixels, top-left origin): what the
// layout guarantees, and what tests check: no two boxes overlap and none but the legend's
// enters an axes box. Margins follow the text (tick label widths, wrapped titles), ticks are
// thinned until their labels fit, a legend too large for its axes goes below them.
struct TextBox {
  enum Kind { Title, XLabel, YLabel, XTick, YTick, Legend, Note };
  PixelRect box;
  std::string text;
  Kind kind = Title;
  int panel = 0;
};

// Throws je::InputError for an empty figure, mismatched series lengths or bad sizes.
std::vector<PanelGeometry> figure_layout(const Figure& f);
std::vector<TextBox> figure_text(const Figure& f);
Image render_figure(const Figure& f);
void save_figure(const Figure& f, const std::string& path);  // PNG, atomic

}  // namespace je::render
