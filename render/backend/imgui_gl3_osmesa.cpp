// Dear ImGui's OpenGL3 backend compiled against OSMesa's GL entry points (no loader).
// Debian's prebuilt backend dlopens glvnd libGL and cannot reach an OSMesa context
// (docs/rendering.md). Source comes from libimgui-dev; nothing is copied here.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM 1
#include "imgui_impl_opengl3.cpp"
