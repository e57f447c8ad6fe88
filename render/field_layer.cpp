#include "render/field_layer.hpp"

#include <cmath>

#include "render/gl_program.hpp"

namespace je::render {

namespace {
constexpr float kSolidSentinel = 3.0e38f;

const char* kVs = R"(#version 330 core
layout(location = 0) in vec2 pos_px;
layout(location = 1) in vec2 uv_in;
uniform vec2 fb;
out vec2 uv;
void main() {
  uv = uv_in;
  gl_Position = vec4(2.0 * pos_px.x / fb.x - 1.0, 1.0 - 2.0 * pos_px.y / fb.y, 0.0, 1.0);
})";

const char* kFs = R"(#version 330 core
in vec2 uv;
uniform sampler2D field;
uniform sampler2D lut;
uniform float lo;
uniform float inv_range;
uniform vec3 solid;
out vec4 colour;
void main() {
  float v = texture(field, uv).r;
  if (v > 1.0e37) { colour = vec4(solid, 1.0); return; }
  float t = clamp((v - lo) * inv_range, 0.0, 1.0);
  int k = int(t * 255.0 + 0.5);
  colour = vec4(texelFetch(lut, ivec2(k, 0), 0).rgb, 1.0);
})";
}  // namespace

FieldLayer::FieldLayer() : prog_(std::make_unique<GlProgram>(kVs, kFs)) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, 16 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                        reinterpret_cast<void*>(2 * sizeof(float)));
  glBindVertexArray(0);
  GLuint t[2];
  glGenTextures(2, t);
  field_tex_ = t[0];
  lut_tex_ = t[1];
  for (GLuint id : t) {
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

FieldLayer::~FieldLayer() {
  GLuint t[2] = {field_tex_, lut_tex_};
  glDeleteTextures(2, t);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void FieldLayer::draw(const FieldView& f, const Colormap& map, float lo, float hi,
                      PixelRect r, int fb_w, int fb_h, Rgb solid) {
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny;
  if (f.nx <= 0 || f.ny <= 0 || f.data.size() < n) return;
  scratch_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const float v = f.data[k];
    scratch_[k] = std::isfinite(v) ? v : kSolidSentinel;
  }
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, field_tex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  if (f.nx != tex_nx_ || f.ny != tex_ny_) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, f.nx, f.ny, 0, GL_RED, GL_FLOAT, scratch_.data());
    tex_nx_ = f.nx;
    tex_ny_ = f.ny;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, f.nx, f.ny, GL_RED, GL_FLOAT, scratch_.data());
  }
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, lut_tex_);
  if (lut_map_ != &map) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, map.lut.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    lut_map_ = &map;
  }
  // Quad in pixels: uv (0,0) is the domain's bottom-left = the rectangle's lower-left.
  const float q[16] = {r.x,       r.y + r.h, 0, 0,  r.x + r.w, r.y + r.h, 1, 0,
                       r.x,       r.y,       0, 1,  r.x + r.w, r.y,       1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof q, q);
  glUseProgram(prog_->id());
  glUniform2f(prog_->uniform("fb"), static_cast<float>(fb_w), static_cast<float>(fb_h));
  glUniform1i(prog_->uniform("field"), 0);
  glUniform1i(prog_->uniform("lut"), 1);
  glUniform1f(prog_->uniform("lo"), lo);
  glUniform1f(prog_->uniform("inv_range"), hi > lo ? 1.0f / (hi - lo) : 0.0f);
  glUniform3f(prog_->uniform("solid"), solid.r / 255.0f, solid.g / 255.0f, solid.b / 255.0f);
  glDisable(GL_BLEND);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glUseProgram(0);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace je::render
