#include "render/plot.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "render/context.hpp"
#include "render/png.hpp"
#include "render/ticks.hpp"
#include "sim/view.hpp"  // je::InputError (render/ includes no other sim header)

namespace je::render {

namespace {

constexpr float kMarker = 4.5f;                                     // marker half-size, px
const ImU32 kInk = IM_COL32(20, 20, 20, 255);
const ImU32 kGrid = IM_COL32(225, 225, 225, 255);

ImU32 col(std::uint32_t rgb, int a = 255) {
  return IM_COL32((rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255, a);
}

ImVec2 text_size(ImFont* f, const std::string& s) {
  return f->CalcTextSizeA(f->FontSize, 1e9f, 0.0f, s.c_str());
}

void text_at(ImDrawList* dl, ImFont* f, ImVec2 p, const std::string& s, ImU32 c = kInk) {
  dl->AddText(f, f->FontSize, p, c, s.c_str());
}

// Vertical text reading bottom to top, centred at c: laid out horizontally at a place that
// is surely on screen (so ImGui's coarse clipping keeps every glyph), then its vertices
// are rotated by -90 degrees and moved to c.
void text_vertical(ImDrawList* dl, ImFont* f, ImVec2 c, const std::string& s, float screen_w) {
  const ImVec2 sz = text_size(f, s);
  const ImVec2 tmp(screen_w / 2, c.y);
  const int v0 = dl->VtxBuffer.Size;
  dl->AddText(f, f->FontSize, ImVec2(tmp.x - sz.x / 2, tmp.y - sz.y / 2), kInk, s.c_str());
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - tmp.x, dy = p.y - tmp.y;
    p = ImVec2(c.x + dy, c.y - dx);
  }
}

struct Range { double lo = INFINITY, hi = -INFINITY; void add(double v) { lo = std::min(lo, v); hi = std::max(hi, v); } };

void resolve(double want_lo, double want_hi, Range r, bool log, bool pad, double* lo, double* hi) {
  if (!(r.lo <= r.hi)) r = log ? Range{1, 10} : Range{0, 1};
  if (log) {
    double a = std::log10(r.lo), b = std::log10(r.hi);
    if (b - a < 1e-9) { a -= 0.5; b += 0.5; }
    const double p = pad ? 0.04 * (b - a) : 0;
    *lo = std::pow(10.0, a - p);
    *hi = std::pow(10.0, b + p);
  } else {
    double a = r.lo, b = r.hi;
    if (b - a <= 1e-300) { const double d = a == 0 ? 1 : 0.1 * std::abs(a); a -= d; b += d; }
    const double p = pad ? 0.05 * (b - a) : 0;
    *lo = a - p;
    *hi = b + p;
  }
  if (std::isfinite(want_lo)) *lo = want_lo;
  if (std::isfinite(want_hi)) *hi = want_hi;
  if (!(*hi > *lo)) throw InputError("plot", "range", "axis range is empty (max <= min)");
}

void check_plot(const Plot& p) {
  for (const PlotSeries& s : p.series) {
    if (s.x.size() != s.y.size())
      throw InputError("plot", p.title + "/" + s.name, "series x and y have different lengths");
    if (!s.yerr.empty() && s.yerr.size() != s.y.size())
      throw InputError("plot", p.title + "/" + s.name, "yerr must be empty or one per point");
  }
  if ((p.logx && std::isfinite(p.xmin) && !(p.xmin > 0)) || (p.logy && std::isfinite(p.ymin) && !(p.ymin > 0)))
    throw InputError("plot", p.title, "log axis needs a positive minimum");
}

void dashed(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 c, float thick) {
  constexpr float kOn = 9, kOff = 6;
  float phase = 0;  // distance into the current on+off period
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const ImVec2 a = pts[k - 1], b = pts[k];
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    float s = 0;
    while (s < len) {
      const bool on = phase < kOn;
      const float step = std::min(len - s, on ? kOn - phase : kOn + kOff - phase);
      if (on) {
        const float t0 = s / len, t1 = (s + step) / len;
        dl->AddLine(ImVec2(a.x + (b.x - a.x) * t0, a.y + (b.y - a.y) * t0),
                    ImVec2(a.x + (b.x - a.x) * t1, a.y + (b.y - a.y) * t1), c, thick);
      }
      s += step;
      phase += step;
      if (phase >= kOn + kOff) phase = 0;
    }
  }
}

void marker(ImDrawList* dl, PlotSeries::Marker m, ImVec2 p, ImU32 c) {
  const float r = kMarker;
  switch (m) {
    case PlotSeries::Square: dl->AddRectFilled(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), c); break;
    case PlotSeries::Triangle:
      dl->AddTriangleFilled(ImVec2(p.x, p.y - 1.2f * r), ImVec2(p.x - 1.1f * r, p.y + 0.8f * r),
                            ImVec2(p.x + 1.1f * r, p.y + 0.8f * r), c);
      break;
    case PlotSeries::Circle: dl->AddCircleFilled(p, r, c, 16); break;
    case PlotSeries::Cross:
      dl->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), c, 2.0f);
      dl->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), c, 2.0f);
      break;
    case PlotSeries::Diamond:
      dl->AddQuadFilled(ImVec2(p.x, p.y - 1.3f * r), ImVec2(p.x + r, p.y), ImVec2(p.x, p.y + 1.3f * r),
                        ImVec2(p.x - r, p.y), c);
      break;
  }
}

struct Tick {
  double v;
  std::string label;
};

struct PlacedText {
  ImVec2 pos;          // top-left of the unrotated text
  std::string s;
  bool title_font = false, vertical = false;
  TextBox::Kind kind = TextBox::Title;
  PixelRect box;       // where it lands
};

// Everything about one panel that is decided before drawing: the axes, ticks, every text,
// the legend's place. draw_panel only draws it; figure_text reports its boxes.
struct PanelPlan {
  PanelGeometry g;
  std::vector<Tick> xt, yt;
  std::vector<PlacedText> texts;
  std::vector<const PlotSeries*> named;
  bool legend = false;
  ImVec2 legend_pos;
  float legend_w = 0, legend_h = 0, legend_row = 0;
  float left = 0, right = 0;  // margins used (stacked panels share the widest, so x axes align)
};

constexpr float kGap = 8;  // between texts and the axes, px

// Words of s in lines no wider than w (a single word wider than w keeps its own line).
std::vector<std::string> wrap(ImFont* f, const std::string& s, float w) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    const std::string cand = line.empty() ? word : line + " " + word;
    if (!line.empty() && text_size(f, cand).x > w) {
      lines.push_back(line);
      line = word;
    } else {
      line = cand;
    }
    word.clear();
  };
  for (char c : s) {
    if (c == ' ') flush_word();
    else word += c;
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::vector<Tick> make_ticks(const std::vector<double>& v) {
  const std::vector<std::string> l = format_ticks(v);
  std::vector<Tick> t;
  for (std::size_t k = 0; k < v.size(); ++k) t.push_back({v[k], l[k]});
  return t;
}

PanelPlan plan_panel(const Plot& p, PixelRect box, float min_left = 0, float min_right = 0) {
  check_plot(p);
  Context& ctx = Context::instance();
  ImFont* font = ctx.font();
  ImFont* tfont = ctx.title_font();
  const float fs = font->FontSize, tfs = tfont->FontSize;
  const bool horiz = p.horizontal && !p.categories.empty();
  PanelPlan P;
  PanelGeometry& g = P.g;
  g.logx = p.logx && !horiz;
  g.logy = p.logy && !horiz;

  // ---- data ranges ----
  Range rx, ry;
  bool bars = false;
  for (const PlotSeries& s : p.series) {
    bars |= s.style == PlotSeries::Bars;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double x = s.x[k], y = s.y[k], e = s.yerr.empty() ? 0 : std::abs(s.yerr[k]);
      if (!std::isfinite(x) || !std::isfinite(y) || (g.logx && x <= 0)) continue;
      if (horiz) {
        rx.add(y);
        continue;
      }
      rx.add(x);
      for (double v : {y - e, y + e})
        if (std::isfinite(v) && (!g.logy || v > 0)) ry.add(v);
    }
  }
  for (auto [x, y] : p.circles) {
    if (std::isfinite(x) && (!g.logx || x > 0)) rx.add(x);
    if (std::isfinite(y) && (!g.logy || y > 0)) ry.add(y);
  }
  const double ncat = static_cast<double>(p.categories.size());
  if (horiz) {
    rx.add(0.0);  // bars grow from zero
    resolve(p.xmin, p.xmax, rx, false, true, &g.x0, &g.x1);
    if (!std::isfinite(p.xmin) && rx.lo >= 0) g.x0 = 0;
    g.y0 = -0.6;
    g.y1 = ncat - 0.4;
  } else {
    if (bars && !g.logy) ry.add(0.0);  // bars grow from zero
    if (!p.categories.empty()) {
      rx.add(-0.6);
      rx.add(ncat - 0.4);
    }
    resolve(p.xmin, p.xmax, rx, g.logx, p.categories.empty(), &g.x0, &g.x1);
    resolve(p.ymin, p.ymax, ry, g.logy, true, &g.y0, &g.y1);
    if (bars && !g.logy && !std::isfinite(p.ymin) && ry.lo >= 0) g.y0 = 0;  // bars stand on the axis
  }

  // ---- vertical budget: title lines, the axes, x ticks, x label, legend below if it must ----
  const std::vector<std::string> title = p.title.empty() ? std::vector<std::string>{} : wrap(tfont, p.title, box.w - 24);
  const float top = std::ceil(8 + title.size() * (tfs + 3) + (title.empty() ? 4 : 8));
  float bottom = std::ceil(kGap + fs + (p.xlabel.empty() ? 0 : 6 + fs) + 10);
  for (const PlotSeries& s : p.series)
    if (!s.name.empty()) P.named.push_back(&s);
  P.legend_row = fs + 5;
  if (p.legend && !P.named.empty()) {
    float tw = 0;
    for (auto* s : P.named) tw = std::max(tw, text_size(font, s->name).x);
    P.legend_w = 7 + 30 + 6 + tw + 7;
    P.legend_h = 7 + P.legend_row * P.named.size() + 7 - 5;
    P.legend = true;
  }
  float ah = box.h - top - bottom;
  const bool legend_below = P.legend && (P.legend_w > 0.6f * (box.w - 140) || P.legend_h > 0.55f * ah);
  if (legend_below) bottom += std::ceil(P.legend_h + 8);
  ah = std::max(10.0f, box.h - top - bottom);

  // ---- y ticks (values or categories), thinned until labels have room ----
  if (horiz) {
    const int stride = std::max(1, static_cast<int>(std::ceil((fs + 3) / std::max(1.0f, ah / static_cast<float>(ncat + 0.2)))));
    for (std::size_t k = 0; k < p.categories.size(); k += stride)
      P.yt.push_back({ncat - 1 - static_cast<double>(k), p.categories[k]});  // first category on top
  } else {
    for (int target = std::max(2, static_cast<int>(ah / 60)); target >= 2; --target) {
      P.yt = make_ticks(g.logy ? log_ticks(g.y0, g.y1) : nice_ticks(g.y0, g.y1, target));
      if (P.yt.size() < 2 || ah / (P.yt.size() - 1) >= fs + 4 || g.logy) break;
    }
  }
  float ytw = 0;
  for (auto& t : P.yt) ytw = std::max(ytw, text_size(font, t.label).x);
  const float left = std::max(min_left, std::ceil(10 + (p.ylabel.empty() ? 0 : fs + 8) + ytw + kGap));

  // ---- x ticks: thinned until neighbours do not touch ----
  float right = std::max(24.0f, min_right);
  float aw = std::max(10.0f, box.w - left - right);
  auto x_fits = [&](const std::vector<Tick>& t, double x0, double x1, bool logx) {
    auto px = [&](double v) {
      const double u = logx ? (std::log10(v) - std::log10(x0)) / (std::log10(x1) - std::log10(x0)) : (v - x0) / (x1 - x0);
      return static_cast<float>(u * aw);
    };
    for (std::size_t k = 1; k < t.size(); ++k) {
      const float a = px(t[k - 1].v) + text_size(font, t[k - 1].label).x / 2;
      const float b = px(t[k].v) - text_size(font, t[k].label).x / 2;
      if (b - a < 10) return false;
    }
    return true;
  };
  if (!horiz && !p.categories.empty()) {
    for (int stride = 1; stride <= static_cast<int>(p.categories.size()); ++stride) {
      P.xt.clear();
      for (std::size_t k = 0; k < p.categories.size(); k += stride)
        if (k >= g.x0 && k <= g.x1) P.xt.push_back({static_cast<double>(k), p.categories[k]});
      if (x_fits(P.xt, g.x0, g.x1, false)) break;
    }
  } else {
    for (int target = std::max(2, static_cast<int>(aw / 100)); target >= 1; --target) {
      P.xt = make_ticks(g.logx ? log_ticks(g.x0, g.x1) : nice_ticks(g.x0, g.x1, target));
      if (x_fits(P.xt, g.x0, g.x1, g.logx)) break;
      if (g.logx && P.xt.size() > 2) {  // log axes: keep every other decade
        std::vector<Tick> t;
        for (std::size_t k = 0; k < P.xt.size(); k += 2) t.push_back(P.xt[k]);
        if (x_fits(t, g.x0, g.x1, true)) { P.xt = t; break; }
      }
    }
  }
  // the last x label must stay inside the figure
  if (!P.xt.empty()) {
    const float half = text_size(font, P.xt.back().label).x / 2 + 4;
    const double u = g.logx ? (std::log10(P.xt.back().v) - std::log10(g.x0)) / (std::log10(g.x1) - std::log10(g.x0))
                            : (P.xt.back().v - g.x0) / (g.x1 - g.x0);
    right = std::max(right, std::ceil(half - static_cast<float>((1 - u) * aw)));
    aw = std::max(10.0f, box.w - left - right);
  }
  g.area = {box.x + left, box.y + top, std::floor(aw), std::floor(ah)};
  P.left = left;
  P.right = right;
  const PixelRect& a = g.area;

  // ---- texts ----
  auto place = [&](ImVec2 pos, const std::string& s, TextBox::Kind kind, bool tf = false) {
    const ImVec2 sz = text_size(tf ? tfont : font, s);
    P.texts.push_back({pos, s, tf, false, kind, PixelRect{pos.x, pos.y, sz.x, sz.y}});
  };
  for (std::size_t k = 0; k < title.size(); ++k) {
    const float w = text_size(tfont, title[k]).x;
    const float x = std::clamp(std::round(a.x + a.w / 2 - w / 2), box.x + 4, box.x + box.w - 4 - w);
    place(ImVec2(x, box.y + 8 + k * (tfs + 3)), title[k], TextBox::Title, true);
  }
  for (auto& t : P.xt) {
    const float x = g.to_px_x(t.v), w = text_size(font, t.label).x;
    const float xl = std::clamp(std::round(x - w / 2), box.x + 2, box.x + box.w - 2 - w);
    place(ImVec2(xl, a.y + a.h + kGap), t.label, TextBox::XTick);
  }
  for (auto& t : P.yt) {
    const ImVec2 sz = text_size(font, t.label);
    place(ImVec2(std::round(a.x - kGap - sz.x), std::round(g.to_px_y(t.v) - sz.y / 2)), t.label, TextBox::YTick);
  }
  if (!p.xlabel.empty()) {
    const float w = text_size(font, p.xlabel).x;
    const float x = std::clamp(std::round(a.x + a.w / 2 - w / 2), box.x + 4, box.x + box.w - 4 - w);
    place(ImVec2(x, a.y + a.h + kGap + fs + 6), p.xlabel, TextBox::XLabel);
  }
  if (!p.ylabel.empty()) {
    const ImVec2 sz = text_size(font, p.ylabel);  // drawn rotated: w <-> h
    const ImVec2 c(box.x + 10 + fs / 2, a.y + a.h / 2);
    PlacedText t{c, p.ylabel, false, true, TextBox::YLabel,
                 PixelRect{c.x - sz.y / 2, c.y - sz.x / 2, sz.y, sz.x}};
    P.texts.push_back(t);
  }
  if (P.legend) {
    if (legend_below) {
      const float y = a.y + a.h + kGap + fs + (p.xlabel.empty() ? 0 : 6 + fs) + 10;
      P.legend_pos = ImVec2(std::round(std::max(box.x + 4, a.x + a.w / 2 - P.legend_w / 2)), y);
    } else {
      // inside the box, in the corner that covers the fewest data points (points and
      // error-bar ends; ties: top-right, top-left, bottom-right, bottom-left)
      const float bw = P.legend_w, bh = P.legend_h;
      const ImVec2 corners[4] = {ImVec2(a.x + a.w - bw - 8, a.y + 8), ImVec2(a.x + 8, a.y + 8),
                                 ImVec2(a.x + a.w - bw - 8, a.y + a.h - bh - 8), ImVec2(a.x + 8, a.y + a.h - bh - 8)};
      int covered[4] = {0, 0, 0, 0};
      auto count_at = [&](float px, float py) {
        for (int k = 0; k < 4; ++k)
          if (px >= corners[k].x - 4 && px <= corners[k].x + bw + 4 && py >= corners[k].y - 4 && py <= corners[k].y + bh + 4)
            ++covered[k];
      };
      for (const PlotSeries& s : p.series)
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
          const double x = horiz ? s.y[k] : s.x[k], y = horiz ? ncat - 1 - s.x[k] : s.y[k];
          if (!std::isfinite(x) || !std::isfinite(y) || (g.logx && x <= 0) || (g.logy && y <= 0)) continue;
          const float px = g.to_px_x(x);
          count_at(px, g.to_px_y(y));
          if (k < s.yerr.size() && std::isfinite(s.yerr[k]) && s.yerr[k] > 0) {
            if (!g.logy || y - s.yerr[k] > 0) count_at(px, g.to_px_y(y - s.yerr[k]));
            count_at(px, g.to_px_y(y + s.yerr[k]));
          }
        }
      int best = 0;
      for (int k = 1; k < 4; ++k)
        if (covered[k] < covered[best]) best = k;
      P.legend_pos = corners[best];
    }
    P.texts.push_back({P.legend_pos, "legend", false, false, TextBox::Legend,
                       PixelRect{P.legend_pos.x, P.legend_pos.y, P.legend_w, P.legend_h}});
  }
  return P;
}

void draw_panel(ImDrawList* dl, const Plot& p, const PanelPlan& P, float screen_w) {
  Context& ctx = Context::instance();
  ImFont* font = ctx.font();
  ImFont* tfont = ctx.title_font();
  const PanelGeometry& g = P.g;
  const PixelRect& a = g.area;
  const ImVec2 amin(a.x, a.y), amax(a.x + a.w, a.y + a.h);
  const bool horiz = p.horizontal && !p.categories.empty();
  const double ncat = static_cast<double>(p.categories.size());

  // ---- grid, tick marks, texts ----
  for (auto& t : P.xt) {
    const float x = g.to_px_x(t.v);
    if (p.categories.empty() || horiz) dl->AddLine(ImVec2(x, a.y), ImVec2(x, a.y + a.h), kGrid);
    dl->AddLine(ImVec2(x, a.y + a.h), ImVec2(x, a.y + a.h + 5), kInk, 1.0f);
  }
  for (auto& t : P.yt) {
    const float y = g.to_px_y(t.v);
    if (!horiz) dl->AddLine(ImVec2(a.x, y), ImVec2(a.x + a.w, y), kGrid);
    dl->AddLine(ImVec2(a.x - 5, y), ImVec2(a.x, y), kInk, 1.0f);
  }
  for (const PlacedText& t : P.texts) {
    if (t.kind == TextBox::Legend) continue;
    if (t.vertical) text_vertical(dl, font, t.pos, t.s, screen_w);
    else text_at(dl, t.title_font ? tfont : font, t.pos, t.s);
  }

  // ---- data, clipped to the axes box ----
  dl->PushClipRect(amin, amax, true);
  for (double xv : p.vlines)
    if (std::isfinite(xv) && (!g.logx || xv > 0)) {
      const float x = g.to_px_x(xv);
      dashed(dl, {ImVec2(x, a.y), ImVec2(x, a.y + a.h)}, IM_COL32(110, 110, 110, 255), 1.2f);
    }
  int nbars = 0, bar_index = 0, nerr = 0, err_index = 0;
  auto dodged = [&](const PlotSeries& s) {
    return s.style != PlotSeries::Bars && (!s.yerr.empty() || (p.dodge_markers && s.style == PlotSeries::Markers));
  };
  for (const PlotSeries& s : p.series) {
    nbars += s.style == PlotSeries::Bars;
    nerr += dodged(s);
  }
  for (const PlotSeries& s : p.series) {
    const ImU32 c = col(s.rgb);
    std::vector<ImVec2> pts;
    std::vector<std::size_t> idx;
    float shift = 0;  // dodge of grouped error bars (or markers), px
    if (dodged(s) && nerr > 1) shift = (err_index++ - 0.5f * (nerr - 1)) * p.dodge_px;
    const float sx = p.dodge_vertical ? 0 : shift, sy = p.dodge_vertical ? -shift : 0;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      if (horiz) {
        pts.emplace_back(g.to_px_x(s.y[k]), g.to_px_y(ncat - 1 - s.x[k]));
      } else {
        if ((g.logx && s.x[k] <= 0) || (g.logy && s.y[k] <= 0)) continue;
        pts.emplace_back(g.to_px_x(s.x[k]) + sx, g.to_px_y(s.y[k]) + sy);
      }
      idx.push_back(k);
    }
    if (s.style == PlotSeries::Bars) {
      double spacing = p.categories.empty() ? INFINITY : 1.0;
      for (std::size_t k = 1; k < s.x.size(); ++k) spacing = std::min(spacing, std::abs(s.x[k] - s.x[k - 1]));
      if (!std::isfinite(spacing) || spacing <= 0) spacing = 1;
      const double group = 0.8 * spacing, width = group / std::max(1, nbars);
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const double xc = s.x[idx[k]] - group / 2 + (bar_index + 0.5) * width;
        if (horiz) {
          const float base = g.to_px_x(std::clamp(0.0, g.x0, g.x1));
          const float ya = g.to_px_y(ncat - 1 - xc + width / 2), yb = g.to_px_y(ncat - 1 - xc - width / 2);
          dl->AddRectFilled(ImVec2(std::min(base, pts[k].x), ya), ImVec2(std::max(base, pts[k].x), yb), c);
          pts[k].y = 0.5f * (ya + yb);
        } else {
          const float base = g.to_px_y(g.logy ? g.y0 : std::clamp(0.0, g.y0, g.y1));
          const float xa = g.to_px_x(xc - width / 2), xb = g.to_px_x(xc + width / 2);
          dl->AddRectFilled(ImVec2(xa, std::min(base, pts[k].y)), ImVec2(xb, std::max(base, pts[k].y)), c);
          pts[k].x = 0.5f * (xa + xb);  // error bars at the bar centre
        }
      }
      ++bar_index;
    }
    if (s.style == PlotSeries::Line || s.style == PlotSeries::LineMarkers)
      if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), c, 0, 2.0f);
    if (s.style == PlotSeries::Dashed) dashed(dl, pts, c, 2.0f);
    if (!s.yerr.empty() && !horiz)
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const double e = std::abs(s.yerr[idx[k]]), y = s.y[idx[k]];
        if (!std::isfinite(e) || e == 0) continue;
        const float ya = g.to_px_y(g.logy && y - e <= 0 ? g.y0 : y - e) + sy, yb = g.to_px_y(y + e) + sy;
        const float x = pts[k].x;
        dl->AddLine(ImVec2(x, ya), ImVec2(x, yb), c, 1.5f);
        dl->AddLine(ImVec2(x - 4, ya), ImVec2(x + 4, ya), c, 1.5f);
        dl->AddLine(ImVec2(x - 4, yb), ImVec2(x + 4, yb), c, 1.5f);
      }
    if (s.style == PlotSeries::Markers || s.style == PlotSeries::LineMarkers)
      for (const ImVec2& q : pts) marker(dl, s.marker, q, c);
  }
  for (auto [x, y] : p.circles)
    if (std::isfinite(x) && std::isfinite(y) && (!g.logx || x > 0) && (!g.logy || y > 0))
      dl->AddCircle(ImVec2(g.to_px_x(x), g.to_px_y(y)), 8.0f, IM_COL32(230, 20, 20, 255), 24, 2.0f);
  dl->PopClipRect();
  dl->AddRect(ImVec2(amin.x - 0.5f, amin.y - 0.5f), ImVec2(amax.x + 0.5f, amax.y + 0.5f), kInk, 0, 0, 1.0f);

  // ---- legend ----
  if (P.legend) {
    const ImVec2 b0 = P.legend_pos;
    const float pad = 7, sample = 30, row = P.legend_row;
    dl->AddRectFilled(b0, ImVec2(b0.x + P.legend_w, b0.y + P.legend_h), IM_COL32(255, 255, 255, 235));
    dl->AddRect(b0, ImVec2(b0.x + P.legend_w, b0.y + P.legend_h), IM_COL32(160, 160, 160, 255));
    for (std::size_t k = 0; k < P.named.size(); ++k) {
      const PlotSeries& s = *P.named[k];
      const ImU32 c = col(s.rgb);
      const float y = b0.y + pad + row * k + font->FontSize / 2;
      const ImVec2 l0(b0.x + pad, y), l1(b0.x + pad + sample, y);
      switch (s.style) {
        case PlotSeries::Line: dl->AddLine(l0, l1, c, 2.0f); break;
        case PlotSeries::Dashed: dashed(dl, {l0, l1}, c, 2.0f); break;
        case PlotSeries::Markers: marker(dl, s.marker, ImVec2(l0.x + sample / 2, y), c); break;
        case PlotSeries::LineMarkers:
          dl->AddLine(l0, l1, c, 2.0f);
          marker(dl, s.marker, ImVec2(l0.x + sample / 2, y), c);
          break;
        case PlotSeries::Bars: dl->AddRectFilled(ImVec2(l0.x + 6, y - 5), ImVec2(l1.x - 6, y + 5), c); break;
      }
      text_at(dl, font, ImVec2(l1.x + 6, std::round(y - font->FontSize / 2)), s.name);
    }
  }
}

std::vector<PanelPlan> plan_figure(const Figure& f) {
  if (f.panels.empty()) throw InputError("plot", "panels", "figure has no panels");
  if (f.w < 100 || f.h < 80 * static_cast<int>(f.panels.size()) || f.w > 16384 || f.h > 16384)
    throw InputError("plot", "size", "figure size too small or too large for its panels");
  const float ph = static_cast<float>(f.h) / f.panels.size();
  auto box = [&](std::size_t k) { return PixelRect{0, std::round(ph * k), static_cast<float>(f.w), std::round(ph)}; };
  float left = 0, right = 0;  // first pass: each panel's own margins; second: the widest for all
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const PanelPlan p = plan_panel(f.panels[k], box(k));
    left = std::max(left, p.left);
    right = std::max(right, p.right);
  }
  std::vector<PanelPlan> out;
  for (std::size_t k = 0; k < f.panels.size(); ++k)
    out.push_back(plan_panel(f.panels[k], box(k), left, right));
  return out;
}

}  // namespace

float PanelGeometry::to_px_x(double x) const {
  const double t = logx ? (std::log10(x) - std::log10(x0)) / (std::log10(x1) - std::log10(x0))
                        : (x - x0) / (x1 - x0);
  return area.x + static_cast<float>(t * area.w);
}

float PanelGeometry::to_px_y(double y) const {
  const double t = logy ? (std::log10(y) - std::log10(y0)) / (std::log10(y1) - std::log10(y0))
                        : (y - y0) / (y1 - y0);
  return area.y + area.h - static_cast<float>(t * area.h);
}

std::vector<PanelGeometry> figure_layout(const Figure& f) {
  std::vector<PanelGeometry> out;
  for (const PanelPlan& p : plan_figure(f)) out.push_back(p.g);
  return out;
}

std::vector<TextBox> figure_text(const Figure& f) {
  std::vector<TextBox> out;
  const std::vector<PanelPlan> plans = plan_figure(f);
  for (std::size_t k = 0; k < plans.size(); ++k)
    for (const PlacedText& t : plans[k].texts) out.push_back({t.box, t.s, t.kind, static_cast<int>(k)});
  return out;
}

Image render_figure(const Figure& f) {
  const std::vector<PanelPlan> plans = plan_figure(f);
  Context& ctx = Context::instance();
  ctx.begin_frame(f.w, f.h, Rgb{255, 255, 255});
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  for (std::size_t k = 0; k < f.panels.size(); ++k) draw_panel(dl, f.panels[k], plans[k], static_cast<float>(f.w));
  return ctx.end_frame();
}

void save_figure(const Figure& f, const std::string& path) { write_png(path, render_figure(f)); }

}  // namespace je::render
