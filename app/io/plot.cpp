#include "app/io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/io/error.hpp"
#include "app/io/png_file.hpp"

namespace runout::io::plot {

double Frame::Y(double y) const {
  if (log_y) {
    const double l0 = std::log10(y0), l1 = std::log10(y1);
    const double ly = y > 0 ? std::log10(y) : l0 - 10.0 * (l1 - l0);
    return py0 + (l1 - ly) * ph / (l1 - l0);
  }
  return py0 + (y1 - y) * sy();
}

Canvas::Canvas(int width_px, int height_px, const std::string& what) : w_(width_px), h_(height_px) {
  surface_.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
    throw IoError(what + ": cannot create a " + std::to_string(width_px) + " x " +
                  std::to_string(height_px) + " px image: " +
                  cairo_status_to_string(cairo_surface_status(surface_.get())));
  cr_.reset(cairo_create(surface_.get()));
  cairo_set_source_rgb(cr_.get(), 1, 1, 1);
  cairo_paint(cr_.get());
}

void Canvas::write(const std::filesystem::path& path) const { write_png_file(path, surface_.get()); }

void colour(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

namespace {
void font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}
}  // namespace

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double ax, bool bold) {
  font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - ax * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void text_vertical(cairo_t* cr, double x, double y, const std::string& s, double size) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text(cr, 0, 0.35 * size, s, size, 0.5);
  cairo_restore(cr);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold) {
  font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double nice_step(double range, double target_ticks) {
  if (!(range > 0)) return 1.0;
  const double raw = range / std::max(target_ticks, 1.0);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  if (step < 1e-4 || step >= 1e7) return fmt("%.3g", std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v);
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v);
  return buf;
}

void axes(cairo_t* cr, const Frame& f, const std::string& xlabel, const std::string& ylabel,
          const AxisStyle& st) {
  colour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_stroke(cr);
  const double xs = nice_step(f.x1 - f.x0, f.pw / (8.0 * st.tick_font));
  for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-9 * xs; x += xs) {
    const double px = f.X(x);
    cairo_move_to(cr, px, f.py0 + f.ph);
    cairo_line_to(cr, px, f.py0 + f.ph + 5);
    cairo_stroke(cr);
    if (st.x_ticks) text(cr, px, f.py0 + f.ph + 8 + st.tick_font, tick_label(x, xs), st.tick_font, 0.5);
  }
  double widest = 0.0;
  if (f.log_y) {
    const int k0 = static_cast<int>(std::ceil(std::log10(f.y0) - 1e-9));
    const int k1 = static_cast<int>(std::floor(std::log10(f.y1) + 1e-9));
    const int every = std::max(1, (k1 - k0 + 1) / std::max(2, static_cast<int>(f.ph / (2.5 * st.tick_font))) + 1);
    for (int k = k0; k <= k1; ++k) {
      for (int m = 2; m <= 9 && k < k1 + 1; ++m) {  // minor ticks
        const double v = m * std::pow(10.0, k);
        if (v > f.y1) break;
        cairo_move_to(cr, f.px0, f.Y(v));
        cairo_line_to(cr, f.px0 - 3, f.Y(v));
        cairo_stroke(cr);
      }
      const double py = f.Y(std::pow(10.0, k));
      cairo_move_to(cr, f.px0, py);
      cairo_line_to(cr, f.px0 - 6, py);
      cairo_stroke(cr);
      if ((k - k0) % every != 0) continue;
      const std::string s = k == 0 ? "1" : k == 1 ? "10" : "1e" + std::to_string(k);
      widest = std::max(widest, text_width(cr, s, st.tick_font));
      text(cr, f.px0 - 9, py + 0.35 * st.tick_font, s, st.tick_font, 1.0);
    }
  } else {
    const double ys = nice_step(f.y1 - f.y0, f.ph / (3.5 * st.tick_font));
    for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9 * ys; y += ys) {
      const double py = f.Y(y);
      cairo_move_to(cr, f.px0, py);
      cairo_line_to(cr, f.px0 - 5, py);
      cairo_stroke(cr);
      const std::string s = tick_label(y, ys);
      widest = std::max(widest, text_width(cr, s, st.tick_font));
      text(cr, f.px0 - 9, py + 0.35 * st.tick_font, s, st.tick_font, 1.0);
    }
  }
  if (st.x_label)
    text(cr, f.px0 + 0.5 * f.pw, f.py0 + f.ph + 14 + 2 * st.tick_font + 0.3 * st.label_font, xlabel,
         st.label_font, 0.5);
  if (st.y_label) text_vertical(cr, y_label_x(f, widest, st), f.py0 + 0.5 * f.ph, ylabel, st.label_font);
}

double y_label_x(const Frame& f, double widest_tick, const AxisStyle& st) {
  return f.px0 - 9 - widest_tick - 8 - 0.6 * st.label_font;
}

void clip_to(cairo_t* cr, const Frame& f) {
  cairo_save(cr);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_clip(cr);
}

Rgb viridis(double t) {
  // matplotlib's viridis at t = 0, 1/8, ..., 1.
  constexpr Rgb kAnchors[] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                              {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                              {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318},
                              {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  constexpr int n = static_cast<int>(std::size(kAnchors)) - 1;
  const double u = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * n;
  const int i = std::min(static_cast<int>(u), n - 1);
  const double a = u - i;
  const Rgb p = kAnchors[i], q = kAnchors[i + 1];
  return {p.r + a * (q.r - p.r), p.g + a * (q.g - p.g), p.b + a * (q.b - p.b)};
}

void colour_bar(cairo_t* cr, double x, double y, double w, double h, double v0, double v1,
                const std::string& label, double tick_font) {
  const int steps = std::max(2, static_cast<int>(h));
  for (int k = 0; k < steps; ++k) {
    colour(cr, viridis((k + 0.5) / steps));
    cairo_rectangle(cr, x, y + h - (k + 1) * h / steps, w, h / steps + 0.5);
    cairo_fill(cr);
  }
  colour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
  const double step = nice_step(v1 - v0, h / (5.0 * tick_font));
  double widest = 0.0;
  for (double v = std::ceil(v0 / step) * step; v <= v1 + 1e-9 * step; v += step) {
    const double py = y + h - (v - v0) / (v1 - v0) * h;
    cairo_move_to(cr, x + w, py);
    cairo_line_to(cr, x + w + 5, py);
    cairo_stroke(cr);
    const std::string s = tick_label(v, step);
    widest = std::max(widest, text_width(cr, s, tick_font));
    text(cr, x + w + 8, py + 0.35 * tick_font, s, tick_font);
  }
  text_vertical(cr, x + w + 8 + widest + 10 + 0.5 * tick_font, y + 0.5 * h, label, tick_font + 2);
}

namespace {
void symbol(cairo_t* cr, const LegendEntry& e, double sx, double yy, double font_px) {
  colour(cr, e.c);
  switch (e.kind) {
    case LegendEntry::Kind::disk:
      cairo_arc(cr, sx, yy, 0.4 * font_px, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
      break;
    case LegendEntry::Kind::patch:
      cairo_rectangle(cr, sx - 14, yy - 0.35 * font_px, 28, 0.7 * font_px);
      cairo_fill(cr);
      break;
    case LegendEntry::Kind::line:
    case LegendEntry::Kind::dashed: {
      const double dash[] = {7.0, 4.0};
      cairo_set_dash(cr, dash, e.kind == LegendEntry::Kind::dashed ? 2 : 0, 0.0);
      cairo_set_line_width(cr, e.line_width);
      cairo_move_to(cr, sx - 16, yy);
      cairo_line_to(cr, sx + 16, yy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      break;
    }
  }
}
}  // namespace

double legend_row(cairo_t* cr, double x_right, double y, const std::vector<LegendEntry>& entries,
                  double font_px) {
  const double sym = 40, gap = 22;
  double w = 0.0;
  for (const auto& e : entries) w += sym + text_width(cr, e.label, font_px) + gap;
  w -= gap;
  double x = x_right - w;
  for (const auto& e : entries) {
    symbol(cr, e, x + 16, y - 0.35 * font_px, font_px);
    colour(cr, kInk);
    text(cr, x + sym, y, e.label, font_px);
    x += sym + text_width(cr, e.label, font_px) + gap;
  }
  return w;
}

double legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
              bool anchor_right, double font_px) {
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, text_width(cr, e.label, font_px));
  w += 62;
  const double line = 1.5 * font_px, h = line * static_cast<double>(entries.size()) + 0.8 * font_px;
  const double x0 = anchor_right ? x - w : x;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, x0, y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  double yy = y + 0.4 * font_px + 0.5 * line;
  for (const auto& e : entries) {
    symbol(cr, e, x0 + 26, yy, font_px);
    colour(cr, kInk);
    text(cr, x0 + 50, yy + 0.35 * font_px, e.label, font_px);
    yy += line;
  }
  return h;
}

std::vector<int> stagger_labels(const std::vector<double>& cx, const std::vector<double>& w,
                                double gap) {
  std::vector<std::size_t> order(cx.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cx[a] < cx[b]; });
  std::vector<double> row_end;  // right edge of the last label in each row [px]
  std::vector<int> rows(cx.size(), 0);
  for (std::size_t i : order) {
    const double left = cx[i] - 0.5 * w[i];
    std::size_t r = 0;
    while (r < row_end.size() && left < row_end[r] + gap) ++r;
    if (r == row_end.size()) row_end.push_back(0.0);
    row_end[r] = cx[i] + 0.5 * w[i];
    rows[i] = static_cast<int>(r);
  }
  return rows;
}

}  // namespace runout::io::plot
