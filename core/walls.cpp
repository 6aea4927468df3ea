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

bool closest_point(const Walls& w, std::int32_t feature, double px, double py, double& cx,
                   double& cy) {
  return PointProbe(w, px, py).closest_point(feature, cx, cy);
}

}  // namespace runout::core
