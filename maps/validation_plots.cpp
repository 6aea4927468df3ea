#include "maps/validation_plots.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "app/io/error.hpp"
#include "app/io/plot.hpp"

namespace runout::maps {

namespace {

struct CairoDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Surface = std::unique_ptr<cairo_surface_t, CairoDeleter>;

using io::plot::fmt;  // the shared Cairo helpers (app/io/plot.hpp)
using io::plot::nice_step;
using io::plot::Rgb;
using io::plot::text;

// Okabe-Ito colours (distinguishable with the common colour-vision deficiencies).
constexpr Rgb kTpColour{0.000, 0.620, 0.451};   // bluish green
constexpr Rgb kFpColour{0.902, 0.624, 0.000};   // orange
constexpr Rgb kFnColour{0.000, 0.447, 0.698};   // blue
constexpr Rgb kTnColour{0.85, 0.85, 0.85};
constexpr Rgb kOutColour{0.97, 0.97, 0.97};
constexpr Rgb kNaColour{0.55, 0.55, 0.55};  // mid grey: stands out from 'neither'

Surface make_surface(const std::filesystem::path& path, int w, int h) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw io::IoError(path.string() + ": cannot create a " + std::to_string(w) + " x " +
                      std::to_string(h) + " px image: " +
                      cairo_status_to_string(cairo_surface_status(s.get())));
  return s;
}

}  // namespace

void write_depth_scatter_png(const std::filesystem::path& path, const ValidationReport& r) {
  const int W = 760, H = 720;
  const double L = 90, T = 90, P = 560;  // plot left, top, side [px]
  double vmax = 0;
  for (const auto& p : r.points) {
    vmax = std::max({vmax, p.observed_m, p.simulated_m, p.observed_max_m.value_or(0.0)});
  }
  vmax = vmax > 0 ? vmax * 1.15 : 1.0;
  const double step = nice_step(vmax, 6);
  vmax = std::ceil(vmax / step) * step;
  const auto X = [&](double v) { return L + v / vmax * P; };
  const auto Y = [&](double v) { return T + P - v / vmax * P; };

  const io::plot::Canvas canvas(W, H, path.string());  // white, written atomically
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  text(cr, L, 32, "Deposit depth at survey points: observed vs simulated", 17, 0, true);
  std::string sub = "n = " + std::to_string(r.depth ? r.depth->n : 0);
  if (r.depth)
    sub += ", bias " + fmt("%.2f", r.depth->bias_m) + " m, MAE " + fmt("%.2f", r.depth->mae_m) +
           " m, RMSE " + fmt("%.2f", r.depth->rmse_m) + " m";
  text(cr, L, 56, sub, 13);
  text(cr, L, 74, "simulated = " + r.options.deposit_raster + " cell holding the point", 11);

  // Axes and grid.
  cairo_set_line_width(cr, 1.0);
  for (double v = 0; v <= vmax + 1e-9; v += step) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(v), T);
    cairo_line_to(cr, X(v), T + P);
    cairo_move_to(cr, L, Y(v));
    cairo_line_to(cr, L + P, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    text(cr, X(v), T + P + 18, fmt("%g", v), 11, 0.5);
    text(cr, L - 8, Y(v) + 4, fmt("%g", v), 11, 1.0);
  }
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_rectangle(cr, L, T, P, P);
  cairo_stroke(cr);
  text(cr, L + 0.5 * P, T + P + 42, "observed deposit depth [m]", 13, 0.5);
  cairo_save(cr);
  cairo_translate(cr, L - 50, T + 0.5 * P);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text(cr, 0, 0, "simulated deposit depth [m]", 13, 0.5);
  cairo_restore(cr);
  // 1:1 line.
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, X(0), Y(0));
  cairo_line_to(cr, X(vmax), Y(vmax));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  text(cr, X(0.92 * vmax), Y(0.92 * vmax) - 8, "1:1", 11, 1.0);
  // Legend, in the bottom right or the top left (off the 1:1 line), whichever covers fewer
  // points, their bars and their labels: a missed deposit (simulated 0) lies along the bottom.
  const bool labels = r.points.size() <= 12;
  constexpr double kLegW = 185, kLegH = 55;
  auto covered = [&](double bx, double by) {
    int k = 0;
    for (const auto& p : r.points) {
      const double px = X(p.observed_m), py = Y(p.simulated_m);
      const double x0 = X(p.observed_min_m.value_or(p.observed_m)) - 6;
      const double x1 = std::max(X(p.observed_max_m.value_or(p.observed_m)) + 6,
                                 labels ? px + 8 + io::plot::text_width(cr, p.name, 11) : px + 6);
      const double y0 = labels ? py - 20 : py - 6, y1 = py + 6;
      k += x1 > bx && x0 < bx + kLegW && y1 > by && y0 < by + kLegH;
    }
    return k;
  };
  const double brx = L + P - kLegW, bry = T + P - kLegH, tlx = L, tly = T + 10;
  const bool top_left = covered(tlx, tly) < covered(brx, bry);
  const double lx = top_left ? tlx : brx, ly = top_left ? tly : bry;
  cairo_set_source_rgb(cr, kFpColour.r, kFpColour.g, kFpColour.b);
  cairo_arc(cr, lx + 15, ly + 15, 5.5, 0, 2 * std::numbers::pi);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, kFnColour.r, kFnColour.g, kFnColour.b);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, lx + 5, ly + 37);
  cairo_line_to(cr, lx + 25, ly + 37);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, lx + 35, ly + 19, "survey point", 11);
  text(cr, lx + 35, ly + 41, "observed range", 11);
  // Points, with the observed range as a bar.
  for (const auto& p : r.points) {
    if (p.observed_min_m) {
      cairo_set_source_rgb(cr, kFnColour.r, kFnColour.g, kFnColour.b);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, X(*p.observed_min_m), Y(p.simulated_m));
      cairo_line_to(cr, X(*p.observed_max_m), Y(p.simulated_m));
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, kFpColour.r, kFpColour.g, kFpColour.b);
    cairo_arc(cr, X(p.observed_m), Y(p.simulated_m), 5.5, 0, 2 * std::numbers::pi);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    if (labels) text(cr, X(p.observed_m) + 8, Y(p.simulated_m) - 8, p.name, 11);
  }
  canvas.write(path);
}

void write_confusion_png(const std::filesystem::path& path, const ExtentResult& e) {
  // The map at a whole number of pixels per cell when the grid is small, scaled down
  // (nearest) when it is large; cells keep their aspect.
  const double max_side = 720;
  const double sx = e.cell_x_m, sy = e.cell_y_m;
  const double wm = e.nx * sx, hm = e.ny * sy;
  double scale = max_side / std::max(wm, hm);  // px per metre
  const double mw = wm * scale, mh = hm * scale;
  const double L = 80, T = 100, legend_w = 330;
  const int W = static_cast<int>(L + mw + 40 + legend_w), H = static_cast<int>(T + mh + 70);

  // One image pixel per cell.
  Surface cells = make_surface(path, e.nx, e.ny);
  cairo_surface_flush(cells.get());
  unsigned char* data = cairo_image_surface_get_data(cells.get());
  const int stride = cairo_image_surface_get_stride(cells.get());
  for (int j = 0; j < e.ny; ++j) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    for (int i = 0; i < e.nx; ++i) {
      Rgb c = kNaColour;
      switch (e.classes[static_cast<std::size_t>(j) * e.nx + i]) {
        case kTp: c = kTpColour; break;
        case kFp: c = kFpColour; break;
        case kFn: c = kFnColour; break;
        case kTn: c = kTnColour; break;
        case kOutside: c = kOutColour; break;
        default: break;
      }
      const auto b = [](double v) { return static_cast<std::uint32_t>(std::lround(v * 255.0)); };
      row[i] = 0xff000000u | (b(c.r) << 16) | (b(c.g) << 8) | b(c.b);
    }
  }
  cairo_surface_mark_dirty(cells.get());

  const io::plot::Canvas canvas(W, H, path.string());  // white, written atomically
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_translate(cr, L, T);
  cairo_scale(cr, mw / e.nx, mh / e.ny);
  cairo_set_source_surface(cr, cells.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, e.nx, e.ny);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, L, T, mw, mh);
  cairo_stroke(cr);
  // Axis ticks in map coordinates.
  const double x0 = e.gt[0], y1 = e.gt[3];
  const double xs = nice_step(wm, 5), ys = nice_step(hm, 5);
  for (double x = std::ceil(x0 / xs) * xs; x <= x0 + wm + 1e-9; x += xs) {
    const double px = L + (x - x0) * scale;
    cairo_move_to(cr, px, T + mh);
    cairo_line_to(cr, px, T + mh + 5);
    cairo_stroke(cr);
    text(cr, px, T + mh + 18, fmt("%.0f", x), 10, 0.5);
  }
  for (double y = std::ceil((y1 - hm) / ys) * ys; y <= y1 + 1e-9; y += ys) {
    const double py = T + (y1 - y) * scale;
    cairo_move_to(cr, L, py);
    cairo_line_to(cr, L - 5, py);
    cairo_stroke(cr);
    cairo_save(cr);
    cairo_translate(cr, L - 8, py);
    cairo_rotate(cr, -0.5 * std::numbers::pi);
    text(cr, 0, 0, fmt("%.0f", y), 10, 0.5);
    cairo_restore(cr);
  }
  text(cr, L + 0.5 * mw, T + mh + 40, "x (easting) [m]", 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, L - 30, T + 0.5 * mh);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text(cr, 0, 0, "y (northing) [m]", 12, 0.5);
  cairo_restore(cr);

  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  text(cr, L, 32, "Confusion map: simulated vs observed " + e.kind, 17, 0, true);
  text(cr, L, 56,
       std::string(e.kind == "deposit" ? "deposit depth" : "max flow height") + " \u2265 " +
           fmt("%g", e.threshold_m) + " m; grid " + std::to_string(e.nx) + " \u00d7 " +
           std::to_string(e.ny) + " cells of " + fmt("%g", sx) + " \u00d7 " + fmt("%g", sy) + " m",
       13);
  text(cr, L, 76, std::filesystem::path(e.raster).filename().string(), 11);

  // Legend.
  const double lx = L + mw + 40;
  double ly = T + 10;
  const auto entry = [&](Rgb c, const std::string& s) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, lx, ly - 12, 16, 16);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_stroke(cr);
    text(cr, lx + 24, ly + 1, s, 12);
    ly += 24;
  };
  const auto& c = e.confusion;
  entry(kTpColour, "TP (both): " + std::to_string(c.tp));
  entry(kFpColour, "FP (simulated only): " + std::to_string(c.fp));
  entry(kFnColour, "FN (observed only): " + std::to_string(c.fn));
  if (e.tn_rule == TnRule::RAvaflow)
    entry(kOutColour, "neither (TN by formula): TN = " + std::to_string(c.tn));
  else {
    entry(kTnColour, "TN (counted): " + std::to_string(c.tn));
    if (e.tn_rule == TnRule::Buffer) entry(kOutColour, "neither, outside the TN buffer");
  }
  entry(kNaColour, "not assessed (nodata)");
  ly += 10;
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  const std::string rule = e.tn_rule == TnRule::RAvaflow ? "TN = 5(TP+FN) \u2212 FP (r.avaflow)"
                           : e.tn_rule == TnRule::Buffer
                               ? "TN within " + fmt("%g", e.tn_buffer_m) + " m of either extent"
                               : "TN = all assessed cells neither";
  text(cr, lx, ly, rule, 12);
  ly += 28;
  const auto& s = e.scores;
  for (const auto& [k, v] : {std::pair{"CSI", s.csi}, {"HSS", s.hss}, {"AUROC", s.auroc},
                             {"D2PC", s.d2pc}, {"FoC", s.foc}}) {
    text(cr, lx, ly, std::string(k) + " = " + fmt("%.3f", v), 13);
    ly += 20;
  }
  canvas.write(path);
}

}  // namespace runout::maps
