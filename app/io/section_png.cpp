#include "app/io/section_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>

#include "app/io/error.hpp"
#include "app/io/plot.hpp"
#include "app/io/png_file.hpp"

// LeakSanitizer (sanitizer builds only): fontconfig, which Cairo's text API initialises,
// keeps its configuration in process-wide caches that only FcFini() frees, and they are
// reported as leaks at exit. Any program that links this file (runout, the tests) picks up
// the suppression; other builds never call it.
extern "C" __attribute__((used, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}

namespace runout::io {

namespace {

// Shared with the run figures (app/io/plot.hpp).
using plot::colour;
using plot::fmt;
using plot::Frame;
using plot::nice_step;
using plot::Rgb;
using plot::text;
using plot::text_width;
using plot::tick_label;

// Okabe-Ito colours (distinguishable with the common colour-vision deficiencies).
Rgb zone_colour(int zone) {
  constexpr Rgb kTable[] = {{0.000, 0.447, 0.698}, {0.000, 0.620, 0.451}, {0.902, 0.624, 0.000},
                            {0.835, 0.369, 0.000}, {0.800, 0.475, 0.655}, {0.337, 0.706, 0.914},
                            {0.941, 0.894, 0.259}};
  if (zone < 1) return {0.6, 0.6, 0.6};
  return kTable[(zone - 1) % 7];
}

std::string zone_label(int zone, const std::vector<double>& breaks) {
  const std::string s = "zone " + std::to_string(zone);
  const int n = static_cast<int>(breaks.size());
  if (n == 0 || zone < 1 || zone > n + 1) return s;
  if (zone == 1) return s + " (< " + fmt("%g", breaks[0]) + "\u00b0)";
  if (zone == n + 1) return s + " (\u2265 " + fmt("%g", breaks[n - 1]) + "\u00b0)";
  return s + " (" + fmt("%g", breaks[zone - 2]) + "\u2013" + fmt("%g", breaks[zone - 1]) + "\u00b0)";
}

struct CairoDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

constexpr Rgb kGround{0.55, 0.55, 0.55};

// The section figure's own axes (smaller fonts than plot::axes, kept as they were).
void section_axes(cairo_t* cr, const Frame& f, const std::string& xlabel, const std::string& ylabel) {
  const Rgb ink{0.15, 0.15, 0.15};
  colour(cr, ink);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_stroke(cr);
  const double xs = nice_step(f.x1 - f.x0, f.pw / 110.0);
  for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-9 * xs; x += xs) {
    const double px = f.X(x);
    cairo_move_to(cr, px, f.py0 + f.ph);
    cairo_line_to(cr, px, f.py0 + f.ph + 5);
    cairo_stroke(cr);
    text(cr, px, f.py0 + f.ph + 18, tick_label(x, xs), 11, 0.5);
  }
  const double ys = nice_step(f.y1 - f.y0, f.ph / 60.0);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9 * ys; y += ys) {
    const double py = f.Y(y);
    cairo_move_to(cr, f.px0, py);
    cairo_line_to(cr, f.px0 - 5, py);
    cairo_stroke(cr);
    text(cr, f.px0 - 8, py + 4, tick_label(y, ys), 11, 1.0);
  }
  text(cr, f.px0 + 0.5 * f.pw, f.py0 + f.ph + 36, xlabel, 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, f.px0 - 50, f.py0 + 0.5 * f.ph);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text(cr, 0, 0, ylabel, 12, 0.5);
  cairo_restore(cr);
}

void wall_path(cairo_t* cr, const Frame& f, const SlopeData& s, int k) {
  for (int v = s.first_vertex[k]; v < s.first_vertex[k + 1]; ++v) {
    if (v == s.first_vertex[k])
      cairo_move_to(cr, f.X(s.wall_x[v]), f.Y(s.wall_y[v]));
    else
      cairo_line_to(cr, f.X(s.wall_x[v]), f.Y(s.wall_y[v]));
  }
}

// Disks and walls inside the frame. `outline`: a thin darker rim on each disk, so that
// neighbours can be told apart where they are large enough.
void content(cairo_t* cr, const Frame& f, const SlopeData& s, bool outline) {
  cairo_save(cr);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_clip(cr);
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    const double r = s.radius[i];
    if (s.x[i] + r < f.x0 || s.x[i] - r > f.x1 || s.y[i] + r < f.y0 || s.y[i] - r > f.y1) continue;
    const double rx = std::max(r * f.sx(), 0.8), ry = std::max(r * f.sy(), 0.8);
    cairo_save(cr);
    cairo_translate(cr, f.X(s.x[i]), f.Y(s.y[i]));
    cairo_scale(cr, rx, ry);
    cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * std::numbers::pi);
    cairo_restore(cr);
    const Rgb c = zone_colour(s.zone[i]);
    colour(cr, c);
    if (outline) {
      cairo_fill_preserve(cr);
      colour(cr, {0.5 * c.r, 0.5 * c.g, 0.5 * c.b});
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  // Ground surface under the walls: it coincides with the terrain wall outside the body.
  for (std::size_t v = 0; v < s.ground_x.size(); ++v) {
    if (v == 0)
      cairo_move_to(cr, f.X(s.ground_x[v]), f.Y(s.ground_y[v]));
    else
      cairo_line_to(cr, f.X(s.ground_x[v]), f.Y(s.ground_y[v]));
  }
  colour(cr, kGround);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
  for (int k = 0; k < s.polyline_count(); ++k) {
    const bool terrain = s.wall_kind[k] == "terrain";
    wall_path(cr, f, s, k);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, terrain ? 1.6 : 1.4);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, terrain ? 0 : 2, 0.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  cairo_restore(cr);
}

struct Detail {
  std::string what;  ///< "zone 4 (>= 35 deg)", "toe step", "head scarp"
  double xc = 0.0, yc = 0.0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median elevation of the disks (of those in `idx`, or all) within side/4 of station xc.
double centre_elevation(const SlopeData& s, const std::vector<std::size_t>& idx, double xc,
                        double side) {
  std::vector<double> ys;
  for (std::size_t i : idx)
    if (std::abs(s.x[i] - xc) <= 0.25 * side) ys.push_back(s.y[i]);
  if (ys.empty()) {
    std::size_t best = idx.front();
    for (std::size_t i : idx)
      if (std::abs(s.x[i] - xc) < std::abs(s.x[best] - xc)) best = i;
    return s.y[best];
  }
  return median(ys);
}

// Detail windows: one per zone, at the median station of its disks; then, while there is
// room, the toe step and the head scarp of the soil body (where the disks meet the vertical
// steps of the terrain wall). In station order.
std::vector<Detail> pick_details(const SlopeData& s, double side, int max_details) {
  if (s.particle_count() == 0 || max_details <= 0) return {};
  std::map<int, std::vector<std::size_t>> by_zone;
  for (std::size_t i = 0; i < s.particle_count(); ++i) by_zone[s.zone[i]].push_back(i);
  std::vector<Detail> out;
  for (const auto& [zone, idx] : by_zone) {
    std::vector<double> xs;
    for (std::size_t i : idx) xs.push_back(s.x[i]);
    Detail d;
    d.what = zone_label(zone, s.provenance.zone_breaks_deg);
    d.xc = median(xs);
    d.yc = centre_elevation(s, idx, d.xc, side);
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const Detail& a, const Detail& b) { return a.xc < b.xc; });
  if (static_cast<int>(out.size()) > max_details) out.resize(static_cast<std::size_t>(max_details));
  std::vector<std::size_t> all(s.particle_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const SlopeProvenance& p = s.provenance;
  if (p.x_end_m > p.x_begin_m) {
    if (static_cast<int>(out.size()) < max_details) {
      const double xc = p.x_end_m - 0.3 * side;
      out.push_back({"toe step", xc, centre_elevation(s, all, xc, side)});
    }
    if (static_cast<int>(out.size()) < max_details) {
      const double xc = p.x_begin_m + 0.3 * side;
      out.push_back({"head scarp", xc, centre_elevation(s, all, xc, side)});
    }
  }
  std::sort(out.begin(), out.end(), [](const Detail& a, const Detail& b) { return a.xc < b.xc; });
  return out;
}

void legend(cairo_t* cr, const Frame& f, const SlopeData& s, bool right,
            const std::vector<int>& zones) {
  const std::vector<double>& breaks = s.provenance.zone_breaks_deg;
  std::vector<std::string> labels;
  for (int z : zones) labels.push_back(zone_label(z, breaks));
  labels.emplace_back("terrain wall (ground, scarp, soil base)");
  labels.emplace_back("domain-end walls");
  labels.emplace_back("ground surface (simplified)");
  labels.emplace_back("detail window (below)");
  double w = 0.0;
  for (const auto& l : labels) w = std::max(w, text_width(cr, l, 12));
  w += 46;
  const double line = 19, h = line * static_cast<double>(labels.size()) + 30;
  const double x = right ? f.px0 + f.pw - w - 12 : f.px0 + 12, y = f.py0 + 12;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, x + 10, y + 18, "disks by zone (ground inclination)", 12, 0.0, true);
  double yy = y + 18 + line;
  for (std::size_t k = 0; k < labels.size(); ++k, yy += line) {
    const double sx = x + 20, sy = yy - 4;
    if (k < zones.size()) {
      colour(cr, zone_colour(zones[k]));
      cairo_arc(cr, sx, sy, 6, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    } else {
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      const std::size_t j = k - zones.size();
      if (j == 2) colour(cr, kGround);
      if (j == 3) {
        cairo_set_line_width(cr, 1.2);
        cairo_rectangle(cr, sx - 8, sy - 5, 16, 10);
      } else {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, j == 1 ? 2 : 0, 0.0);
        cairo_set_line_width(cr, 1.6);
        cairo_move_to(cr, sx - 10, sy);
        cairo_line_to(cr, sx + 10, sy);
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x + 36, yy, labels[k], 12);
  }
}

std::string file_name(const std::string& p) {
  const std::string n = std::filesystem::path(p).filename().string();
  return n.empty() ? p : n;
}

}  // namespace

void write_section_png(const std::filesystem::path& path, const SlopeData& s,
                       const FigureOptions& opt) {
  check_consistent(s, path.string());
  if (opt.width_px < 400 || opt.width_px > 20000)
    throw IoError(path.string() + ": figure width " + std::to_string(opt.width_px) +
                  " px; need 400-20000");
  const SlopeProvenance& pv = s.provenance;

  // Data range of the whole section.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, r_max = 0.0;
  for (std::size_t v = 0; v < s.wall_x.size(); ++v) {
    x0 = std::min(x0, s.wall_x[v]);
    x1 = std::max(x1, s.wall_x[v]);
    y0 = std::min(y0, s.wall_y[v]);
    y1 = std::max(y1, s.wall_y[v]);
  }
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    x0 = std::min(x0, s.x[i] - s.radius[i]);
    x1 = std::max(x1, s.x[i] + s.radius[i]);
    y0 = std::min(y0, s.y[i] - s.radius[i]);
    y1 = std::max(y1, s.y[i] + s.radius[i]);
    r_max = std::max(r_max, s.radius[i]);
  }
  if (!(x1 > x0)) {
    x0 = 0.0;
    x1 = 1.0;
  }
  if (!(y1 > y0)) {
    y0 = 0.0;
    y1 = 1.0;
  }
  const double padx = 0.02 * (x1 - x0), pady = 0.04 * (y1 - y0);

  const double W = opt.width_px, L = 84, R = 24, plot_w = W - L - R;
  Frame ov;
  ov.px0 = L;
  ov.pw = plot_w;
  ov.x0 = x0 - padx;
  ov.x1 = x1 + padx;
  ov.y0 = y0 - pady;
  ov.y1 = y1 + pady;
  const double true_h = plot_w * (ov.y1 - ov.y0) / (ov.x1 - ov.x0);
  ov.ph = std::clamp(true_h, static_cast<double>(opt.min_overview_px),
                     static_cast<double>(opt.max_overview_px));
  const double exaggeration = ov.ph / true_h;

  const double side = opt.detail_side_m > 0.0 ? opt.detail_side_m : std::max(6.0, 24.0 * r_max);
  const std::vector<Detail> details = pick_details(s, side, std::max(opt.max_details, 0));
  const int nd = static_cast<int>(details.size());
  const double gap = 70;
  const double side_px = nd > 0 ? std::min(480.0, (plot_w - (nd - 1) * gap) / nd) : 0.0;

  const double title_h = 70;
  ov.py0 = title_h + 26;
  const double details_top = ov.py0 + ov.ph + 48 + 40;
  const double H = std::ceil(nd > 0 ? details_top + 26 + side_px + 48 + 40 : ov.py0 + ov.ph + 48 + 40);

  std::unique_ptr<cairo_surface_t, CairoDeleter> surface(cairo_image_surface_create(
      CAIRO_FORMAT_ARGB32, opt.width_px, static_cast<int>(H)));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw IoError(path.string() + ": cannot create a " + std::to_string(opt.width_px) + " x " +
                  std::to_string(static_cast<int>(H)) + " px image: " +
                  cairo_status_to_string(cairo_surface_status(surface.get())));
  std::unique_ptr<cairo_t, CairoDeleter> ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Titles.
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  text(cr, L, 28, opt.title.empty() ? "Packed slope: " + file_name(pv.profile) : opt.title, 19, 0.0,
       true);
  std::string sub = std::to_string(s.particle_count()) + " disks, radius " +
                    fmt("%.3g", pv.r_min_m) + "\u2013" + fmt("%.3g", pv.r_max_m) +
                    " m, porosity " + fmt("%.3f", pv.porosity) + " (target " +
                    fmt("%.3g", pv.target_porosity) + "), seed " + std::to_string(pv.seed) +
                    "; soil body x = " + fmt("%g", pv.x_begin_m) + "\u2013" +
                    fmt("%g", pv.x_end_m) + " m, " + fmt("%g", pv.soil_thickness_m) +
                    " m vertical; positions " + (pv.settled ? "after settling" : "as packed");
  text(cr, L, 52, sub, 13);

  const bool true_scale = std::abs(exaggeration - 1.0) < 1e-3;
  text(cr, L, ov.py0 - 8,
       "Whole section, " + (true_scale ? std::string("true scale (1:1)")
                                       : "vertical exaggeration " + fmt("%.2g", exaggeration) +
                                             "\u00d7 (disks drawn as ellipses)"),
       13, 0.0, true);
  content(cr, ov, s, false);
  // Detail windows on the overview.
  for (int k = 0; k < nd; ++k) {
    const Detail& d = details[k];
    const double ax = ov.X(d.xc - 0.5 * side), bx = ov.X(d.xc + 0.5 * side);
    const double ay = ov.Y(d.yc + 0.5 * side), by = ov.Y(d.yc - 0.5 * side);
    const double cx = 0.5 * (ax + bx), cy = 0.5 * (ay + by);
    const double hw = std::max(0.5 * (bx - ax), 5.0), hh = std::max(0.5 * (by - ay), 5.0);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 1.2);
    cairo_rectangle(cr, cx - hw, cy - hh, 2 * hw, 2 * hh);
    cairo_stroke(cr);
    text(cr, cx, cy - hh - 4, std::string(1, static_cast<char>('a' + k)), 13, 0.5, true);
  }
  // Legend in the upper corner away from the high ground.
  double left_top = -INFINITY, right_top = -INFINITY;
  for (std::size_t v = 0; v < s.wall_x.size(); ++v) {
    if (s.wall_x[v] < ov.x0 + 0.33 * (ov.x1 - ov.x0)) left_top = std::max(left_top, s.wall_y[v]);
    if (s.wall_x[v] > ov.x0 + 0.67 * (ov.x1 - ov.x0)) right_top = std::max(right_top, s.wall_y[v]);
  }
  std::vector<int> zones;
  for (int z : s.zone)
    if (std::find(zones.begin(), zones.end(), z) == zones.end()) zones.push_back(z);
  std::sort(zones.begin(), zones.end());
  legend(cr, ov, s, left_top >= right_top, zones);
  section_axes(cr, ov, "station x along the profile [m]", "elevation [m]");

  // True-scale details.
  for (int k = 0; k < nd; ++k) {
    const Detail& d = details[k];
    Frame f;
    f.px0 = L + k * (side_px + gap);
    f.py0 = details_top + 26;
    f.pw = f.ph = side_px;
    f.x0 = d.xc - 0.5 * side;
    f.x1 = d.xc + 0.5 * side;
    f.y0 = d.yc - 0.5 * side;
    f.y1 = d.yc + 0.5 * side;
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    text(cr, f.px0, f.py0 - 8,
         std::string(1, static_cast<char>('a' + k)) + ": " + d.what + ", x \u2248 " +
             fmt("%.0f", d.xc) + " m, true scale",
         12, 0.0, true);
    content(cr, f, s, true);
    section_axes(cr, f, "station [m]", "elevation [m]");
  }

  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  text(cr, L, H - 14,
       "Coordinates of the cross-section plane (station, elevation in m), not map coordinates. "
       "Zones: 1 + number of inclination breaks \u2264 the ground inclination above the disk. " +
           pv.created_by,
       11);

  write_png_file(path, surface.get());
}

}  // namespace runout::io
