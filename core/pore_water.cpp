#include "core/pore_water.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"

namespace runout::core {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("pore water: " + what);
}
}  // namespace

void validate(const PoreWater& w) {
  require(std::isfinite(w.rho_w_kg_m3) && w.rho_w_kg_m3 > 0.0,
          "rho_w = " + num(w.rho_w_kg_m3) + " kg/m^3 is invalid; need a finite value > 0");
  const std::size_t n = w.surface_x_m.size();
  require(n == w.surface_y_m.size(),
          "the phreatic surface has " + std::to_string(n) + " x values and " +
              std::to_string(w.surface_y_m.size()) + " y values; need one y per x");
  require(w.saturated_all || n >= 2,
          "the phreatic surface has " + std::to_string(n) +
              " vertices; need >= 2, or saturated_all = true");
  for (std::size_t k = 0; k < n; ++k) {
    require(std::isfinite(w.surface_x_m[k]) && std::isfinite(w.surface_y_m[k]),
            "phreatic surface vertex " + std::to_string(k) + " (" + num(w.surface_x_m[k]) + ", " +
                num(w.surface_y_m[k]) + ") is not finite");
    if (k > 0)
      require(w.surface_x_m[k] > w.surface_x_m[k - 1],
              "phreatic surface x must increase strictly: vertex " + std::to_string(k) +
                  " has x = " + num(w.surface_x_m[k]) + " m after " + num(w.surface_x_m[k - 1]) +
                  " m");
  }
  if (w.seepage == PoreWater::Seepage::SlopeParallel)
    require(n >= 2,
            "slope-parallel seepage takes its direction from the phreatic surface, which has " +
                std::to_string(n) + " vertices; give >= 2, or use seepage None or Fixed");
  if (w.seepage == PoreWater::Seepage::Fixed) {
    require(std::isfinite(w.seepage_dir_x) && std::isfinite(w.seepage_dir_y) &&
                std::hypot(w.seepage_dir_x, w.seepage_dir_y) > 0.0,
            "fixed seepage direction (" + num(w.seepage_dir_x) + ", " + num(w.seepage_dir_y) +
                ") is invalid; need a finite, non-zero vector");
    require(std::isfinite(w.seepage_gradient) && w.seepage_gradient >= 0.0,
            "seepage gradient i = " + num(w.seepage_gradient) + " is invalid; need >= 0");
  }
  require(std::isfinite(w.porosity) && w.porosity >= 0.0 && w.porosity < 1.0,
          "porosity = " + num(w.porosity) + " is invalid; need 0 <= n < 1");
  require(std::isfinite(w.drag_kg_m3_s) && w.drag_kg_m3_s >= 0.0,
          "drag = " + num(w.drag_kg_m3_s) + " kg/(m^3 s) is invalid; need >= 0 (0 = none)");
}

void phreatic_surface(const PoreWater& w, double x, double& y, double& tx, double& ty) {
  const std::vector<double>& xs = w.surface_x_m;
  const std::vector<double>& ys = w.surface_y_m;
  tx = 1.0;
  ty = 0.0;
  if (x <= xs.front()) {
    y = ys.front();
    return;
  }
  if (x >= xs.back()) {
    y = ys.back();
    return;
  }
  // First vertex beyond x: the segment [k-1, k] holds x.
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double dx = xs[k] - xs[k - 1], dy = ys[k] - ys[k - 1];
  y = ys[k - 1] + (x - xs[k - 1]) * (dy / dx);
  const double len = std::hypot(dx, dy);
  tx = dx / len;
  ty = dy / len;
}

PhreaticTable::PhreaticTable(const PoreWater& w) : x_(w.surface_x_m), y_(w.surface_y_m) {
  for (std::size_t k = 1; k < x_.size(); ++k) {
    // The expressions of phreatic_surface(), so that at() gives its bits.
    const double dx = x_[k] - x_[k - 1], dy = y_[k] - y_[k - 1];
    const double len = std::hypot(dx, dy);
    slope_.push_back(dy / dx);
    tx_.push_back(dx / len);
    ty_.push_back(dy / len);
  }
}

}  // namespace runout::core
