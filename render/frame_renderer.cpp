#include "render/frame_renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/colormap.hpp"
#include "render/context.hpp"
#include "render/disk_layer.hpp"
#include "render/field_layer.hpp"
#include "render/frame_parts.hpp"
#include "render/gl_program.hpp"
#include "render/ticks.hpp"

namespace je::render {
namespace {

using namespace detail;

bool valid_grain_colour(const std::string& m) {
  return m == "displacement" || m == "speed" || m == "hydraulic_force" || m == "none";
}

bool hot_spots(const FrameStyle& s) { return s.field == kHotSpotsFrame; }

// What the grain fill shows in this frame ("none" when nothing).
std::string grain_mode(const FrameStyle& s) { return hot_spots(s) ? "hydraulic_force" : s.grain_colour; }

constexpr float kBarColumn = 104;  // width of one colour bar column (bar + tick labels), px
constexpr float kBarW = 16;

}  // namespace

FrameRenderer::FrameRenderer(int w, int h) : w_(w), h_(h) {
  if (w < 64 || h < 64 || w > 16384 || h > 16384)
    throw InputError("render", "output.size", "frame size must be between 64 and 16384 pixels");
  Context& ctx = Context::instance();
  ctx.begin_frame(w_, h_, kBackground);  // context current for GL object creation
  field_ = std::make_unique<FieldLayer>();
  disks_ = std::make_unique<DiskLayer>();
  ctx.end_frame();
}

FrameRenderer::~FrameRenderer() = default;

FrameLayout FrameRenderer::layout(const FrameView& v, const FrameStyle& s) const {
  if (!(v.lx > 0) || !(v.ly > 0))
    throw InputError("render", "domain", "frame has no domain size (lx, ly must be > 0)");
  if (!valid_grain_colour(s.grain_colour))
    throw InputError("render", "output.grain_colour",
                     "unknown grain colour '" + s.grain_colour + "' (expected displacement, speed, hydraulic_force or none)");
  theme_for(s.theme);  // throws InputError for an unknown theme, before anything is drawn
  Context& ctx = Context::instance();
  ImFont* font = ctx.font();
  const float fs = font->FontSize, row = fs + 7;
  const Marks m = marks_of(v);
  const std::string gmode = grain_mode(s);
  const bool grain_bar = gmode != "none" && ((s.draw_grains && m.grains) || (hot_spots(s) && !v.disks.empty()));
  const bool jet = s.axes && v.jet_height > 0;
  const float pad = 6;
  const float title_h = ctx.title_font()->FontSize + 10;
  const float left = s.axes ? 26 + 44 : pad;               // vertical "y (m)" + tick labels
  const float axis_h = s.axes ? fs + 10 : 0;               // x (m) ticks
  const float xh_h = jet ? fs + 10 : 0;                    // x/H ticks
  const float right = kBarColumn * (grain_bar ? 2 : 1) + pad;

  FrameLayout L;
  // legend rows: the marks the scene has (fixed over a run), flowed into rows, then one row
  // for the list of first movers when the scene has grains
  std::vector<std::string> items;
  if (s.legend) {
    if (m.prominent) items.push_back("prominent surface grain");
    if (s.draw_grains && m.grains) items.push_back("first mover (number: order of onset)");
    if (m.nozzles) items.push_back("nozzle (inlet)");
    if (s.arrows && !v.ux.empty() && !v.uy.empty())
      items.push_back(s.quiver ? "velocity arrows (length and colour ~ speed)" : "velocity arrows (length ~ speed)");
    if (s.draw_grains && m.grains && gmode == "none") items.push_back("grains (outline only)");
  }
  const float sample_w = 26;
  const float max_w = static_cast<float>(w_);
  std::vector<float> item_w;
  for (auto& t : items) item_w.push_back(sample_w + 6 + text_size(font, t.c_str()).x + 18);
  int rows = items.empty() ? 0 : 1;
  {
    float x = pad;
    for (float w : item_w) {
      if (x + w > max_w - pad && x > pad) { ++rows; x = pad; }
      x += w;
    }
  }
  const bool mover_row = s.legend && s.draw_grains && m.grains;
  const float legend_h = (rows + (mover_row ? 1 : 0)) * row;
  const float label_h = row;

  // the field: as wide as the width allows, then as tall as the height allows
  const float fixed_h = pad + title_h + axis_h + xh_h + label_h + legend_h + pad;
  const float bars_min_h = 2 * fs + kClipArrow * 2 + 80;  // titles, triangles, a readable bar
  double fw = std::max(16.0f, max_w - left - right);
  double fh = fw * v.ly / v.lx;
  const double max_fh = std::max(16.0, static_cast<double>(h_) - fixed_h);
  if (fh > max_fh) {
    fh = max_fh;
    fw = fh * v.lx / v.ly;
  }
  fw = std::max(1.0, std::round(fw));
  L.px_per_m = fw / v.lx;
  fh = std::max(1.0, std::round(v.ly * L.px_per_m));
  L.field = {left, pad + title_h, static_cast<float>(fw), static_cast<float>(fh)};
  L.title = {0, pad, static_cast<float>(left + fw + right), title_h};
  L.x_axis = {L.field.x, L.field.y + L.field.h + 1, L.field.w, axis_h};
  L.xh_axis = {L.field.x, L.x_axis.y + axis_h, L.field.w, xh_h};
  const float below = L.xh_axis.y + xh_h;
  L.label = {0, below, static_cast<float>(left + fw + right), label_h};
  L.legend = {0, below + label_h, static_cast<float>(left + fw + right), legend_h};
  // colour bars beside the field; they may run down beside the axis bands of a flat domain
  const float bar_top = L.field.y + 2 * fs + 3 + kClipArrow + 4;
  const float bar_bottom = std::max(L.field.y + L.field.h, L.field.y + bars_min_h) - kClipArrow - 4;
  const float bar_x = L.field.x + L.field.w + 14;
  L.colour_bar = {bar_x, std::round(bar_top), kBarW, std::round(bar_bottom - bar_top)};
  L.grain_bar = grain_bar ? PixelRect{bar_x + kBarColumn, L.colour_bar.y, kBarW, L.colour_bar.h} : PixelRect{0, 0, 0, 0};
  // legend item boxes
  {
    float x = pad, y = L.legend.y;
    for (std::size_t k = 0; k < items.size(); ++k) {
      if (x + item_w[k] > max_w - pad && x > pad) { x = pad; y += row; }
      LegendItem it;
      it.text = items[k];
      it.sample = {x, y + 2, sample_w, row - 4};
      it.box = {x, y, item_w[k] - 18, row};
      L.legend_items.push_back(it);
      x += item_w[k];
    }
    if (mover_row) {
      LegendItem it;
      it.text = "first movers";
      it.box = {pad, L.legend.y + L.legend.h - row, max_w - 2 * pad, row};
      it.sample = {0, 0, 0, 0};
      L.legend_items.push_back(it);
    }
  }
  float content_h = std::max(L.legend.y + L.legend.h, L.colour_bar.y + L.colour_bar.h + kClipArrow + 4) + pad;
  float content_w = left + static_cast<float>(fw) + right;
  // even sizes (video encoders need them), never above the renderer's size
  L.width = std::min(w_, (static_cast<int>(std::ceil(content_w)) + 1) / 2 * 2);
  L.height = std::min(h_, (static_cast<int>(std::ceil(content_h)) + 1) / 2 * 2);
  return L;
}

Image FrameRenderer::render(const FrameView& v, const FrameStyle& s) {
  const FieldView& f = select_field(v, s.field);
  const FrameLayout L = layout(v, s);
  const Theme& th = theme_for(s.theme);
  const bool hs = hot_spots(s);
  const Colormap& map = hs ? greys() : colormap_for(s.field);
  ColourRange range{s.lo, s.hi};
  if (!range.valid()) range = fix_range(f, hs ? "speed" : s.field);
  if (!range.valid()) range = is_diverging(s.field) ? ColourRange{-1, 1} : ColourRange{0, 1};
  const std::string gmode = grain_mode(s);
  ColourRange grange{s.grain_lo, s.grain_hi};
  if (hs || !grange.valid()) grange = grain_scale(v, gmode);
  if (hs && s.grain_hi > s.grain_lo) grange = {s.grain_lo, s.grain_hi};
  // muted: in signed-field frames the grains are drawn in greys, so an orange grain never
  // reads as high pressure or positive vorticity
  const bool muted = !hs && is_diverging(s.field);
  const Colormap& gmap = muted ? greys() : grain_map();
  auto gcolour = [&](float value) {
    const double t = (value - grange.lo) / (grange.hi - grange.lo);
    return muted ? gmap.at(1.0 - 0.75 * std::clamp(t, 0.0, 1.0)) : gmap.at(t);  // muted: light -> dark
  };

  Context& ctx = Context::instance();
  const int W = L.width, H = L.height;
  ctx.begin_frame(W, H, th.background);
  const PixelRect& fr = L.field;

  // ---- GL layers: field, then disks (scissored to the domain) ----
  glEnable(GL_SCISSOR_TEST);
  glScissor(static_cast<GLint>(fr.x), static_cast<GLint>(H - fr.y - fr.h), static_cast<GLsizei>(fr.w),
            static_cast<GLsizei>(fr.h));
  if (f.empty() || s.quiver) {
    const Rgb e = s.quiver ? Rgb{255, 255, 255} : th.empty_field;
    glClearColor(e.r / 255.0f, e.g / 255.0f, e.b / 255.0f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
  } else {
    field_->draw(f, map, range.lo, range.hi, fr, W, H, kSolid);
  }

  std::vector<DiskInstance> inst;
  inst.reserve(v.disks.size() + 8);
  float gmin = INFINITY, gmax = -INFINITY;  // grain colour values in this frame (clipping)
  for (const DiskDraw& d : v.disks) {
    DiskInstance k;
    k.cx = L.to_px_x(d.x);
    k.cy = L.to_px_y(d.y);
    k.radius = static_cast<float>(d.r * L.px_per_m);
    if (d.kind == DiskKind::Obstacle) {
      k.ring = std::clamp(k.radius * 0.15f, 1.0f, 2.0f);
      set4(k.fill, kObstacleFill);
      if (hs && d.surface) {
        const float val = grain_value(d, gmode);
        gmin = std::min(gmin, val);
        gmax = std::max(gmax, val);
        set4(k.fill, gcolour(val));
      }
      set4(k.line, kObstacleLine);
      inst.push_back(k);
      continue;
    }
    if (!s.draw_grains) continue;
    k.ring = std::clamp(k.radius * 0.2f, 1.0f, 1.5f);
    if (gmode == "none" || (hs && !d.surface)) {
      set4(k.fill, kGrainPlain);
    } else {
      const float val = grain_value(d, gmode);
      gmin = std::min(gmin, val);
      gmax = std::max(gmax, val);
      set4(k.fill, gcolour(val));
    }
    set4(k.line, kGrainLine);
    inst.push_back(k);
  }
  const std::vector<const DiskDraw*> movers = s.draw_grains ? first_movers(v) : std::vector<const DiskDraw*>{};
  if (s.draw_grains) {  // markers after all grains, so neighbours never hide them
    for (const DiskDraw& d : v.disks) {
      if (d.kind != DiskKind::Grain && !d.prominent) continue;
      const float cx = L.to_px_x(d.x), cy = L.to_px_y(d.y), r = static_cast<float>(d.r * L.px_per_m);
      if (d.prominent) {
        DiskInstance k{cx, cy, r + kProminentGap, kProminentWidth};
        set4(k.line, kProminent);
        inst.push_back(k);
      }
    }
    for (const DiskDraw* d : movers) {
      DiskInstance k{L.to_px_x(d->x), L.to_px_y(d->y), static_cast<float>(d->r * L.px_per_m) + kFirstMoverGap,
                     kFirstMoverWidth};
      set4(k.line, kFirstMover);
      inst.push_back(k);
    }
  }
  disks_->draw(inst, W, H);
  glDisable(GL_SCISSOR_TEST);

  // ---- ImGui overlay: vectors, nozzles, text, colour bars, axes, legend ----
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  ImFont* font = ctx.font();
  ImFont* tfont = ctx.title_font();
  const ImU32 ink = col(th.ink);
  dl->PushClipRect(ImVec2(fr.x, fr.y), ImVec2(fr.x + fr.w, fr.y + fr.h), false);
  const bool arrows = s.arrows && !v.ux.empty() && !v.uy.empty() && v.ux.nx == v.uy.nx && v.ux.ny == v.uy.ny;
  if (arrows) {
    const int nx = v.ux.nx, ny = v.ux.ny;
    const float sp = static_cast<float>(std::max(6, s.arrow_spacing_px));
    const double cell_x = v.lx / nx, cell_y = v.ly / ny;
    struct Arrow { float x, y, ux, uy, speed; };
    std::vector<Arrow> list;
    float umax = 0;
    for (float py = fr.y + sp / 2; py < fr.y + fr.h; py += sp)
      for (float px = fr.x + sp / 2; px < fr.x + fr.w; px += sp) {
        const double xm = (px - fr.x) / L.px_per_m, ym = (fr.y + fr.h - py) / L.px_per_m;
        const int i = std::clamp(static_cast<int>(xm / cell_x), 0, nx - 1);
        const int j = std::clamp(static_cast<int>(ym / cell_y), 0, ny - 1);
        const std::size_t k = static_cast<std::size_t>(j) * nx + i;
        if (k >= v.ux.data.size() || k >= v.uy.data.size()) continue;
        const float a = v.ux.data[k], b = v.uy.data[k];
        if (!std::isfinite(a) || !std::isfinite(b)) continue;
        const float sp_mps = std::sqrt(a * a + b * b);
        umax = std::max(umax, sp_mps);
        list.push_back({px, py, a, b, sp_mps});
      }
    float ref = s.arrow_ref_mps;
    if (!(ref > 0)) ref = (s.field == "speed" && s.hi > s.lo) ? s.hi : umax;
    if (ref > 0) {
      for (const Arrow& a : list) {
        const ImU32 ac = s.quiver ? col(viridis().at((a.speed - range.lo) / (range.hi - range.lo)))
                                  : IM_COL32(255, 255, 255, 220);
        const float len = std::min(1.5f * sp, 0.9f * sp * a.speed / ref);
        if (len < 2.0f) continue;
        const float dxn = a.ux / a.speed, dyn = -a.uy / a.speed;  // screen y is down
        const ImVec2 p0(a.x - 0.5f * len * dxn, a.y - 0.5f * len * dyn);
        const ImVec2 p1(a.x + 0.5f * len * dxn, a.y + 0.5f * len * dyn);
        const float hl = std::min(6.0f, 0.35f * len), hw = 0.5f * hl;
        const ImVec2 base(p1.x - hl * dxn, p1.y - hl * dyn);
        dl->AddLine(p0, base, ac, s.quiver ? 2.0f : 1.2f);
        dl->AddTriangleFilled(p1, ImVec2(base.x - hw * dyn, base.y + hw * dxn),
                              ImVec2(base.x + hw * dyn, base.y - hw * dxn), ac);
      }
    }
  }
  for (const DiskDraw* d : movers) {  // cross + onset number beside the ring
    const float cx = L.to_px_x(d->x), cy = L.to_px_y(d->y), r = static_cast<float>(d->r * L.px_per_m);
    const float a = std::max(3.0f, r * 0.7f);
    dl->AddLine(ImVec2(cx - a, cy - a), ImVec2(cx + a, cy + a), col(kFirstMover), 2.0f);
    dl->AddLine(ImVec2(cx - a, cy + a), ImVec2(cx + a, cy - a), col(kFirstMover), 2.0f);
    if (d->first_mover_rank > 0) {
      const std::string n = std::to_string(d->first_mover_rank);
      const ImVec2 p(cx + r + kFirstMoverGap, cy - r - kFirstMoverGap - font->FontSize + 2);
      for (auto [ox, oy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}})  // dark outline: legible on any field
        text(dl, font, ImVec2(p.x + ox, p.y + oy), IM_COL32(0, 0, 0, 255), n.c_str());
      text(dl, font, p, col(kFirstMover), n.c_str());
    }
  }
  dl->PopClipRect();
  for (const Segment& n : v.nozzles)
    dl->AddLine(ImVec2(L.to_px_x(n.x0), L.to_px_y(n.y0)), ImVec2(L.to_px_x(n.x1), L.to_px_y(n.y1)), col(kNozzle), 5.0f);
  dl->AddRect(ImVec2(fr.x - 1, fr.y - 1), ImVec2(fr.x + fr.w + 1, fr.y + fr.h + 1), col(th.frame));

  char buf[512];
  {
    std::string what = hs         ? std::string("hydraulic force on the surface grains, over the speed field")
                       : s.quiver ? std::string("velocity field (arrows: length and colour ~ speed)")
                                  : s.field + (f.unit.empty() ? std::string() : " (" + f.unit + ")");
    std::string t = (v.scene_name.empty() ? std::string("jeterosion") : v.scene_name) + "  -  " + what;
    text(dl, tfont, ImVec2(fr.x, L.title.y + std::round((L.title.h - tfont->FontSize) / 2)), ink, t.c_str());
  }
  std::snprintf(buf, sizeof buf, "t = %.4f s    U_in = %.3f m/s    effects: %s", v.time_s, v.inlet_velocity,
                v.effects.empty() ? "-" : v.effects.c_str());
  text(dl, font, ImVec2(fr.x, L.label.y + std::round((L.label.h - font->FontSize) / 2)), ink, buf);

  if (!f.empty()) {
    float dlo = 0, dhi = 0;
    const bool ext = field_extent(f, &dlo, &dhi);
    const std::string unit = f.unit.empty() ? "-" : f.unit;
    colour_bar(dl, font, L.colour_bar, map, range, ext && dlo < range.lo, ext && dhi > range.hi,
               hs ? "speed" : s.quiver ? "arrow speed" : s.field, "(" + unit + ")", ink);
  }
  if (L.grain_bar.w > 0) {
    Colormap bar = gmap;
    if (muted)
      for (int k = 0; k < 256; ++k) bar.lut[k] = gcolour(static_cast<float>(grange.lo + (grange.hi - grange.lo) * k / 255.0));
    const std::string t1 = gmode == "hydraulic_force" ? "grain |F_h|" : gmode == "displacement" ? "grain displ." : "grain speed";
    colour_bar(dl, font, L.grain_bar, bar, grange, gmin <= gmax && gmin < grange.lo, gmin <= gmax && gmax > grange.hi,
               t1, "(" + grain_unit(gmode) + ")", ink);
  }

  if (s.axes) {
    const std::vector<double> xt = nice_ticks(0, v.lx, std::max(2, static_cast<int>(fr.w / 90)));
    const std::vector<std::string> xl = format_ticks(xt);
    for (std::size_t k = 0; k < xt.size(); ++k) {
      const float x = L.to_px_x(xt[k]), y = fr.y + fr.h + 1;
      dl->AddLine(ImVec2(x, y), ImVec2(x, y + 4), ink, 1.0f);
      const std::string& lab = xl[k];
      const ImVec2 ts = text_size(font, lab.c_str());
      text(dl, font, ImVec2(std::round(x - ts.x / 2), y + 5), ink, lab.c_str());
    }
    {
      const ImVec2 ts = text_size(font, "x (m)");
      text(dl, font, ImVec2(fr.x - 8 - ts.x, L.x_axis.y + 5), ink, "x (m)");
    }
    if (L.xh_axis.h > 0) {
      const double H = v.jet_height, a = v.jet_axis_x;
      const double lo = (0 - a) / H, hi = (v.lx - a) / H;
      const std::vector<double> ht = nice_ticks(lo, hi, std::max(2, static_cast<int>(fr.w / 90)));
      const std::vector<std::string> hl = format_ticks(ht);
      for (std::size_t k = 0; k < ht.size(); ++k) {
        const float x = L.to_px_x(a + ht[k] * H), y = L.xh_axis.y;
        dl->AddLine(ImVec2(x, y), ImVec2(x, y + 4), ink, 1.0f);
        const std::string& lab = hl[k];
        const ImVec2 ts = text_size(font, lab.c_str());
        text(dl, font, ImVec2(std::round(x - ts.x / 2), y + 5), ink, lab.c_str());
      }
      const ImVec2 ts = text_size(font, "x/H (-)");
      text(dl, font, ImVec2(fr.x - 8 - ts.x, L.xh_axis.y + 5), ink, "x/H (-)");
    }
    const std::vector<double> yt = nice_ticks(0, v.ly, std::max(2, static_cast<int>(fr.h / 60)));
    const std::vector<std::string> yl = format_ticks(yt);
    for (std::size_t k = 0; k < yt.size(); ++k) {
      const float y = L.to_px_y(yt[k]), x = fr.x - 1;
      dl->AddLine(ImVec2(x - 4, y), ImVec2(x, y), ink, 1.0f);
      const std::string& lab = yl[k];
      const ImVec2 ts = text_size(font, lab.c_str());
      text(dl, font, ImVec2(std::round(x - 6 - ts.x), std::round(y - ts.y / 2)), ink, lab.c_str());
    }
    text_vertical(dl, font, ImVec2(11, fr.y + fr.h / 2), ink, "y (m)", static_cast<float>(W));
  }

  // ---- legend ----
  for (const LegendItem& it : L.legend_items) {
    const PixelRect& sm = it.sample;
    const ImVec2 c(sm.x + sm.w / 2, sm.y + sm.h / 2);
    if (it.text == "first movers") {
      const bool known = std::any_of(movers.begin(), movers.end(), [](const DiskDraw* d) { return d->first_mover_rank > 0; });
      std::string line = "first movers (order: grain id, onset time):";
      if (movers.empty()) line += " none yet";
      else if (!known) line = "first movers marked (their order, ids and onset times are not stored in snapshots)";
      const float max_x = it.box.x + it.box.w;
      float x = it.box.x;
      const float y = it.box.y + std::round((it.box.h - font->FontSize) / 2);
      text(dl, font, ImVec2(x, y), ink, line.c_str());
      x += text_size(font, line.c_str()).x + 10;
      for (std::size_t k = 0; known && k < movers.size(); ++k) {
        std::string e = mover_label(*movers[k]) + (k + 1 < movers.size() ? ";" : "");
        const float w = text_size(font, e.c_str()).x;
        if (x + w > max_x - text_size(font, " ...").x) {
          text(dl, font, ImVec2(x, y), ink, "...");
          break;
        }
        text(dl, font, ImVec2(x, y), ink, e.c_str());
        x += w + 8;
      }
      continue;
    }
    dl->AddRectFilled(ImVec2(sm.x, sm.y), ImVec2(sm.x + sm.w, sm.y + sm.h), col(kSwatch));
    const float r = std::min(sm.w, sm.h) / 2 - 4;
    if (it.text.rfind("prominent", 0) == 0) {
      dl->AddCircleFilled(c, r - 2, col(kGrainPlain), 24);
      dl->AddCircle(c, r, col(kProminent), 24, kProminentWidth);
    } else if (it.text.rfind("first mover", 0) == 0) {
      dl->AddCircle(c, r, col(kFirstMover), 24, kFirstMoverWidth);
      const float a = r * 0.55f;
      dl->AddLine(ImVec2(c.x - a, c.y - a), ImVec2(c.x + a, c.y + a), col(kFirstMover), 2.0f);
      dl->AddLine(ImVec2(c.x - a, c.y + a), ImVec2(c.x + a, c.y - a), col(kFirstMover), 2.0f);
    } else if (it.text.rfind("nozzle", 0) == 0) {
      dl->AddLine(ImVec2(sm.x + 3, c.y), ImVec2(sm.x + sm.w - 3, c.y), col(kNozzle), 5.0f);
    } else if (it.text.rfind("velocity", 0) == 0) {
      const ImU32 ac = s.quiver ? col(viridis().lut[200]) : IM_COL32(255, 255, 255, 230);
      dl->AddLine(ImVec2(sm.x + 3, c.y), ImVec2(sm.x + sm.w - 9, c.y), ac, 1.5f);
      dl->AddTriangleFilled(ImVec2(sm.x + sm.w - 3, c.y), ImVec2(sm.x + sm.w - 9, c.y - 3),
                            ImVec2(sm.x + sm.w - 9, c.y + 3), ac);
    } else {
      dl->AddCircleFilled(c, r, col(kGrainPlain), 24);
      dl->AddCircle(c, r, col(kGrainLine), 24, 1.5f);
    }
    text(dl, font, ImVec2(sm.x + sm.w + 6, it.box.y + std::round((it.box.h - font->FontSize) / 2)), ink,
         it.text.c_str());
  }
  return ctx.end_frame();
}

}  // namespace je::render
