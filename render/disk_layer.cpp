#include "render/disk_layer.hpp"

#include <cstddef>

#include "render/gl_program.hpp"

namespace je::render {

namespace {
const char* kVs = R"(#version 330 core
layout(location = 0) in vec2 corner;     // (-1,-1) .. (1,1)
layout(location = 1) in vec4 geom;       // cx, cy, radius, ring (pixels)
layout(location = 2) in vec4 fill_in;
layout(location = 3) in vec4 line_in;
uniform vec2 fb;
out vec2 local;
flat out vec2 rad_ring;
flat out vec4 fill;
flat out vec4 line;
void main() {
  float half_size = geom.z + 1.0;        // one pixel of margin for the anti-aliased edge
  local = corner * half_size;
  vec2 p = geom.xy + local;
  rad_ring = geom.zw;
  fill = fill_in;
  line = line_in;
  gl_Position = vec4(2.0 * p.x / fb.x - 1.0, 1.0 - 2.0 * p.y / fb.y, 0.0, 1.0);
})";

// Coverage from the distance to the centre: outer edge at r, ring/fill boundary at r - w,
// each smoothed over one pixel. Output premultiplied alpha.
const char* kFs = R"(#version 330 core
in vec2 local;
flat in vec2 rad_ring;
flat in vec4 fill;
flat in vec4 line;
out vec4 colour;
void main() {
  float d = length(local);
  float outer = clamp(rad_ring.x - d + 0.5, 0.0, 1.0);
  float inner = clamp(rad_ring.x - rad_ring.y - d + 0.5, 0.0, 1.0);
  vec4 pl = vec4(line.rgb * line.a, line.a);
  vec4 pf = vec4(fill.rgb * fill.a, fill.a);
  vec4 c = mix(pl, pf, inner) * outer;
  if (c.a <= 0.0) discard;
  colour = c;
})";
}  // namespace

DiskLayer::DiskLayer() : prog_(std::make_unique<GlProgram>(kVs, kFs)) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &quad_vbo_);
  glGenBuffers(1, &inst_vbo_);
  glBindVertexArray(vao_);
  const float corners[8] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, inst_vbo_);
  const GLsizei stride = sizeof(DiskInstance);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(DiskInstance, cx)));
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(DiskInstance, fill)));
  glVertexAttribDivisor(2, 1);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(DiskInstance, line)));
  glVertexAttribDivisor(3, 1);
  glBindVertexArray(0);
}

DiskLayer::~DiskLayer() {
  glDeleteBuffers(1, &quad_vbo_);
  glDeleteBuffers(1, &inst_vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void DiskLayer::draw(std::span<const DiskInstance> disks, int fb_w, int fb_h) {
  if (disks.empty()) return;
  glBindBuffer(GL_ARRAY_BUFFER, inst_vbo_);
  const std::size_t bytes = disks.size() * sizeof(DiskInstance);
  if (disks.size() > capacity_) {
    glBufferData(GL_ARRAY_BUFFER, bytes, disks.data(), GL_STREAM_DRAW);
    capacity_ = disks.size();
  } else {
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, disks.data());
  }
  glUseProgram(prog_->id());
  glUniform2f(prog_->uniform("fb"), static_cast<float>(fb_w), static_cast<float>(fb_h));
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glBindVertexArray(vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(disks.size()));
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_BLEND);
}

}  // namespace je::render
