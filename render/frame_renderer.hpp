#pragma once
// FrameRenderer: one simulation frame (FrameView, SI) -> RGB image. Reads only sim/view.hpp.
// Layers, bottom to top: field (R32F texture + LUT shader; NaN = solid grey), fixed
// obstacles (filled grey disks), moving grains (outline, fill shaded by speed),
// prominent-grain markers (red ring, paper Fig. 8), first-mover markers (yellow ring +
// cross; persistent because the flag lives in the view), nozzle segments (thick line on
// the top wall), velocity arrows (length ~ speed, paper Fig. 6), title, time/inlet/effects
// label, colour bar with ticks and unit, domain axes in metres. Aspect ratio preserved.
// Cost at 1024x768, 512x256 field, 2000 disks: ~10-15 ms on llvmpipe (2 threads).
#include <memory>
#include <string>

#include "render/colour_range.hpp"
#include "render/image.hpp"
#include "render/pixel_rect.hpp"
#include "sim/view.hpp"

namespace je::render {

struct FrameStyle {
  std::string field = "speed";  // speed | pressure | vorticity | ux | uy
  float lo = 0, hi = 0;         // colour range; lo >= hi: chosen from this frame (fix_range)
  bool arrows = false;          // needs ux and uy in the view; silently skipped otherwise
  int arrow_spacing_px = 24;
  float arrow_ref_mps = 0;      // speed drawn as one spacing long; 0: hi (speed) or frame max
  bool draw_grains = true;      // grains and their markers (obstacles are always drawn)
  float grain_speed_ref_mps = 0;  // grain fill saturates here; 0: fastest grain of the frame
  bool axes = true;             // x, y ticks in metres
};

// Where things land in the image (pixels, top-left origin, y down).
struct FrameLayout {
  PixelRect field;       // the domain [0, lx] x [0, ly], letterboxed
  PixelRect title;       // title text band
  PixelRect label;       // time / inlet / effects text band
  PixelRect colour_bar;  // the bar itself (tick labels to its right)
  double px_per_m = 1;
  float to_px_x(double x) const { return field.x + static_cast<float>(x * px_per_m); }
  float to_px_y(double y) const { return field.y + field.h - static_cast<float>(y * px_per_m); }
};

class FieldLayer;
class DiskLayer;

class FrameRenderer {
 public:
  FrameRenderer(int w, int h);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // Throws je::InputError for an unknown field name or an invalid domain (lx, ly <= 0).
  Image render(const FrameView& v, const FrameStyle& s);
  FrameLayout layout(const FrameView& v, const FrameStyle& s) const;
  int width() const { return w_; }
  int height() const { return h_; }

  // Fixed colours, exposed so tests and callers can find things in the image.
  static constexpr Rgb kBackground{28, 30, 36};
  static constexpr Rgb kSolid{110, 110, 110};       // NaN (solid) cells
  static constexpr Rgb kObstacleFill{140, 140, 140};
  static constexpr Rgb kObstacleLine{70, 70, 70};
  static constexpr Rgb kGrainLine{20, 20, 20};
  static constexpr Rgb kGrainRest{225, 215, 195};   // grain fill at rest ...
  static constexpr Rgb kGrainFast{215, 60, 20};     // ... and at the reference speed
  static constexpr Rgb kProminent{235, 30, 30};
  static constexpr Rgb kFirstMover{255, 215, 0};
  static constexpr Rgb kNozzle{0, 200, 255};
  // Marker geometry relative to the grain's radius in pixels.
  static constexpr float kProminentGap = 3, kProminentWidth = 2;
  static constexpr float kFirstMoverGap = 7, kFirstMoverWidth = 2;

 private:
  int w_, h_;
  std::unique_ptr<FieldLayer> field_;
  std::unique_ptr<DiskLayer> disks_;
};

const FieldView& select_field(const FrameView& v, const std::string& name);

}  // namespace je::render
