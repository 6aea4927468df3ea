#include "maps/quicklook.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/io/atomic_file.hpp"
#include "app/io/png_file.hpp"
#include "maps/error.hpp"
#include "maps/vectors.hpp"

namespace runout::maps {

namespace {

struct Rgb {
  double r, g, b;
};

// The ramp of the .qml styles (styles.cpp): yellow - orange - red - purple.
constexpr Rgb kRamp[] = {{1.0, 1.0, 0.698}, {0.996, 0.800, 0.361}, {0.992, 0.553, 0.235},
                         {0.890, 0.102, 0.110}, {0.478, 0.004, 0.467}};

Rgb ramp(double f) {
  f = std::clamp(f, 0.0, 1.0) * (std::size(kRamp) - 1);
  const auto k = std::min(static_cast<std::size_t>(f), std::size(kRamp) - 2);
  const double t = f - static_cast<double>(k);
  const Rgb& a = kRamp[k];
  const Rgb& b = kRamp[k + 1];
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// A round length (1, 2 or 5 x 10^k) near `target`.
double nice(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

}  // namespace

void write_quicklook_png(const std::filesystem::path& path, const HazardRasters& r,
                         const std::vector<double>& dem_z,
                         const std::vector<MapTransect>& transects, const QuicklookOptions& opt) {
  const Grid& g = r.grid;
  // View: the assessed cells with a 10 % margin (the whole grid when none is assessed).
  int i0 = 0, i1 = g.nx - 1, j0 = 0, j1 = g.ny - 1;
  if (r.i1 >= r.i0) {
    const int mi = std::max(2, (r.i1 - r.i0) / 10), mj = std::max(2, (r.j1 - r.j0) / 10);
    i0 = std::max(0, r.i0 - mi);
    i1 = std::min(g.nx - 1, r.i1 + mi);
    j0 = std::max(0, r.j0 - mj);
    j1 = std::min(g.ny - 1, r.j1 + mj);
  }
  const int w = i1 - i0 + 1, h = j1 - j0 + 1;
  const double wm = w * g.dx_m, hm = h * g.dy_m;
  const double s = opt.max_side_px / std::max(wm, hm);  // px per metre
  const int map_w = std::max(1, static_cast<int>(std::lround(wm * s)));
  const int map_h = std::max(1, static_cast<int>(std::lround(hm * s)));
  const int pad = 20, title_h = 40, legend_w = 250;
  const int W = pad + map_w + pad + legend_w, H = title_h + map_h + 2 * pad + 30;

  // Cell image: hillshade (azimuth 315 deg, altitude 45 deg; Horn-like central differences)
  // under the deposit ramp; not-assessed cells veiled white.
  double dmax = 0.0;
  for (std::size_t c = 0; c < g.cells(); ++c)
    if (r.intensity[c] != kClassNodata) dmax = std::max(dmax, r.deposit_depth_m[c]);
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  const int stride = cairo_image_surface_get_stride(img);
  cairo_surface_flush(img);
  unsigned char* px = cairo_image_surface_get_data(img);
  const double az = 315.0 * M_PI / 180.0, alt = 45.0 * M_PI / 180.0;
  auto z_at = [&](int i, int j) {
    i = std::clamp(i, 0, g.nx - 1);
    j = std::clamp(j, 0, g.ny - 1);
    return dem_z.empty() ? 0.0 : dem_z[g.index(i, j)];
  };
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const double zx = (z_at(i + 1, j) - z_at(i - 1, j)) / (2.0 * g.dx_m);
      const double zy = (z_at(i, j - 1) - z_at(i, j + 1)) / (2.0 * g.dy_m);  // north positive
      double shade = 0.8;
      if (std::isfinite(zx) && std::isfinite(zy)) {
        const double slope = std::atan(std::hypot(zx, zy));
        const double aspect = std::atan2(-zx, -zy);  // downslope direction, from north
        shade = std::sin(alt) * std::cos(slope) +
                std::cos(alt) * std::sin(slope) * std::cos(az - aspect);
        shade = std::clamp(0.35 + 0.65 * shade, 0.0, 1.0);
      }
      Rgb c{shade, shade, shade};
      const std::size_t k = g.index(i, j);
      if (r.intensity[k] == kClassNodata) {
        c = {0.7 + 0.3 * c.r, 0.7 + 0.3 * c.g, 0.7 + 0.3 * c.b};
      } else if (r.deposit_depth_m[k] > 0.0 && dmax > 0.0) {
        const Rgb d = ramp(r.deposit_depth_m[k] / dmax);
        c = {0.2 * c.r + 0.8 * d.r, 0.2 * c.g + 0.8 * d.g, 0.2 * c.b + 0.8 * d.b};
      }
      auto* p = reinterpret_cast<std::uint32_t*>(px + static_cast<std::size_t>(j - j0) * stride) +
                (i - i0);
      *p = (static_cast<std::uint32_t>(c.r * 255) << 16) |
           (static_cast<std::uint32_t>(c.g * 255) << 8) | static_cast<std::uint32_t>(c.b * 255);
    }
  cairo_surface_mark_dirty(img);

  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double ox = pad, oy = title_h + pad;
  const double sx = static_cast<double>(map_w) / w, sy = static_cast<double>(map_h) / h;
  cairo_save(cr);
  cairo_translate(cr, ox, oy);
  cairo_scale(cr, sx, sy);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_fill(cr);
  cairo_restore(cr);
  // Map metres to pixels.
  const double mx0 = g.x0_m + i0 * g.dx_m, my0 = g.y0_m - j0 * g.dy_m;
  auto X = [&](double x) { return ox + (x - mx0) / g.dx_m * sx; };
  auto Y = [&](double y) { return oy + (my0 - y) / g.dy_m * sy; };

  // Outlines along cell edges between cells in and out of a mask: the assessed area
  // (dashed grey) and the impact area (black).
  auto outline = [&](const std::vector<std::uint8_t>& mask) {
    auto in = [&](int i, int j) {
      return i >= 0 && j >= 0 && i < g.nx && j < g.ny && mask[g.index(i, j)];
    };
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        if (!in(i, j)) continue;
        const double xa = ox + (i - i0) * sx, ya = oy + (j - j0) * sy;
        if (!in(i - 1, j)) { cairo_move_to(cr, xa, ya); cairo_line_to(cr, xa, ya + sy); }
        if (!in(i + 1, j)) { cairo_move_to(cr, xa + sx, ya); cairo_line_to(cr, xa + sx, ya + sy); }
        if (!in(i, j - 1)) { cairo_move_to(cr, xa, ya); cairo_line_to(cr, xa + sx, ya); }
        if (!in(i, j + 1)) { cairo_move_to(cr, xa, ya + sy); cairo_line_to(cr, xa + sx, ya + sy); }
      }
    cairo_stroke(cr);
  };
  std::vector<std::uint8_t> assessed(g.cells());
  for (std::size_t c = 0; c < g.cells(); ++c) assessed[c] = r.intensity[c] != kClassNodata;
  const double dash[] = {4.0, 3.0};
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, dash, 2, 0.0);
  outline(assessed);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_set_line_width(cr, 1.5);
  outline(extent_mask(r, 0, opt.impact_threshold_m));

  // Transects with their id at the first station.
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  for (const auto& t : transects) {
    cairo_set_source_rgb(cr, 0.05, 0.25, 0.65);
    cairo_set_line_width(cr, 2.0);
    for (std::size_t k = 0; k < t.x_m.size(); ++k)
      (k ? cairo_line_to : cairo_move_to)(cr, X(t.x_m[k]), Y(t.y_m[k]));
    cairo_stroke(cr);
    if (!t.x_m.empty()) {
      cairo_move_to(cr, X(t.x_m[0]) + 4, Y(t.y_m[0]) - 4);
      cairo_show_text(cr, t.id.c_str());
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, ox, oy, map_w, map_h);
  cairo_stroke(cr);

  // Scale bar (about a fifth of the map width) and north arrow.
  const double bar_m = nice(wm / 5.0);
  const double bx = ox, by = oy + map_h + 18;
  cairo_set_line_width(cr, 3.0);
  cairo_move_to(cr, bx, by);
  cairo_line_to(cr, bx + bar_m * s, by);
  cairo_stroke(cr);
  cairo_move_to(cr, bx + bar_m * s + 6, by + 4);
  cairo_show_text(cr, (g3(bar_m) + " m").c_str());
  cairo_move_to(cr, ox + map_w - 14, oy + 26);
  cairo_set_font_size(cr, 16);
  cairo_show_text(cr, "N");
  cairo_move_to(cr, ox + map_w - 9, oy + 30);
  cairo_line_to(cr, ox + map_w - 9, oy + 50);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);

  // Title.
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, pad, 26);
  cairo_show_text(cr, opt.title.c_str());

  // Legend: deposit ramp, outline, transect, not assessed.
  const double lx = pad + map_w + pad + 10;
  double ly = oy + 10;
  cairo_set_font_size(cr, 13);
  cairo_move_to(cr, lx, ly);
  cairo_show_text(cr, "deposit depth (vertical) [m]");
  ly += 10;
  const double bar_h = 160;
  for (int k = 0; k < 160; ++k) {
    const Rgb c = ramp(1.0 - k / 159.0);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, lx, ly + k * bar_h / 160.0, 24, bar_h / 160.0 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 12);
  for (int k = 0; k <= 4; ++k) {
    cairo_move_to(cr, lx + 30, ly + bar_h * (1.0 - k / 4.0) + 4);
    cairo_show_text(cr, g3(dmax * k / 4.0).c_str());
  }
  ly += bar_h + 30;
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, lx, ly - 10, 24, 12);
  cairo_stroke(cr);
  cairo_move_to(cr, lx + 30, ly);
  cairo_show_text(cr, ("impact: h max >= " + g3(opt.impact_threshold_m) + " m").c_str());
  ly += 22;
  cairo_set_source_rgb(cr, 0.05, 0.25, 0.65);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, lx, ly - 4);
  cairo_line_to(cr, lx + 24, ly - 4);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, lx + 30, ly);
  cairo_show_text(cr, "transect");
  ly += 22;
  cairo_set_source_rgb(cr, 0.94, 0.94, 0.94);
  cairo_rectangle(cr, lx, ly - 10, 24, 12);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_rectangle(cr, lx, ly - 10, 24, 12);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, lx + 30, ly);
  cairo_show_text(cr, "not assessed (grey outline)");
  ly += 22;
  cairo_move_to(cr, lx, ly);
  cairo_show_text(cr, ("CRS " + g.crs_name + ", cell " + g3(g.dx_m) + " m").c_str());

  cairo_destroy(cr);
  cairo_surface_destroy(img);
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owned(surf, &cairo_surface_destroy);
  io::write_via_temporary(path, [&](const std::string& tmp) {
    const std::string err = io::write_png(tmp, surf);
    if (!err.empty()) throw MapError(path.string() + ": cannot write the PNG: " + err);
  });
}

}  // namespace runout::maps
