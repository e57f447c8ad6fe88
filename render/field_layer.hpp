#pragma once
// FieldLayer: draws a cell-centred scalar field into a pixel rectangle.
// The field is uploaded each frame as an R32F texture (nx*ny*4 B; 512x256 -> 0.5 MB,
// ~1 ms) and coloured in the fragment shader through a 256-entry LUT texture, nearest
// cell and nearest LUT entry (so a pixel shows exactly the colour of its cell).
// NaN (solid cells) is replaced by a sentinel on upload and drawn in the solid colour:
// GLSL isnan() is not reliable under fast-math drivers.
#include <memory>
#include <vector>

#include "render/colormap.hpp"
#include "render/pixel_rect.hpp"
#include "sim/view.hpp"

namespace je::render {

class GlProgram;

class FieldLayer {
 public:
  FieldLayer();
  ~FieldLayer();
  FieldLayer(const FieldLayer&) = delete;
  FieldLayer& operator=(const FieldLayer&) = delete;

  void draw(const FieldView& f, const Colormap& map, float lo, float hi, PixelRect rect,
            int fb_w, int fb_h, Rgb solid);

 private:
  std::unique_ptr<GlProgram> prog_;
  unsigned vao_ = 0, vbo_ = 0, field_tex_ = 0, lut_tex_ = 0;
  int tex_nx_ = 0, tex_ny_ = 0;
  const Colormap* lut_map_ = nullptr;
  std::vector<float> scratch_;
};

}  // namespace je::render
