#include "app/run/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "app/io/plot.hpp"
#include "app/run/run_outputs.hpp"

namespace runout::run {

namespace {

namespace plot = io::plot;
using plot::Frame;
using plot::LegendEntry;
using plot::Rgb;

constexpr int kWidth = 1600, kHeight = 900;  // [px]
constexpr double kLeft = 118, kRight = 40;   // plot margins [px]
constexpr double kTitle = 21, kSub = 15, kPanelTitle = 16;  // font sizes [px]
constexpr Rgb kGroundInk{0.25, 0.25, 0.25};
constexpr Rgb kBase{0.62, 0.62, 0.62};  // fixed base disks
constexpr Rgb kRed{0.80, 0.08, 0.08};
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  void add(double x, double y, double r = 0.0) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
  }
  [[nodiscard]] bool empty() const { return !(x1 > x0) || !(y1 > y0); }
};

bool is_base(const TransectRun& r, std::size_t i) {
  return i < r.slope.layer.size() && r.slope.layer[i] == 2;
}

// Disk sets to fit a view to: x, y, radius by id.
struct Disks {
  const std::vector<double>& x;
  const std::vector<double>& y;
  const std::vector<double>& r;
};

// A section panel: the frame, and whether elevations are shown as they are or as heights
// above the pre-failure ground (the section "straightened"): a soil layer a few metres
// thick on a slope a hundred metres high is a hairline at any scale that shows the whole
// relief, and its deformation can only be seen relative to the ground.
struct View {
  Frame f;
  const profiles::Polyline* ground = nullptr;
  bool relative = false;
  /// Plotted height of the point (x, y) [m].
  [[nodiscard]] double h(double x, double y) const { return relative ? y - ground->at(x) : y; }
  [[nodiscard]] std::string y_label() const {
    return relative ? "height above the pre-failure ground [m]" : "elevation [m]";
  }
  /// The panel-title words on the scale.
  [[nodiscard]] std::string scale_text() const {
    const double e = f.sy() / f.sx();
    const std::string ex = std::abs(e - 1.0) < 0.005
                               ? std::string("true scale (1:1)")
                               : "vertical exaggeration " + plot::fmt(e >= 10 ? "%.0f" : "%.2g", e) +
                                     "\u00d7 (disks drawn as ellipses)";
    return relative ? "heights above the pre-failure ground, " + ex : ex;
  }
};

// A view that fills the panel with the disks and the ground along their station range,
// padded (the vertical exaggeration follows from it). Straightened (View::relative) when
// the disks' heights above the ground span less than a fifth of the elevation range.
View fit(const std::vector<Disks>& sets, const profiles::Polyline& ground, double px0, double py0,
         double pw, double ph) {
  Box abs, rel;
  for (const Disks& d : sets) {
    const std::size_t n = std::min({d.x.size(), d.y.size(), d.r.size()});
    for (std::size_t i = 0; i < n; ++i) {
      abs.add(d.x[i], d.y[i], d.r[i]);
      rel.add(d.x[i], d.y[i] - ground.at(d.x[i]), d.r[i]);
    }
  }
  if (abs.empty()) abs = {0, 1, 0, 1};
  for (std::size_t v = 0; v < ground.size(); ++v)
    if (ground.x[v] >= abs.x0 && ground.x[v] <= abs.x1) abs.add(ground.x[v], ground.z[v]);
  abs.add(abs.x0, ground.at(abs.x0));
  abs.add(abs.x1, ground.at(abs.x1));
  rel.add(abs.x0, 0.0);
  rel.add(abs.x1, 0.0);
  View v;
  v.ground = &ground;
  v.relative = !rel.empty() && (rel.y1 - rel.y0) < 0.2 * (abs.y1 - abs.y0);
  const Box& b = v.relative ? rel : abs;
  const double padx = 0.015 * (b.x1 - b.x0), pady = 0.06 * (b.y1 - b.y0);
  v.f.px0 = px0;
  v.f.py0 = py0;
  v.f.pw = pw;
  v.f.ph = ph;
  v.f.x0 = b.x0 - padx;
  v.f.x1 = b.x1 + padx;
  v.f.y0 = b.y0 - pady;
  v.f.y1 = b.y1 + pady;
  return v;
}

void disk(cairo_t* cr, const View& v, double x, double y, double r) {
  const Frame& f = v.f;
  const double rx = std::max(r * f.sx(), 0.9), ry = std::max(r * f.sy(), 0.9);
  cairo_save(cr);
  cairo_translate(cr, f.X(x), f.Y(v.h(x, y)));
  cairo_scale(cr, rx, ry);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * std::numbers::pi);
  cairo_restore(cr);
}

// Disks by id (x, y, radius parallel), coloured by colour_of(id); a thin darker rim where
// the disks are large enough on screen for neighbours to be told apart.
template <class ColourOf>
void draw_disks(cairo_t* cr, const View& v, const Disks& d, ColourOf colour_of) {
  const Frame& f = v.f;
  plot::clip_to(cr, f);
  const std::size_t n = std::min({d.x.size(), d.y.size(), d.r.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const double r = d.r[i], x = d.x[i], h = v.h(x, d.y[i]);
    if (x + r < f.x0 || x - r > f.x1 || h + r < f.y0 || h - r > f.y1) continue;
    disk(cr, v, x, d.y[i], r);
    const Rgb c = colour_of(i);
    plot::colour(cr, c);
    if (std::min(r * f.sx(), r * f.sy()) > 3.0) {
      cairo_fill_preserve(cr);
      plot::colour(cr, {0.55 * c.r, 0.55 * c.g, 0.55 * c.b});
      cairo_set_line_width(cr, 0.7);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
}

void draw_ground(cairo_t* cr, const View& v) {
  const Frame& f = v.f;
  const profiles::Polyline& g = *v.ground;
  plot::clip_to(cr, f);
  if (v.relative) {
    cairo_move_to(cr, f.px0, f.Y(0.0));
    cairo_line_to(cr, f.px0 + f.pw, f.Y(0.0));
  } else {
    for (std::size_t k = 0; k < g.size(); ++k) {
      if (k == 0)
        cairo_move_to(cr, f.X(g.x[k]), f.Y(g.z[k]));
      else
        cairo_line_to(cr, f.X(g.x[k]), f.Y(g.z[k]));
    }
  }
  plot::colour(cr, kGroundInk);
  cairo_set_line_width(cr, 1.6);
  cairo_stroke(cr);
  cairo_restore(cr);
}

// The scenario's markers as red lines on the ground (paper Fig. 4: the village "shown with
// a red line"), a point marker as a red tick; names along the top of the panel.
void draw_markers_on_ground(cairo_t* cr, const View& v, const scenario::Scenario& sc) {
  const Frame& f = v.f;
  const profiles::Polyline& g = *v.ground;
  std::vector<double> cx, w;
  const double font = 14;
  for (const scenario::Marker& m : sc.markers) {
    cx.push_back(f.X(0.5 * (m.begin_m() + m.end_m())));
    w.push_back(plot::text_width(cr, m.name, font, true));
  }
  const std::vector<int> rows = plot::stagger_labels(cx, w);
  plot::clip_to(cr, f);
  for (std::size_t k = 0; k < sc.markers.size(); ++k) {
    const scenario::Marker& m = sc.markers[k];
    const double a = m.begin_m(), b = m.end_m();
    plot::colour(cr, kRed);
    if (b > a) {
      const int n = 40;
      for (int i = 0; i <= n; ++i) {
        const double s = a + (b - a) * i / n;
        const double py = f.Y(v.h(s, g.at(s))) - 3;
        if (i == 0)
          cairo_move_to(cr, f.X(s), py);
        else
          cairo_line_to(cr, f.X(s), py);
      }
      cairo_set_line_width(cr, 5.0);
      cairo_stroke(cr);
    } else {
      const double py = f.Y(v.h(a, g.at(a)));
      cairo_move_to(cr, f.X(a), py);
      cairo_line_to(cr, f.X(a), py - 22);
      cairo_set_line_width(cr, 3.0);
      cairo_stroke(cr);
    }
  }
  // Names along the top of the panel (over the disks they would be hidden), on a white
  // ground, staggered.
  for (std::size_t k = 0; k < sc.markers.size(); ++k) {
    const double y = f.py0 + 20 + 19.0 * rows[k];
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, cx[k] - 0.5 * w[k] - 3, y - font, w[k] + 6, font + 5);
    cairo_fill(cr);
    plot::colour(cr, kRed);
    plot::text(cr, cx[k], y, sc.markers[k].name, font, 0.5, true);
  }
  cairo_restore(cr);
}

// Two colour families (blues, oranges) in a checkerboard of the initial grid cells, like the
// paper's Fig. 4 grid: the family alternates with the column, the shade with the row.
Rgb grid_colour(int column, int row) {
  constexpr Rgb kCells[2][2] = {{{0.12, 0.35, 0.70}, {0.55, 0.72, 0.93}},
                                {{0.85, 0.42, 0.05}, {0.98, 0.76, 0.45}}};
  return kCells[((column % 2) + 2) % 2][((row % 2) + 2) % 2];
}

void titles(cairo_t* cr, const std::string& title, const std::string& sub) {
  plot::colour(cr, plot::kInk);
  plot::text(cr, kLeft, 32, title, kTitle, 0.0, true);
  plot::text(cr, kLeft, 56, sub, kSub);
}

// ---------------------------------------------------------------- Fig. 4: deformation
void fig4(const scenario::Scenario& sc, const TransectRun& r, const std::filesystem::path& path) {
  const Recorder& rec = *r.recorder;
  const Snapshot& fin = rec.snapshots().back();
  const std::vector<double>& x0 = rec.x0();
  const std::vector<double>& y0 = rec.y0();
  const std::vector<double>& rad = r.slope.particles.radius;
  const std::size_t n = std::min({x0.size(), y0.size(), rad.size(), fin.x.size()});

  const Disks d0{x0, y0, rad}, d1{fin.x, fin.y, fin.radius};
  const double pw = kWidth - kLeft - kRight, ph = 318, gap = 78;
  const View pre = fit({d0, d1}, r.slope.ground, kLeft, 120, pw, ph);
  View post = pre;
  post.f.py0 = pre.f.py0 + ph + gap;

  // Slip surface: per station bin, the lowest initial disk bottom among the disks that
  // moved more than their diameter (the base of the material that failed).
  const RecorderOptions& o = rec.options();
  const double ds = o.spacing_m > 0 ? o.spacing_m : 1.0;
  const double xb = std::min(o.x_begin_m, pre.f.x0);
  const auto bins = static_cast<std::size_t>(std::ceil((std::max(o.x_end_m, pre.f.x1) - xb) / ds)) + 1;
  std::vector<double> base(bins, kInf);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (is_base(r, i)) continue;
    if (std::hypot(fin.x[i] - x0[i], fin.y[i] - y0[i]) <= 2.0 * rad[i]) continue;
    ++moved;
    const double k = std::floor((x0[i] - xb) / ds);
    if (k < 0 || k >= static_cast<double>(bins)) continue;
    auto& b = base[static_cast<std::size_t>(k)];
    b = std::min(b, y0[i] - rad[i]);
  }

  plot::Canvas cv(kWidth, kHeight, path.string());
  cairo_t* cr = cv.cr();
  titles(cr, "Deformation of transect " + r.id + ": pre- and post-failure (paper Fig. 4)",
         std::to_string(n) + " disks coloured by their initial grid cell (" +
             plot::fmt("%g", sc.slope ? sc.slope->grid_column_m : 0.0) + " m columns \u00d7 " +
             plot::fmt("%g", sc.slope ? sc.slope->grid_row_m : 0.0) + " m rows below the ground); " +
             std::to_string(moved) + " moved more than one diameter");

  auto grid_of = [&](std::size_t i) {
    if (is_base(r, i)) return kBase;
    const int c = i < r.slope.grid_column.size() ? r.slope.grid_column[i] : 0;
    const int w = i < r.slope.grid_row.size() ? r.slope.grid_row[i] : 0;
    return grid_colour(c, w);
  };
  auto slip = [&](const View& v) {
    const Frame& f = v.f;
    plot::clip_to(cr, f);
    plot::colour(cr, kRed);
    const double dash[] = {9.0, 5.0};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_width(cr, 2.2);
    bool open = false;
    for (std::size_t k = 0; k < bins; ++k) {
      if (!std::isfinite(base[k])) {
        open = false;
        continue;
      }
      const double xc = xb + (static_cast<double>(k) + 0.5) * ds;
      const double px = f.X(xc), py = f.Y(v.h(xc, base[k]));
      if (open)
        cairo_line_to(cr, px, py);
      else
        cairo_move_to(cr, px, py);
      open = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_restore(cr);
  };

  const std::string scale = pre.scale_text();
  plot::colour(cr, plot::kInk);
  plot::text(cr, pre.f.px0, pre.f.py0 - 9, "(a) pre-failure, t = 0 s; " + scale, kPanelTitle, 0.0,
             true);
  draw_disks(cr, pre, d0, grid_of);
  draw_ground(cr, pre);
  slip(pre);
  draw_markers_on_ground(cr, pre, sc);
  plot::AxisStyle top_axis;
  top_axis.x_label = false;
  plot::axes(cr, pre.f, "", pre.y_label(), top_axis);

  plot::colour(cr, plot::kInk);
  plot::text(cr, post.f.px0, post.f.py0 - 9,
             "(b) post-failure, t = " + plot::fmt("%.3g", fin.time_s) + " s; " + scale, kPanelTitle,
             0.0, true);
  draw_disks(cr, post, d1, grid_of);
  draw_ground(cr, post);
  slip(post);
  draw_markers_on_ground(cr, post, sc);
  plot::axes(cr, post.f, "station x along the profile [m]", post.y_label());

  // The legend above the panels, where it covers no disk.
  plot::legend_row(cr, pre.f.px0 + pre.f.pw, 86,
                   {{"even columns", grid_colour(0, 0), LegendEntry::Kind::patch},
                    {"odd columns", grid_colour(1, 0), LegendEntry::Kind::patch},
                    {"lighter: odd rows", grid_colour(1, 1), LegendEntry::Kind::patch},
                    {"fixed base disks", kBase, LegendEntry::Kind::disk},
                    {"pre-failure ground", kGroundInk, LegendEntry::Kind::line},
                    {"slip surface (base of the moved disks)", kRed, LegendEntry::Kind::dashed},
                    {"markers", kRed, LegendEntry::Kind::line, 5.0}},
                   13);
  cv.write(path);
}

// ---------------------------------------------------------------- Fig. 5: velocity
// Returns false (and writes nothing) when there is no snapshot after t = 0.
bool fig5(const TransectRun& r, const std::filesystem::path& path) {
  const Recorder& rec = *r.recorder;
  // Snapshots after t = 0; of two within a step and a half of each other (a scheduled one
  // at the end and the final state), the later.
  std::vector<const Snapshot*> shown;
  const double same_s = 1.5 * r.dt_s;
  for (const Snapshot& s : rec.snapshots()) {
    if (!(s.time_s > same_s)) continue;
    if (!shown.empty() && s.time_s - shown.back()->time_s <= same_s)
      shown.back() = &s;
    else
      shown.push_back(&s);
  }
  if (shown.empty()) return false;
  const auto np = static_cast<double>(shown.size());

  std::vector<Disks> sets{{rec.x0(), rec.y0(), r.slope.particles.radius}};
  double vmax = 0.0;
  for (const Snapshot* s : shown) {
    sets.push_back({s->x, s->y, s->radius});
    for (std::size_t i = 0; i < s->x.size(); ++i)
      if (!is_base(r, i)) vmax = std::max(vmax, std::hypot(s->vx[i], s->vy[i]));
  }
  const double step = plot::nice_step(std::max(vmax, 1e-6), 5);
  const double vtop = vmax > 0 ? std::ceil(vmax / step - 1e-9) * step : 1.0;

  const int H = shown.size() <= 4 ? kHeight : static_cast<int>(100 + 200 * shown.size());
  const double top = 84, bottom = 62, title_h = 28, ticks_h = 30;
  const double slot = (H - top - bottom) / np;
  const double pw = kWidth - kLeft - 170, ph = slot - title_h - ticks_h;

  plot::Canvas cv(kWidth, H, path.string());
  cairo_t* cr = cv.cr();
  const View v0 = fit(sets, r.slope.ground, kLeft, top + title_h, pw, ph);
  titles(cr, "Velocity of transect " + r.id + " at the snapshot times (paper Fig. 5)",
         "disks coloured by speed |v|; fixed base disks grey; line: pre-failure ground; " +
             v0.scale_text());
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const Snapshot& s = *shown[k];
    View v = v0;
    Frame& f = v.f;
    f.py0 = top + static_cast<double>(k) * slot + title_h;
    plot::colour(cr, plot::kInk);
    std::string label = "(";
    label += static_cast<char>('a' + k % 26);
    label += ") t = " + plot::fmt("%.3g", s.time_s) + " s";
    plot::text(cr, f.px0, f.py0 - 8, label, kPanelTitle, 0.0, true);
    draw_disks(cr, v, {s.x, s.y, s.radius}, [&](std::size_t i) {
      return is_base(r, i) ? kBase : plot::viridis(std::hypot(s.vx[i], s.vy[i]) / vtop);
    });
    draw_ground(cr, v);
    plot::AxisStyle st;
    st.x_label = k + 1 == shown.size();
    st.tick_font = 13;
    st.y_label = false;  // one label for the stack: the panels are too low for it
    plot::axes(cr, f, "station x along the profile [m]", v.y_label(), st);
  }
  plot::colour(cr, plot::kInk);
  plot::text_vertical(cr, 26, top + 0.5 * (H - top - bottom), v0.y_label(), 16);
  const double bar_top = top + title_h, bar_h = H - bottom - ticks_h - bar_top;
  plot::colour_bar(cr, kLeft + pw + 40, bar_top, 26, bar_h, 0.0, vtop, "speed [m/s]");
  cv.write(path);
  return true;
}

// ---------------------------------------------------------------- Fig. 6: kinetic energy
void fig6(const TransectRun& r, const std::filesystem::path& path) {
  const Series& s = r.recorder->series();
  double pt = 0.0, pr = 0.0, tmax = 0.0, lo = kInf;
  for (std::size_t k = 0; k < s.time_s.size(); ++k) {
    pt = std::max(pt, s.ke_translational_J[k]);
    pr = std::max(pr, s.ke_rotational_J[k]);
    tmax = std::max(tmax, s.time_s[k]);
  }
  // Log y when the rotational part is more than 20 times smaller (paper Fig. 6: it is
  // "insignificant"), so that both curves can be read.
  const bool log_y = pt > 0 && pr < 0.05 * pt;
  Frame f;
  f.px0 = kLeft;
  f.py0 = 90;
  f.pw = kWidth - kLeft - kRight;
  f.ph = kHeight - f.py0 - 84;
  f.x0 = 0.0;
  f.x1 = tmax > 0 ? tmax : 1.0;
  if (log_y) {
    f.log_y = true;
    f.y1 = std::pow(10.0, std::ceil(std::log10(1.2 * pt)));
    for (std::size_t k = 0; k < s.time_s.size(); ++k) {
      if (s.ke_translational_J[k] > 0) lo = std::min(lo, s.ke_translational_J[k]);
      if (s.ke_rotational_J[k] > 0) lo = std::min(lo, s.ke_rotational_J[k]);
    }
    // At most 7 decades: the tail of a deposit at rest goes to round-off.
    f.y0 = std::max(std::pow(10.0, std::floor(std::log10(lo))), f.y1 * 1e-7);
  } else {
    f.y0 = 0.0;
    const double step = plot::nice_step(std::max(pt, 1e-9), 6);
    f.y1 = pt > 0 ? std::ceil(1.05 * pt / step) * step : 1.0;
  }
  plot::Canvas cv(kWidth, kHeight, path.string());
  cairo_t* cr = cv.cr();
  titles(cr, "Kinetic energy of transect " + r.id + " (paper Fig. 6)",
         "per metre of section width; peak translational " + plot::fmt("%.3g", pt) +
             " J/m, peak rotational " + plot::fmt("%.3g", pr) + " J/m (ratio " +
             plot::fmt("%.2g", pt > 0 ? pr / pt : 0.0) + ")");
  const Rgb kT{0.00, 0.45, 0.70}, kR{0.84, 0.37, 0.00};
  auto curve = [&](const std::vector<double>& v, Rgb c) {
    plot::clip_to(cr, f);
    for (std::size_t k = 0; k < s.time_s.size(); ++k) {
      const double px = f.X(s.time_s[k]), py = f.Y(log_y ? std::max(v[k], 0.5 * f.y0) : v[k]);
      if (k == 0)
        cairo_move_to(cr, px, py);
      else
        cairo_line_to(cr, px, py);
    }
    plot::colour(cr, c);
    cairo_set_line_width(cr, 2.4);
    cairo_stroke(cr);
    cairo_restore(cr);
  };
  curve(s.ke_translational_J, kT);
  curve(s.ke_rotational_J, kR);
  plot::axes(cr, f, "time after the trigger [s]",
             log_y ? "kinetic energy [J/m] (log scale)" : "kinetic energy [J/m]");
  plot::legend_row(cr, f.px0 + f.pw, f.py0 - 12,
                   {{"translational  \u00bd m v\u00b2", kT, LegendEntry::Kind::line, 2.4},
                    {"rotational  \u00bd I \u03c9\u00b2", kR, LegendEntry::Kind::line, 2.4}},
                   15);
  cv.write(path);
}

// ---------------------------------------------------------------- deposit profile
// Bins of a marker, as the summary takes them (app/run/run_outputs.cpp): centres in
// [begin, end]; for a point, the bin holding it.
std::vector<std::size_t> marker_bins(const Envelopes& e, double ds, double begin, double end) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double s = e.station_m[k];
    if (begin == end ? std::abs(s - begin) <= 0.5 * ds : (s >= begin && s <= end)) out.push_back(k);
  }
  return out;
}

void deposit(const scenario::Scenario& sc, const TransectRun& r, const std::filesystem::path& path) {
  const Envelopes& e = r.recorder->envelopes();
  const double ds = r.recorder->options().spacing_m;
  const double k_conv = sc.slope ? sc.slope->lateral_convergence : 1.0;
  const std::size_t n = e.size();
  std::vector<double> surf(n), dep(n), change(n);
  double zlo = kInf, zhi = -kInf, dmax = 0.0, cmin = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    change[k] = e.surface_change_m(k);
    surf[k] = e.ground_z_m[k] + change[k];
    dep[k] = reported_deposit_m(r, k_conv, k);
    zlo = std::min({zlo, surf[k], e.ground_z_m[k]});
    zhi = std::max({zhi, surf[k], e.ground_z_m[k]});
    dmax = std::max({dmax, dep[k], change[k]});
    cmin = std::min(cmin, change[k]);
  }
  struct MarkerValues {
    double mean = std::numeric_limits<double>::quiet_NaN();
    double top = 0.0;  // highest value drawn over the marker [m]
  };
  std::vector<MarkerValues> mv(sc.markers.size());
  for (std::size_t j = 0; j < sc.markers.size(); ++j) {
    const scenario::Marker& m = sc.markers[j];
    const auto bins = marker_bins(e, ds, m.begin_m(), m.end_m());
    if (!bins.empty()) {
      double sum = 0.0;
      for (std::size_t k : bins) sum += dep[k];
      mv[j].mean = sum / static_cast<double>(bins.size());
      mv[j].top = mv[j].mean;
    }
    if (m.field_depth_m) mv[j].top = std::max(mv[j].top, *m.field_depth_m);
    if (m.field_depth_range_m) mv[j].top = std::max(mv[j].top, (*m.field_depth_range_m)[1]);
    dmax = std::max(dmax, mv[j].top);
  }

  const double pw = kWidth - kLeft - kRight;
  Frame top;
  top.px0 = kLeft;
  top.py0 = 100;
  top.pw = pw;
  top.ph = 290;
  top.x0 = n ? e.station_m.front() - 0.5 * ds : 0.0;
  top.x1 = n ? e.station_m.back() + 0.5 * ds : 1.0;
  if (!(top.x1 > top.x0)) top.x1 = top.x0 + 1.0;
  if (!(zhi > zlo)) {
    zlo = 0.0;
    zhi = 1.0;
  }
  top.y0 = zlo - 0.05 * (zhi - zlo);
  top.y1 = zhi + 0.12 * (zhi - zlo);
  Frame bot = top;
  bot.py0 = top.py0 + top.ph + 74;
  bot.ph = kHeight - bot.py0 - 78;
  const double drange = std::max(dmax - cmin, 0.1);
  bot.y0 = cmin < 0 ? cmin - 0.05 * drange : 0.0;

  plot::Canvas cv(kWidth, kHeight, path.string());
  cairo_t* cr = cv.cr();
  titles(cr, "Deposit of transect " + r.id + ": final surface and deposit depth",
         "vertical depths; final surface = pre-failure ground + change of bulk thickness at t = " +
             plot::fmt("%.3g", r.simulated_s) + " s; lateral convergence " + plot::fmt("%g", k_conv) +
             (k_conv != 1.0 ? " (reported depth \u00d7 it downslope of the source)" : " (plain 2D)"));

  std::vector<double> lcx, lw;
  std::vector<std::string> labels;
  for (std::size_t j = 0; j < sc.markers.size(); ++j) {
    const scenario::Marker& m = sc.markers[j];
    std::string s = m.name + ": ";
    if (m.field_depth_m) s += "field " + plot::fmt("%.3g", *m.field_depth_m) + " m, ";
    if (m.field_depth_range_m)
      s += "range " + plot::fmt("%.3g", (*m.field_depth_range_m)[0]) + "\u2013" +
           plot::fmt("%.3g", (*m.field_depth_range_m)[1]) + " m, ";
    s += std::isfinite(mv[j].mean) ? "simulated mean " + plot::fmt("%.2f", mv[j].mean) + " m"
                                   : "no station bin on the marker";
    labels.push_back(s);
    lcx.push_back(bot.X(0.5 * (m.begin_m() + m.end_m())));
    lw.push_back(plot::text_width(cr, s, 13));
  }
  const std::vector<int> rows = plot::stagger_labels(lcx, lw);
  // Headroom above the highest value for the label rows.
  const int nrows = rows.empty() ? 0 : *std::max_element(rows.begin(), rows.end()) + 1;
  const double need = std::min(0.6, (16.0 + 18.0 * nrows) / bot.ph);
  bot.y1 = std::max(dmax + 0.08 * drange, (dmax - need * bot.y0) / (1.0 - need));

  // Marker spans across both panels.
  const Rgb kSpan{0.93, 0.80, 0.80};
  for (const Frame* f : {&top, &bot}) {
    plot::clip_to(cr, *f);
    for (const scenario::Marker& m : sc.markers) {
      plot::colour(cr, kSpan, 0.55);
      if (m.end_m() > m.begin_m()) {
        cairo_rectangle(cr, f->X(m.begin_m()), f->py0, f->X(m.end_m()) - f->X(m.begin_m()), f->ph);
        cairo_fill(cr);
      } else {
        plot::colour(cr, kRed, 0.5);
        const double dash[] = {4.0, 4.0};
        cairo_set_dash(cr, dash, 2, 0.0);
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, f->X(m.begin_m()), f->py0);
        cairo_line_to(cr, f->X(m.begin_m()), f->py0 + f->ph);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0.0);
      }
    }
    cairo_restore(cr);
  }

  // Top: ground and final surface.
  const Rgb kDep{0.62, 0.40, 0.20}, kEro{0.35, 0.55, 0.80}, kSurf{0.10, 0.10, 0.10};
  auto band = [&](const Frame& f, const std::vector<double>& lo, const std::vector<double>& hi,
                  bool positive, Rgb c) {
    plot::clip_to(cr, f);
    plot::colour(cr, c, 0.75);
    for (std::size_t k = 0; k < n; ++k) {
      const double a = lo[k], b = hi[k];
      if (positive ? b <= a : b >= a) continue;
      const double x0 = f.X(e.station_m[k] - 0.5 * ds), x1 = f.X(e.station_m[k] + 0.5 * ds);
      cairo_rectangle(cr, x0, std::min(f.Y(a), f.Y(b)), x1 - x0 + 0.5, std::abs(f.Y(a) - f.Y(b)));
      cairo_fill(cr);
    }
    cairo_restore(cr);
  };
  band(top, e.ground_z_m, surf, true, kDep);
  band(top, e.ground_z_m, surf, false, kEro);
  auto line = [&](const Frame& f, const std::vector<double>& v, Rgb c, double w, bool dashed) {
    plot::clip_to(cr, f);
    for (std::size_t k = 0; k < n; ++k) {
      if (k == 0)
        cairo_move_to(cr, f.X(e.station_m[k]), f.Y(v[k]));
      else
        cairo_line_to(cr, f.X(e.station_m[k]), f.Y(v[k]));
    }
    plot::colour(cr, c);
    const double dash[] = {8.0, 5.0};
    cairo_set_dash(cr, dash, dashed ? 2 : 0, 0.0);
    cairo_set_line_width(cr, w);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_restore(cr);
  };
  line(top, e.ground_z_m, kGroundInk, 1.6, true);
  line(top, surf, kSurf, 1.6, false);
  // Marker names along the top of the upper panel.
  {
    std::vector<double> cx, w;
    for (const scenario::Marker& m : sc.markers) {
      cx.push_back(top.X(0.5 * (m.begin_m() + m.end_m())));
      w.push_back(plot::text_width(cr, m.name, 14, true));
    }
    const std::vector<int> name_rows = plot::stagger_labels(cx, w);
    plot::colour(cr, kRed);
    for (std::size_t j = 0; j < cx.size(); ++j)
      plot::text(cr, cx[j], top.py0 + 20 + 18.0 * name_rows[j], sc.markers[j].name, 14, 0.5, true);
  }
  plot::colour(cr, plot::kInk);
  plot::text(cr, top.px0, top.py0 - 9, "(a) surface elevation", kPanelTitle, 0.0, true);
  plot::AxisStyle st;
  st.x_label = false;
  plot::axes(cr, top, "", "elevation [m]", st);
  plot::legend_row(cr, top.px0 + top.pw, top.py0 - 9,
               {{"pre-failure ground", kGroundInk, LegendEntry::Kind::dashed, 1.6},
                {"final surface", kSurf, LegendEntry::Kind::line, 1.6},
                {"deposit (surface rose)", kDep, LegendEntry::Kind::patch},
                {"eroded (surface fell)", kEro, LegendEntry::Kind::patch}},
               13);

  // Bottom: deposit depth, surface change, field values over the markers.
  std::vector<double> zero(n, 0.0);
  band(bot, zero, dep, true, kDep);
  line(bot, change, kSurf, 1.4, false);
  plot::clip_to(cr, bot);
  plot::colour(cr, plot::kInk, 0.5);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, bot.px0, bot.Y(0.0));
  cairo_line_to(cr, bot.px0 + bot.pw, bot.Y(0.0));
  cairo_stroke(cr);
  cairo_restore(cr);
  plot::clip_to(cr, bot);
  for (std::size_t j = 0; j < sc.markers.size(); ++j) {
    const scenario::Marker& m = sc.markers[j];
    const bool span = m.end_m() > m.begin_m();
    // A point marker gets a bar 1 % of the panel wide so that it shows.
    const double a = bot.X(m.begin_m()) - (span ? 0 : 0.005 * bot.pw);
    const double b = bot.X(m.end_m()) + (span ? 0 : 0.005 * bot.pw);
    if (m.field_depth_range_m) {
      const auto [lo, hi] = *m.field_depth_range_m;
      plot::colour(cr, kRed, 0.22);
      cairo_rectangle(cr, a, bot.Y(hi), b - a, bot.Y(lo) - bot.Y(hi));
      cairo_fill_preserve(cr);
      plot::colour(cr, kRed, 0.8);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    }
    if (m.field_depth_m) {
      plot::colour(cr, kRed);
      cairo_set_line_width(cr, 4.0);
      cairo_move_to(cr, a, bot.Y(*m.field_depth_m));
      cairo_line_to(cr, b, bot.Y(*m.field_depth_m));
      cairo_stroke(cr);
    }
    if (std::isfinite(mv[j].mean) && (m.field_depth_m || m.field_depth_range_m)) {
      plot::colour(cr, plot::kInk);
      const double dash[] = {7.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0.0);
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, a, bot.Y(mv[j].mean));
      cairo_line_to(cr, b, bot.Y(mv[j].mean));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    plot::colour(cr, plot::kInk);
    // Labels in the headroom at the top of the panel, staggered downwards.
    const double y = bot.py0 + 20 + 18.0 * rows[j];
    const double half = 0.5 * lw[j];
    const double cx = std::clamp(lcx[j], bot.px0 + half + 4, bot.px0 + bot.pw - half - 4);
    plot::text(cr, cx, y, labels[j], 13, 0.5);
  }
  cairo_restore(cr);
  plot::colour(cr, plot::kInk);
  plot::text(cr, bot.px0, bot.py0 - 9, "(b) deposit depth over the pre-failure ground", kPanelTitle,
             0.0, true);
  plot::axes(cr, bot, "station x along the profile [m]", "depth [m]");
  plot::legend_row(cr, bot.px0 + bot.pw, bot.py0 - 9,
               {{k_conv != 1.0 ? "reported deposit depth (\u00d7 lateral convergence)"
                               : "deposit depth",
                 kDep, LegendEntry::Kind::patch},
                {"surface change, 2D (negative: eroded)", kSurf, LegendEntry::Kind::line, 1.4},
                {"field depth", kRed, LegendEntry::Kind::line, 4.0},
                {"field range", {0.95, 0.75, 0.75}, LegendEntry::Kind::patch},
                {"simulated mean over the marker", plot::kInk, LegendEntry::Kind::dashed, 2.5}},
               13);
  cv.write(path);
}

}  // namespace

std::vector<std::string> write_run_figures(const scenario::Scenario& sc, const TransectRun& r,
                                           const std::filesystem::path& dir) {
  std::vector<std::string> names;
  if (!r.recorder) return names;
  const std::lock_guard<std::mutex> lock(plot::drawing_mutex());
  const Recorder& rec = *r.recorder;
  if (!rec.snapshots().empty()) {
    fig4(sc, r, dir / "fig4_deformation.png");
    names.emplace_back("fig4_deformation.png");
  }
  if (fig5(r, dir / "fig5_velocity.png")) names.emplace_back("fig5_velocity.png");
  if (!rec.series().time_s.empty()) {
    fig6(r, dir / "fig6_kinetic_energy.png");
    names.emplace_back("fig6_kinetic_energy.png");
  }
  if (rec.envelopes().size() > 0) {
    deposit(sc, r, dir / "deposit_profile.png");
    names.emplace_back("deposit_profile.png");
  }
  return names;
}

}  // namespace runout::run
