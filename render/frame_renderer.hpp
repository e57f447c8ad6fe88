#pragma once
// FrameRenderer: one simulation frame (FrameView, SI) -> RGB image. Reads only sim/view.hpp.
// Layers, bottom to top: field (R32F texture + LUT shader; NaN = solid grey), fixed
// obstacles (filled grey disks), moving grains (outline; fill by the grain colour on a
// fixed scale, muted to greys in the signed-field frames), prominent-grain markers (red
// ring, paper Fig. 8), first-mover markers (yellow ring + cross + onset number; persistent
// because the flag lives in the view), nozzle segments (thick line on the wall), velocity
// arrows (length ~ speed, paper Fig. 6), title, time/inlet/effects label, the field's
// colour bar and the grain colour's own bar (end triangles when values fall outside the
// range), domain axes in metres plus an x/H axis in jet scenes, and a legend for every
// mark with the first movers listed in order (grain id, onset time).
// The "hot_spots" frame: the speed field in greys, every surface disk filled by the
// hydraulic force on it (its own bar), the other disks plain grey (paper Fig. 9 on the bed).
// Size: the image is cropped to its content (tight margins), at most w x h, even sizes (for
// video encoders), the same for every frame of a run (the layout depends only on the
// domain, the style and which kinds of marks the scene has).
// Cost at 1024x768, 512x256 field, 2000 disks: ~10-15 ms on llvmpipe (2 threads).
#include <memory>
#include <string>
#include <vector>

#include "render/colour_range.hpp"
#include "render/image.hpp"
#include "render/pixel_rect.hpp"
#include "sim/view.hpp"

namespace je::render {

struct FrameStyle {
  std::string field = "speed";  // a je::kFieldNames entry, or "hot_spots"
  float lo = 0, hi = 0;         // colour range; lo >= hi: chosen from this frame (fix_range)
  bool arrows = false;          // needs ux and uy in the view; silently skipped otherwise
  int arrow_spacing_px = 24;
  float arrow_ref_mps = 0;      // speed drawn as one spacing long; 0: hi (speed) or frame max
  // Quiver figure (paper Fig. 6): no colour field; arrows coloured by speed (viridis over
  // [lo, hi]) on a plain background, the bar labelled as the arrows' scale. Needs arrows.
  bool quiver = false;
  bool draw_grains = true;      // grains and their markers (obstacles are always drawn)
  // Grain fill: "displacement" (since settling) | "speed" | "hydraulic_force" | "none".
  std::string grain_colour = "displacement";
  float grain_lo = 0, grain_hi = 0;  // grain colour scale; lo >= hi: grain_scale(view, mode)
  std::string theme = "dark";   // dark (screen) | light (print: white paper, dark ink)
  bool axes = true;             // x, y ticks in metres (+ x/H in jet scenes)
  bool legend = true;
};

// The grain colour's fixed scale, from quantities that do not change during a run:
//   displacement: [0, D_mean] (moved one mean diameter: clearly eroded; onset is 0.1 D)
//   speed: [0, 0.1 U_ref] (U_ref: the run's peak inlet velocity, view.reference_velocity);
//          dry scenes: [0, sqrt(g D_mean)], the speed of a fall through one diameter
//   hydraulic_force: [0, 0.1 rho U_ref^2 D_mean] (N/m): a tenth of the dynamic pressure on
//          one diameter. For the paper's Table 1 grain under a 0.6 m/s jet that is 0.09 N/m,
//          about the submerged weight (rho_s - rho_f) g pi D^2 / 4 = 0.096 N/m, the force that
//          lifts a grain; the largest surface-grain force of the erosion_onset scene was 0.093 N/m.
// Falls back to [0, this frame's largest value] when the view lacks the scales (an old
// snapshot). Cost: one pass over the disks.
ColourRange grain_scale(const FrameView& v, const std::string& mode);
// The value a disk is coloured by in `mode` (m, m/s or N/m).
float grain_value(const DiskDraw& d, const std::string& mode);
// Unit of the grain colour ("m", "m/s", "N/m"; "" for none).
std::string grain_unit(const std::string& mode);

struct Theme {
  Rgb background, ink, frame, empty_field;
};
const Theme& theme_for(const std::string& name);  // throws je::InputError for an unknown name

// Where things land in the image (pixels, top-left origin, y down).
struct LegendItem {
  std::string text;
  PixelRect sample;  // the drawn mark sample
  PixelRect box;     // sample + text
};
struct FrameLayout {
  int width = 0, height = 0;  // the image size (cropped to the content)
  PixelRect field;       // the domain [0, lx] x [0, ly], letterboxed
  PixelRect title;       // title text band
  PixelRect label;       // time / inlet / effects text band
  PixelRect colour_bar;  // the field bar itself (tick labels to its right)
  PixelRect grain_bar;   // the grain colour bar (w = 0 when there is none)
  PixelRect x_axis;      // tick labels of x (m)
  PixelRect xh_axis;     // tick labels of x/H (h = 0 when not a jet scene)
  PixelRect legend;      // legend band (all rows)
  std::vector<LegendItem> legend_items;  // in drawing order; the first-mover list is last
  double px_per_m = 1;
  float to_px_x(double x) const { return field.x + static_cast<float>(x * px_per_m); }
  float to_px_y(double y) const { return field.y + field.h - static_cast<float>(y * px_per_m); }
};

class FieldLayer;
class DiskLayer;

class FrameRenderer {
 public:
  FrameRenderer(int w, int h);  // the largest image; frames are cropped to their content
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // Throws je::InputError for an unknown field, grain colour or theme name, or an invalid
  // domain (lx, ly <= 0).
  Image render(const FrameView& v, const FrameStyle& s);
  FrameLayout layout(const FrameView& v, const FrameStyle& s) const;
  int width() const { return w_; }
  int height() const { return h_; }

  // Fixed colours, exposed so tests and callers can find things in the image.
  static constexpr Rgb kBackground{28, 30, 36};      // dark theme
  static constexpr Rgb kPaper{255, 255, 255};        // light theme
  static constexpr Rgb kSolid{110, 110, 110};       // NaN (solid) cells
  static constexpr Rgb kObstacleFill{140, 140, 140};
  static constexpr Rgb kObstacleLine{70, 70, 70};
  static constexpr Rgb kGrainLine{20, 20, 20};
  static constexpr Rgb kGrainPlain{200, 200, 200};   // grain_colour = none; non-surface in hot_spots
  static constexpr Rgb kProminent{235, 30, 30};
  static constexpr Rgb kFirstMover{255, 215, 0};
  static constexpr Rgb kNozzle{0, 200, 255};
  static constexpr Rgb kSwatch{120, 120, 120};       // behind legend samples (both themes)
  // Marker geometry relative to the grain's radius in pixels.
  static constexpr float kProminentGap = 3, kProminentWidth = 2;
  static constexpr float kFirstMoverGap = 7, kFirstMoverWidth = 2;
  static constexpr float kClipArrow = 10;  // height of a colour bar's end triangle (px)

 private:
  int w_, h_;
  std::unique_ptr<FieldLayer> field_;
  std::unique_ptr<DiskLayer> disks_;
};

// The field a frame kind shows ("hot_spots": speed). Throws je::InputError naming the valid
// names (je::kFieldNames and hot_spots) for an unknown one.
const FieldView& select_field(const FrameView& v, const std::string& name);

}  // namespace je::render
