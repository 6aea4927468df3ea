// speed_vs_error.png: wall time of each variant (x, log scale when it spans more than a
// factor of 10) against the error of each compared output divided by its tolerance (y), so
// that outputs in metres and seconds share one axis and the tolerance is the line y = 1.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "app/io/plot.hpp"
#include "app/study/study.hpp"

namespace runout::study {

namespace plot = io::plot;

namespace {

// Okabe-Ito colours (distinguishable with colour-blindness), then greys.
const plot::Rgb kPalette[] = {{0.00, 0.45, 0.70}, {0.90, 0.62, 0.00}, {0.00, 0.62, 0.45},
                              {0.80, 0.40, 0.00}, {0.34, 0.71, 0.91}, {0.80, 0.47, 0.65},
                              {0.94, 0.89, 0.26}, {0.00, 0.00, 0.00}, {0.50, 0.50, 0.50}};

struct Point {
  double wall_s, ratio;
  int variant;
};

}  // namespace

void write_speed_vs_error_png(const Study& s, const std::filesystem::path& path) {
  const Variant& ref = s.variants.at(s.reference);
  // Series: one per transect and output, in the reference's order.
  std::vector<std::string> names;
  std::map<std::string, std::vector<Point>> series;
  std::map<std::string, std::string> tol_text;
  const bool several = ref.transects.size() > 1;
  double wmin = 1e300, wmax = 0.0, rmax = 1.0;
  for (const Variant& v : s.variants)
    for (const Check& c : compare(v, ref, s.tolerance)) {
      const std::string name = (several ? c.transect + ": " : "") + c.output;
      if (!series.count(name)) {
        names.push_back(name);
        tol_text[name] = plot::fmt("%.3g ", c.tolerance) + c.unit;
      }
      const TransectResult* t = nullptr;
      for (const auto& tr : v.transects)
        if (tr.id == c.transect) t = &tr;
      if (!t || !(t->wall_s > 0) || std::isnan(c.error)) {
        series[name];
        continue;
      }
      const double ratio = c.error / std::max(c.tolerance, 1e-300);
      series[name].push_back({t->wall_s, ratio, v.number});
      wmin = std::min(wmin, t->wall_s);
      wmax = std::max(wmax, t->wall_s);
      rmax = std::max(rmax, ratio);
    }
  if (wmax <= 0.0) wmin = 1.0, wmax = 10.0;
  const bool log_x = wmax / wmin > 10.0;
  auto xv = [&](double w) { return log_x ? std::log10(w) : w; };

  plot::Canvas canvas(1200, 760, path.string());
  cairo_t* cr = canvas.cr();
  plot::Frame f;
  f.px0 = 100, f.py0 = 90, f.pw = 1200 - 100 - 360, f.ph = 760 - 90 - 90;
  if (log_x) {
    f.x0 = std::floor(std::log10(wmin) * 10) / 10 - 0.05;
    f.x1 = std::ceil(std::log10(wmax) * 10) / 10 + 0.05;
  } else {
    const double pad = 0.08 * std::max(wmax - wmin, 0.2 * wmax);
    f.x0 = std::max(0.0, wmin - pad), f.x1 = wmax + pad;
  }
  f.y0 = 0.0, f.y1 = 1.12 * rmax;

  // Axes: y linear via the helper; x ticks by hand when logarithmic.
  plot::AxisStyle st;
  st.x_ticks = !log_x;
  st.x_label = false;
  if (log_x) {
    // The helper's x tick marks are linear, misleading in log10 units: they are painted
    // over, and marks at 1, 2, 5 x 10^k drawn instead.
    plot::axes(cr, f, "", "error / tolerance", st);
    plot::colour(cr, {1, 1, 1});
    cairo_rectangle(cr, f.px0 - 1, f.py0 + f.ph + 1, f.pw + 2, 7);  // hide linear tick marks
    cairo_fill(cr);
    plot::colour(cr, plot::kInk);
    cairo_set_line_width(cr, 1.0);
    for (int k = static_cast<int>(std::floor(f.x0)); k <= static_cast<int>(std::ceil(f.x1)); ++k)
      for (int m = 1; m <= 9; ++m) {
        const double lx = std::log10(m * std::pow(10.0, k));
        if (lx < f.x0 || lx > f.x1) continue;
        const double px = f.X(lx);
        const bool major = m == 1 || m == 2 || m == 5;
        cairo_move_to(cr, px, f.py0 + f.ph);
        cairo_line_to(cr, px, f.py0 + f.ph + (major ? 6 : 3));
        cairo_stroke(cr);
        if (major) plot::text(cr, px, f.py0 + f.ph + 8 + 14, plot::fmt("%g", m * std::pow(10.0, k)), 14, 0.5);
      }
  } else {
    plot::axes(cr, f, "", "error / tolerance", st);
  }
  plot::colour(cr, plot::kInk);
  plot::text(cr, f.px0 + 0.5 * f.pw, f.py0 + f.ph + 56,
             std::string("wall time per transect [s]") + (log_x ? " (log scale)" : ""), 16, 0.5);
  plot::text(cr, f.px0, 34, "Speed against error: " + s.scenario.filename().string(), 20, 0.0, true);
  plot::text(cr, f.px0, 60,
             fmt::format("reference: variant {} ({}); error of each output over its tolerance "
                         "(1 = within)", ref.number, ref.label), 14);

  // Tolerance line.
  plot::clip_to(cr, f);
  const double dash[] = {8.0, 5.0};
  plot::colour(cr, {0.75, 0.1, 0.1});
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, f.px0, f.Y(1.0));
  cairo_line_to(cr, f.px0 + f.pw, f.Y(1.0));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);

  std::vector<plot::LegendEntry> legend;
  std::map<int, double> label_x;  // variant -> leftmost point x [px]
  for (std::size_t i = 0; i < names.size(); ++i) {
    const plot::Rgb c = kPalette[i % std::size(kPalette)];
    auto pts = series[names[i]];
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.wall_s < b.wall_s; });
    plot::colour(cr, c);
    cairo_set_line_width(cr, 1.8);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double px = f.X(xv(pts[k].wall_s)), py = f.Y(pts[k].ratio);
      if (k == 0) cairo_move_to(cr, px, py);
      else cairo_line_to(cr, px, py);
    }
    cairo_stroke(cr);
    for (const Point& p : pts) {
      const double px = f.X(xv(p.wall_s)), py = f.Y(p.ratio);
      cairo_arc(cr, px, py, 5.0, 0, 2 * M_PI);
      cairo_fill(cr);
      label_x.try_emplace(p.variant, px);
    }
    legend.push_back({names[i] + " (tol " + tol_text[names[i]] + ")", c, plot::LegendEntry::Kind::line});
  }
  cairo_restore(cr);

  // Variant labels above the points, staggered so that they do not overlap.
  std::vector<double> cx, w;
  std::vector<int> ids;
  for (const auto& [id, px] : label_x) {
    ids.push_back(id);
    cx.push_back(px);
    w.push_back(plot::text_width(cr, fmt::format("#{}", id), 14, true));
  }
  const auto rows = plot::stagger_labels(cx, w);
  plot::colour(cr, plot::kInk);
  for (std::size_t i = 0; i < ids.size(); ++i)
    plot::text(cr, cx[i], f.py0 + 18 + 16.0 * rows[i], fmt::format("#{}", ids[i]), 14, 0.5, true);

  legend.push_back({"tolerance", {0.75, 0.1, 0.1}, plot::LegendEntry::Kind::dashed});
  plot::legend(cr, f.px0 + f.pw + 14, f.py0, legend, false, 12);
  // Which variant is which.
  double y = f.py0 + 1.5 * 12 * static_cast<double>(legend.size()) + 40;
  plot::colour(cr, plot::kInk);
  for (const Variant& v : s.variants) {
    if (y > canvas.height() - 20) break;
    plot::text(cr, f.px0 + f.pw + 14, y, fmt::format("#{}: {}", v.number, v.label), 12);
    y += 18;
  }
  canvas.write(path);
}

}  // namespace runout::study
