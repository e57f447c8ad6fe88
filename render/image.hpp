#pragma once
// Image: an 8-bit RGB raster, row 0 = top (the PNG and screen convention).
// 3 B/pixel: a 1024x768 frame is 2.4 MB, cheap to copy to an encoder thread.
#include <cstdint>
#include <utility>
#include <vector>

namespace je::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;  // w * h * 3, row-major from the top-left pixel

  Image() = default;
  Image(int w_, int h_) : w(w_), h(h_), rgb(static_cast<std::size_t>(w_) * h_ * 3, 0) {}
  Image(int w_, int h_, std::vector<std::uint8_t> rgb_) : w(w_), h(h_), rgb(std::move(rgb_)) {}
  Rgb at(int x, int y) const {
    const std::size_t k = (static_cast<std::size_t>(y) * w + x) * 3;
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }
  void set(int x, int y, Rgb c) {
    const std::size_t k = (static_cast<std::size_t>(y) * w + x) * 3;
    rgb[k] = c.r; rgb[k + 1] = c.g; rgb[k + 2] = c.b;
  }
};

}  // namespace je::render
