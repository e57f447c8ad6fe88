#pragma once
// Context: the process's one off-screen OpenGL context (OSMesa, core profile 3.3 -> Mesa
// llvmpipe GL 4.5 core) and its one Dear ImGui context (ImGui is process-global).
// No display, X server or GPU is needed (docs/rendering.md).
//
// Use: begin_frame(w, h, bg) -> GL drawing and ImGui draw-list calls -> end_frame().
// Coordinates everywhere in render/ are pixels with the origin at the top-left, y down
// (the ImGui and PNG convention); GL draw code flips y in its vertex shaders.
// The buffer is resized when (w, h) changes, so any frame size works with one context.
// Not thread-safe: frames are rendered from one thread at a time (GL context per thread,
// ImGui context global). Cost: one RGBA buffer (4 B/pixel) plus llvmpipe's own copy.
#include <memory>

#include "render/image.hpp"

struct ImFont;

namespace je::render {

class Context {
 public:
  static Context& instance();

  void begin_frame(int w, int h, Rgb background);
  Image end_frame();

  int width() const { return w_; }
  int height() const { return h_; }
  ImFont* font() const { return font_; }        // labels, ticks (DejaVu Sans 15 px)
  ImFont* title_font() const { return title_; } // titles (DejaVu Sans 20 px)

  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

 private:
  Context();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int w_ = 0, h_ = 0;
  bool in_frame_ = false;
  ImFont* font_ = nullptr;
  ImFont* title_ = nullptr;
};

}  // namespace je::render
