#include "app/calibrate/plots.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "app/io/plot.hpp"

namespace runout::calibrate {

namespace {

// The shared Cairo helpers (app/io/plot.hpp); the frame and axes here carry a title.
using io::plot::colour;
using io::plot::fmt;
using io::plot::nice_step;
using io::plot::Rgb;
using io::plot::text;
using io::plot::tick_label;

// Okabe-Ito colours, as app/io/section_png.cpp (distinguishable with colour-vision deficiencies).
Rgb test_colour(std::size_t k) {
  constexpr Rgb kTable[] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                            {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914}};
  return kTable[k % 6];
}

struct Frame {
  double px0 = 0, py0 = 0, pw = 1, ph = 1;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  [[nodiscard]] double X(double x) const { return px0 + (x - x0) * pw / (x1 - x0); }
  [[nodiscard]] double Y(double y) const { return py0 + (y1 - y) * ph / (y1 - y0); }
};

void axes(cairo_t* cr, const Frame& f, const std::string& xlabel, const std::string& ylabel,
          const std::string& title) {
  colour(cr, {0.15, 0.15, 0.15});
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_stroke(cr);
  const double xs = nice_step(f.x1 - f.x0, f.pw / 90.0);
  for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-9 * xs; x += xs) {
    cairo_move_to(cr, f.X(x), f.py0 + f.ph);
    cairo_line_to(cr, f.X(x), f.py0 + f.ph + 5);
    cairo_stroke(cr);
    text(cr, f.X(x), f.py0 + f.ph + 18, tick_label(x, xs), 11, 0.5);
  }
  const double ys = nice_step(f.y1 - f.y0, f.ph / 55.0);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9 * ys; y += ys) {
    cairo_move_to(cr, f.px0, f.Y(y));
    cairo_line_to(cr, f.px0 - 5, f.Y(y));
    cairo_stroke(cr);
    text(cr, f.px0 - 8, f.Y(y) + 4, tick_label(y, ys), 11, 1.0);
  }
  if (f.y0 < 0.0 && f.y1 > 0.0) {  // zero line
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_move_to(cr, f.px0, f.Y(0.0));
    cairo_line_to(cr, f.px0 + f.pw, f.Y(0.0));
    cairo_stroke(cr);
    colour(cr, {0.15, 0.15, 0.15});
  }
  text(cr, f.px0 + 0.5 * f.pw, f.py0 + f.ph + 38, xlabel, 12, 0.5);
  text(cr, f.px0, f.py0 - 10, title, 13, 0.0, true);
  cairo_save(cr);
  cairo_translate(cr, f.px0 - 52, f.py0 + 0.5 * f.ph);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text(cr, 0, 0, ylabel, 12, 0.5);
  cairo_restore(cr);
}

template <class F>
void curve(cairo_t* cr, const Frame& f, const std::vector<CurvePoint>& c, F&& y, Rgb col) {
  cairo_save(cr);
  cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
  cairo_clip(cr);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double px = f.X(100.0 * c[i].axial_strain), py = f.Y(y(c[i]));
    if (i == 0) cairo_move_to(cr, px, py);
    else cairo_line_to(cr, px, py);
  }
  colour(cr, col);
  cairo_set_line_width(cr, 1.6);
  cairo_stroke(cr);
  cairo_restore(cr);
}

std::string legend_label(const BiaxialResult& t) {
  return "\u03c3\u2083 = " + fmt("%.0f", t.sigma3_target_pa / 1e3) + " kPa";
}

// The legend in the corner of the frame where its box covers the fewest points of the
// curves (y of a curve point: y_of), the top left on a tie.
template <class F>
void legend(cairo_t* cr, const Frame& f, const std::vector<BiaxialResult>& tests, F&& y_of) {
  constexpr double kFont = 11, kRow = 16, kPad = 10, kSwatch = 26;
  double wtext = 0.0;
  for (const auto& t : tests) wtext = std::max(wtext, io::plot::text_width(cr, legend_label(t), kFont));
  const double w = kPad + kSwatch + wtext + kPad, h = kRow * static_cast<double>(tests.size()) + 8;
  std::array<int, 4> covered{};  // top left, top right, bottom left, bottom right
  for (const auto& t : tests)
    for (const auto& c : t.curve) {
      const double px = f.X(100.0 * c.axial_strain), py = f.Y(y_of(c));
      const bool left = px < f.px0 + w, right = px > f.px0 + f.pw - w;
      const bool top = py < f.py0 + h, bottom = py > f.py0 + f.ph - h;
      covered[0] += left && top;
      covered[1] += right && top;
      covered[2] += left && bottom;
      covered[3] += right && bottom;
    }
  const auto corner = std::min_element(covered.begin(), covered.end()) - covered.begin();
  const double x = corner % 2 == 0 ? f.px0 + kPad : f.px0 + f.pw - w + kPad;
  double y = corner < 2 ? f.py0 + 18 : f.py0 + f.ph - 12 - kRow * static_cast<double>(tests.size() - 1);
  for (std::size_t k = 0; k < tests.size(); ++k, y += kRow) {
    colour(cr, test_colour(k));
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x, y - 4);
    cairo_line_to(cr, x + 20, y - 4);
    cairo_stroke(cr);
    colour(cr, {0.15, 0.15, 0.15});
    text(cr, x + kSwatch, y, legend_label(tests[k]), kFont);
  }
}

}  // namespace

void write_calibration_png(const std::filesystem::path& path, const std::string& title,
                           const std::vector<BiaxialResult>& tests, const MohrCoulombFit& fit,
                           const PlotTargets& target) {
  constexpr int kW = 1650, kH = 560;
  const io::plot::Canvas canvas(kW, kH, path.string());  // white, written atomically
  cairo_t* cr = canvas.cr();
  colour(cr, {0.1, 0.1, 0.1});
  text(cr, 20, 28, title, 15, 0.0, true);

  double emax = 0.0, qmax = 0.0, vmin = 0.0, vmax = 0.0, smax = 0.0;
  for (const auto& t : tests) {
    for (const auto& c : t.curve) {
      emax = std::max(emax, 100.0 * c.axial_strain);
      qmax = std::max(qmax, c.q_pa / 1e3);
      vmin = std::min(vmin, 100.0 * c.volumetric_strain);
      vmax = std::max(vmax, 100.0 * c.volumetric_strain);
    }
    smax = std::max(smax, t.peak_sigma1_pa / 1e3);
  }
  if (emax <= 0.0) emax = 1.0;
  if (qmax <= 0.0) qmax = 1.0;
  if (vmax - vmin <= 0.0) vmax = vmin + 1.0;

  // (a) deviator stress vs axial strain, peaks marked.
  Frame a{80, 70, 440, 400, 0.0, emax, 0.0, 1.1 * qmax};
  axes(cr, a, "axial strain [%]", "deviator stress q = \u03c3\u2081 \u2212 \u03c3\u2083 [kPa]",
       "(a) deviator stress");
  for (std::size_t k = 0; k < tests.size(); ++k) {
    curve(cr, a, tests[k].curve, [](const CurvePoint& c) { return c.q_pa / 1e3; }, test_colour(k));
    colour(cr, test_colour(k));
    cairo_arc(cr, a.X(100.0 * tests[k].peak_axial_strain), a.Y(tests[k].peak_q_pa / 1e3), 4.0, 0,
              2 * std::numbers::pi);
    cairo_fill(cr);
  }
  legend(cr, a, tests, [](const CurvePoint& c) { return c.q_pa / 1e3; });

  // (b) volumetric strain vs axial strain (compression positive, dilation negative).
  const double pad = 0.08 * (vmax - vmin);
  Frame b{630, 70, 440, 400, 0.0, emax, vmin - pad, vmax + pad};
  axes(cr, b, "axial strain [%]", "volumetric strain [%] (+ compression)", "(b) volumetric strain");
  for (std::size_t k = 0; k < tests.size(); ++k)
    curve(cr, b, tests[k].curve, [](const CurvePoint& c) { return 100.0 * c.volumetric_strain; },
          test_colour(k));
  legend(cr, b, tests, [](const CurvePoint& c) { return 100.0 * c.volumetric_strain; });

  // (c) Mohr circles at the peaks, the fitted envelope and the target one; equal scales.
  const double xr = std::max(1.05 * smax, 1.0);
  Frame c{1180, 70, 440, 400, 0.0, xr, 0.0, xr * 400.0 / 440.0};
  axes(cr, c, "normal stress \u03c3 [kPa]", "shear stress \u03c4 [kPa]", "(c) Mohr-Coulomb");
  cairo_save(cr);
  cairo_rectangle(cr, c.px0, c.py0, c.pw, c.ph);
  cairo_clip(cr);
  const double scale = c.pw / (c.x1 - c.x0);
  for (std::size_t k = 0; k < tests.size(); ++k) {
    const double s1 = tests[k].peak_sigma1_pa / 1e3, s3 = tests[k].peak_sigma3_pa / 1e3;
    cairo_new_sub_path(cr);
    cairo_arc_negative(cr, c.X(0.5 * (s1 + s3)), c.Y(0.0), 0.5 * (s1 - s3) * scale, 0.0,
                       std::numbers::pi);
    colour(cr, test_colour(k));
    cairo_set_line_width(cr, 1.6);
    cairo_stroke(cr);
  }
  auto envelope = [&](double c_kpa, double phi_deg, Rgb col, bool dashed) {
    const double t = std::tan(phi_deg * std::numbers::pi / 180.0);
    cairo_move_to(cr, c.X(0.0), c.Y(c_kpa));
    cairo_line_to(cr, c.X(xr), c.Y(c_kpa + t * xr));
    colour(cr, col);
    cairo_set_line_width(cr, 1.4);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, dashed ? 2 : 0, 0.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  };
  envelope(target.c_pa / 1e3, target.phi_deg, {0.45, 0.45, 0.45}, true);
  if (fit.c_pa && fit.phi_deg) envelope(*fit.c_pa / 1e3, *fit.phi_deg, {0.1, 0.1, 0.1}, false);
  cairo_restore(cr);
  colour(cr, {0.1, 0.1, 0.1});
  const std::string fitted =
      fit.c_pa && fit.phi_deg
          ? "fit: c = " + fmt("%.1f", *fit.c_pa / 1e3) + " kPa, \u03c6 = " + fmt("%.1f", *fit.phi_deg) + "\u00b0"
          : "fit: c and \u03c6 not separable";
  text(cr, c.px0 + 10, c.py0 + 20, fitted, 11);
  colour(cr, {0.45, 0.45, 0.45});
  text(cr, c.px0 + 10, c.py0 + 36,
       "target (dashed): c = " + fmt("%.1f", target.c_pa / 1e3) + " kPa, \u03c6 = " +
           fmt("%.1f", target.phi_deg) + "\u00b0", 11);

  canvas.write(path);
}

}  // namespace runout::calibrate
