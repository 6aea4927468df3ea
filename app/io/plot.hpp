#pragma once
// Small Cairo plotting helpers shared by the PNG figures (app/run/run_figures.cpp): a
// canvas written atomically, a data-to-pixel frame (linear or log y), axes with ticks,
// text, a colour ramp with its colour bar, and a legend. Fonts: DejaVu Sans.
#include <cairo.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace runout::io::plot {

/// Held while a set of figures is drawn, so that one thread of the process draws at a time.
/// Transect runs go side by side in a batch (app/batch/transect_batch.hpp), and with two
/// drawing at once ThreadSanitizer reported races inside libcairo (on blocks one thread
/// allocated and the other wrote, likely cairo's lock-free pools of freed objects, which an
/// uninstrumented library hides from it); figures are a small part of a run, so they are
/// drawn one set at a time rather than trusted.
inline std::mutex& drawing_mutex() {
  static std::mutex m;
  return m;
}

struct Rgb {
  double r = 0, g = 0, b = 0;
};

inline constexpr Rgb kInk{0.12, 0.12, 0.12};

/// A plot rectangle [px] and the data range it shows; y may be logarithmic (base 10).
struct Frame {
  double px0 = 0, py0 = 0, pw = 1, ph = 1;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool log_y = false;  ///< y0, y1 > 0 then
  [[nodiscard]] double sx() const { return pw / (x1 - x0); }
  /// Pixels per data unit of y (linear frames only).
  [[nodiscard]] double sy() const { return ph / (y1 - y0); }
  [[nodiscard]] double X(double x) const { return px0 + (x - x0) * sx(); }
  [[nodiscard]] double Y(double y) const;
};

/// A white ARGB image; write() saves it as PNG under a temporary name, then renames it.
class Canvas {
 public:
  /// Throws IoError naming `what` when Cairo cannot make the image.
  Canvas(int width_px, int height_px, const std::string& what);
  [[nodiscard]] cairo_t* cr() const { return cr_.get(); }
  [[nodiscard]] int width() const { return w_; }
  [[nodiscard]] int height() const { return h_; }
  /// Writes (replaces) the PNG at path atomically. Throws IoError.
  void write(const std::filesystem::path& path) const;

 private:
  struct Deleter {
    void operator()(cairo_t* c) const { cairo_destroy(c); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  };
  int w_, h_;
  std::unique_ptr<cairo_surface_t, Deleter> surface_;
  std::unique_ptr<cairo_t, Deleter> cr_;
};

void colour(cairo_t* cr, Rgb c, double alpha = 1.0);

/// Text at (x, y): ax = 0 left, 0.5 centre, 1 right of x; y is the baseline.
void text(cairo_t* cr, double x, double y, const std::string& s, double size, double ax = 0.0,
          bool bold = false);
/// Text rotated 90 degrees counter-clockwise, centred on (x, y).
void text_vertical(cairo_t* cr, double x, double y, const std::string& s, double size);
double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false);

/// printf-style formatting of one number.
std::string fmt(const char* f, double v);

/// A 1-2-5 step giving about target_ticks ticks over range.
double nice_step(double range, double target_ticks);
std::string tick_label(double v, double step);

struct AxisStyle {
  double tick_font = 14, label_font = 16;
  bool x_ticks = true;   ///< tick labels on x
  bool x_label = true;   ///< the x label under the ticks
  bool y_label = true;   ///< the y label left of the ticks
};

/// Where axes() puts the y label's centre line for tick labels as wide as widest_tick [px].
double y_label_x(const Frame& f, double widest_tick, const AxisStyle& style = {});

/// Frame, ticks (log y: decades, labelled 10^k) and axis labels.
void axes(cairo_t* cr, const Frame& f, const std::string& xlabel, const std::string& ylabel,
          const AxisStyle& style = {});

/// Clips drawing to the frame until cairo_restore (call cairo_save first is done here).
void clip_to(cairo_t* cr, const Frame& f);

/// Perceptual colour ramp (viridis, 9 anchor colours interpolated), t in [0, 1].
Rgb viridis(double t);

/// A vertical colour bar of the viridis ramp from v0 (bottom) to v1 (top), with ticks and a
/// label to its right.
void colour_bar(cairo_t* cr, double x, double y, double w, double h, double v0, double v1,
                const std::string& label, double tick_font = 14);

struct LegendEntry {
  enum class Kind { line, dashed, disk, patch };
  std::string label;
  Rgb c;
  Kind kind = Kind::line;
  double line_width = 2.0;
};

/// Legend box with its top-left (anchor_right = false) or top-right corner at (x, y).
/// Returns the box height [px].
double legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
              bool anchor_right, double font = 14);

/// The same entries in one row without a box, ending at x_right, centred on baseline y
/// (for a legend above a panel, where it covers no data). Returns the row width [px].
double legend_row(cairo_t* cr, double x_right, double y, const std::vector<LegendEntry>& entries,
                  double font = 14);

/// Rows for labels at centres cx (widths w) so that labels in a row do not overlap
/// (gap px between them): the row of each label, 0 = first.
std::vector<int> stagger_labels(const std::vector<double>& cx, const std::vector<double>& w,
                                double gap = 8);

}  // namespace runout::io::plot
