#include "render/context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace je::render {

struct Context::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> rgba;
};

namespace {
// DejaVu Sans when installed (fonts-dejavu-core); ImGui's built-in ProggyClean otherwise
// (crisp only at 13 px, so the title then uses it unscaled).
constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}  // namespace

Context& Context::instance() {
  static Context c;
  return c;
}

Context::Context() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                         OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx)
    throw std::runtime_error("render: OSMesaCreateContextAttribs failed (core profile 3.3); "
                             "is libosmesa6 (Mesa llvmpipe) installed?");
  w_ = h_ = 64;
  impl_->rgba.assign(static_cast<std::size_t>(w_) * h_ * 4, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw std::runtime_error("render: OSMesaMakeCurrent failed");

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(w_), static_cast<float>(h_));
  io.DeltaTime = 1.0f / 30.0f;
  if (std::filesystem::exists(kFontPath)) {
    font_ = io.Fonts->AddFontFromFileTTF(kFontPath, 15.0f);
    title_ = io.Fonts->AddFontFromFileTTF(kFontPath, 20.0f);
  }
  if (!font_ || !title_) {
    io.Fonts->Clear();
    font_ = title_ = io.Fonts->AddFontDefault();
  }
  io.Fonts->Build();  // glyph metrics now: layouts measure text before the first frame
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    throw std::runtime_error("render: ImGui OpenGL3 backend failed to initialise");
}

Context::~Context() {
  // Process exit: release GL objects while the context still exists.
  if (impl_ && impl_->ctx) {
    OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, w_, h_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext();
    OSMesaDestroyContext(impl_->ctx);
  }
}

void Context::begin_frame(int w, int h, Rgb bg) {
  if (in_frame_) {  // a previous frame was abandoned by an exception: close it cleanly
    ImGui::EndFrame();
    in_frame_ = false;
  }
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw std::invalid_argument("render::Context: frame size out of range");
  if (w != w_ || h != h_) {
    w_ = w; h_ = h;
    impl_->rgba.assign(static_cast<std::size_t>(w) * h * 4, 0);
  }
  // Re-bound every frame: cheap, and it lets a later frame come from another thread.
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw std::runtime_error("render: OSMesaMakeCurrent failed");
  glViewport(0, 0, w_, h_);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(w_), static_cast<float>(h_));
  io.DeltaTime = 1.0f / 30.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  in_frame_ = true;
}

Image Context::end_frame() {
  if (!in_frame_) throw std::logic_error("render::Context: end_frame without begin_frame");
  in_frame_ = false;
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glFinish();
  // OSMesa's buffer has row 0 at the bottom (OSMESA_Y_UP = 1): flip while dropping alpha.
  Image img(w_, h_);
  const unsigned char* src = impl_->rgba.data();
  for (int y = 0; y < h_; ++y) {
    const unsigned char* s = src + static_cast<std::size_t>(h_ - 1 - y) * w_ * 4;
    std::uint8_t* d = img.rgb.data() + static_cast<std::size_t>(y) * w_ * 3;
    for (int x = 0; x < w_; ++x) {
      d[3 * x] = s[4 * x];
      d[3 * x + 1] = s[4 * x + 1];
      d[3 * x + 2] = s[4 * x + 2];
    }
  }
  return img;
}

}  // namespace je::render
