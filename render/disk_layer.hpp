#pragma once
// DiskLayer: anti-aliased filled disks and rings as instanced quads with a signed-distance
// fragment shader, one draw call for all disks. 2000 disks cost ~2 ms on llvmpipe versus
// 10-17 ms for line loops and ~50 ms for ImGui circles (docs/rendering.md).
// Instances are drawn in order (later on top); premultiplied-alpha blending.
#include <memory>
#include <span>

namespace je::render {

class GlProgram;

struct DiskInstance {
  float cx = 0, cy = 0;      // centre, pixels (top-left origin, y down)
  float radius = 0;          // outer radius, pixels
  float ring = 1;            // outline width, pixels (inside the radius)
  float fill[4] = {0, 0, 0, 0};  // straight RGBA 0..1 (alpha 0: ring only)
  float line[4] = {0, 0, 0, 1};
};

class DiskLayer {
 public:
  DiskLayer();
  ~DiskLayer();
  DiskLayer(const DiskLayer&) = delete;
  DiskLayer& operator=(const DiskLayer&) = delete;
  void draw(std::span<const DiskInstance> disks, int fb_w, int fb_h);

 private:
  std::unique_ptr<GlProgram> prog_;
  unsigned vao_ = 0, quad_vbo_ = 0, inst_vbo_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace je::render
