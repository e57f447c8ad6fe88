#pragma once
// GlProgram: compile + link a vertex/fragment shader pair, throwing with the driver's log.
// Internal to render/ (includes GL); the GL context must be current (Context::instance()).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

namespace je::render {

class GlProgram {
 public:
  GlProgram(const char* vertex_src, const char* fragment_src);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

}  // namespace je::render
