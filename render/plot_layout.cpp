// Plot layout: ranges, ticks, wrapped titles, margins and the legend's place of every panel,
// decided before anything is drawn (render/plot_plan.hpp). Cost: text measurement only.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "render/context.hpp"
#include "render/plot_plan.hpp"
#include "render/ticks.hpp"
#include "sim/view.hpp"  // je::InputError (render/ includes no other sim header)

namespace je::render {
namespace detail {

ImVec2 text_size(ImFont* f, const std::string& s) {
  return f->CalcTextSizeA(f->FontSize, 1e9f, 0.0f, s.c_str());
}

namespace {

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
    if (!s.yerr_outer.empty() && s.yerr_outer.size() != s.y.size())
      throw InputError("plot", p.title + "/" + s.name, "yerr_outer must be empty or one per point");
    if ((!s.outer_dashed.empty() && s.outer_dashed.size() != s.y.size()) ||
        (!s.hollow.empty() && s.hollow.size() != s.y.size()))
      throw InputError("plot", p.title + "/" + s.name, "outer_dashed and hollow must be empty or one per point");
  }
  if ((p.logx && std::isfinite(p.xmin) && !(p.xmin > 0)) || (p.logy && std::isfinite(p.ymin) && !(p.ymin > 0)))
    throw InputError("plot", p.title, "log axis needs a positive minimum");
}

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
      const double x = s.x[k], y = s.y[k];
      double e = s.yerr.empty() ? 0 : std::abs(s.yerr[k]);
      if (!s.yerr_outer.empty() && std::isfinite(s.yerr_outer[k])) e = std::max(e, std::abs(s.yerr_outer[k]));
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
  std::vector<std::string> notes;  // caption lines, wrapped to the figure's width
  for (const std::string& n : p.notes)
    for (std::string& l : wrap(font, n, box.w - 24)) notes.push_back(std::move(l));
  const float notes_h = notes.empty() ? 0 : std::ceil(notes.size() * (fs + 3) + 4);
  bottom += notes_h;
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
  // caption notes: left-aligned under the x label, above a legend placed below the axes
  for (std::size_t k = 0; k < notes.size(); ++k)
    place(ImVec2(box.x + 12, a.y + a.h + kGap + fs + (p.xlabel.empty() ? 0 : 6 + fs) + 8 + k * (fs + 3)), notes[k],
          TextBox::Note);
  if (!p.ylabel.empty()) {
    const ImVec2 sz = text_size(font, p.ylabel);  // drawn rotated: w <-> h
    const ImVec2 c(box.x + 10 + fs / 2, a.y + a.h / 2);
    PlacedText t{c, p.ylabel, false, true, TextBox::YLabel,
                 PixelRect{c.x - sz.y / 2, c.y - sz.x / 2, sz.y, sz.x}};
    P.texts.push_back(t);
  }
  if (P.legend) {
    if (legend_below) {
      const float y = a.y + a.h + kGap + fs + (p.xlabel.empty() ? 0 : 6 + fs) + 10 + notes_h;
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
          for (const std::vector<double>* err : {&s.yerr, &s.yerr_outer})
            if (k < err->size() && std::isfinite((*err)[k]) && (*err)[k] > 0) {
              if (!g.logy || y - (*err)[k] > 0) count_at(px, g.to_px_y(y - (*err)[k]));
              count_at(px, g.to_px_y(y + (*err)[k]));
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

}  // namespace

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

}  // namespace detail

using detail::PanelPlan;
using detail::PlacedText;
using detail::plan_figure;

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

}  // namespace je::render
