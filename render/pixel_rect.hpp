#pragma once
// A pixel rectangle, origin top-left, y down (render/ convention).
namespace je::render {

struct PixelRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

}  // namespace je::render
