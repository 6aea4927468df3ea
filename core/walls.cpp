#include "core/walls.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace runout::core {

int Walls::add_polyline(const std::vector<double>& px, const std::vector<double>& py,
                        std::uint16_t mat) {
  if (px.size() != py.size() || px.size() < 2)
    throw InputError("wall polyline needs at least two points with x and y (got " +
                     std::to_string(px.size()) + " x, " + std::to_string(py.size()) + " y)");
  for (std::size_t k = 0; k < px.size(); ++k) {
    if (!std::isfinite(px[k]) || !std::isfinite(py[k]))
      throw InputError("wall polyline point " + std::to_string(k) + " is not finite");
    if (k > 0 && px[k] == px[k - 1] && py[k] == py[k - 1])
      throw InputError("wall polyline has a zero-length segment at point " + std::to_string(k));
  }
  const int p = polyline_count();
  for (std::size_t k = 0; k < px.size(); ++k) {
    vx.push_back(px[k]);
    vy.push_back(py[k]);
    polyline.push_back(p);
  }
  material.push_back(mat);
  velocity_x.push_back(0.0);
  velocity_y.push_back(0.0);
  first_vertex.push_back(static_cast<std::int32_t>(vx.size()));
  return p;
}

int Walls::add_segment(double x0, double y0, double x1, double y1, std::uint16_t mat) {
  return add_polyline({x0, x1}, {y0, y1}, mat);
}

void Walls::translate(int p, double dx, double dy) {
  for (std::int32_t k = first_vertex[p]; k < first_vertex[p + 1]; ++k) {
    vx[k] += dx;
    vy[k] += dy;
  }
}

namespace {
// Projection parameter of (px, py) on the segment from vertex a to vertex a+1.
double project(const Walls& w, std::int32_t a, double px, double py) {
  const double ex = w.vx[a + 1] - w.vx[a], ey = w.vy[a + 1] - w.vy[a];
  return ((px - w.vx[a]) * ex + (py - w.vy[a]) * ey) / (ex * ex + ey * ey);
}
}  // namespace

bool closest_point(const Walls& w, std::int32_t feature, double px, double py, double& cx,
                   double& cy) {
  const std::int32_t k = feature >> 1;
  if (feature & 1) {
    const double t = project(w, k, px, py);
    if (!(t > 0.0 && t < 1.0)) return false;
    cx = w.vx[k] + t * (w.vx[k + 1] - w.vx[k]);
    cy = w.vy[k] + t * (w.vy[k + 1] - w.vy[k]);
    return true;
  }
  if (w.has_incoming(k) && project(w, k - 1, px, py) < 1.0) return false;
  if (w.has_segment(k) && project(w, k, px, py) > 0.0) return false;
  cx = w.vx[k];
  cy = w.vy[k];
  return true;
}

}  // namespace runout::core
