#include "profiles/geometry.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polyline_simplification_2/simplify.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numbers>

namespace runout::profiles {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
namespace PS = CGAL::Polyline_simplification_2;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void check_line(const Polyline& p, const char* what) {
  if (p.x.size() != p.z.size() || p.x.size() < 2)
    throw ProfileError(std::string(what) +
                       ": a polyline needs at least 2 points and as many "
                       "elevations as stations");
  for (std::size_t i = 1; i < p.x.size(); ++i)
    if (!(p.x[i] > p.x[i - 1]))
      throw ProfileError(std::string(what) + ": station " + num(p.x[i]) + " m does not follow " +
                         num(p.x[i - 1]) + " m; stations must be strictly increasing");
}

// Distance from (px, pz) to the segment a-b.
double segment_distance(double ax, double az, double bx, double bz, double px, double pz) {
  const double dx = bx - ax, dz = bz - az;
  const double len2 = dx * dx + dz * dz;
  double t = len2 > 0.0 ? ((px - ax) * dx + (pz - az) * dz) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (ax + t * dx), pz - (az + t * dz));
}

constexpr double kStationEps = 1e-9;  // stations closer than this are the same [m]

}  // namespace

Deviation deviation(const Polyline& original, const Polyline& simplified) {
  Deviation d;
  const auto& sx = simplified.x;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const double x = original.x[i], z = original.z[i];
    auto it = std::upper_bound(sx.begin(), sx.end(), x);
    std::size_t k = static_cast<std::size_t>(it - sx.begin());
    k = std::clamp<std::size_t>(k, 1, sx.size() - 1);
    const double perp =
        segment_distance(sx[k - 1], simplified.z[k - 1], sx[k], simplified.z[k], x, z);
    const double vert = std::abs(z - simplified.at(x));
    if (perp > d.perpendicular_m) {
      d.perpendicular_m = perp;
      d.worst_index = i;
    }
    d.vertical_m = std::max(d.vertical_m, vert);
  }
  return d;
}

Simplified simplify(const Polyline& p, double tolerance_m) {
  check_line(p, "simplify");
  if (!(tolerance_m >= 0.0) || !std::isfinite(tolerance_m))
    throw ProfileError("simplify: tolerance " + num(tolerance_m) + " m is invalid; need >= 0");
  std::vector<Point> in;
  in.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) in.emplace_back(p.x[i], p.z[i]);
  std::vector<Point> out;
  if (p.size() > 2 && tolerance_m > 0.0) {
    PS::simplify(in.begin(), in.end(), PS::Squared_distance_cost(),
                 PS::Stop_above_cost_threshold(tolerance_m * tolerance_m), std::back_inserter(out));
  } else {
    out = in;
  }
  Simplified s;
  for (const auto& q : out) {
    s.line.x.push_back(q.x());
    s.line.z.push_back(q.y());
  }
  s.deviation = deviation(p, s.line);
  return s;
}

Polyline offset_down(const Polyline& ground, double thickness_m) {
  Polyline b = ground;
  for (double& z : b.z) z -= thickness_m;
  return b;
}

SoilBody build_body(const Polyline& ground, const Polyline& base, double x_begin_m, double x_end_m,
                    double min_thickness_m) {
  check_line(ground, "soil body: ground");
  check_line(base, "soil body: base");
  if (!(x_end_m > x_begin_m))
    throw ProfileError("soil body: station range [" + num(x_begin_m) + ", " + num(x_end_m) +
                       "] m is empty; need x_begin < x_end");
  const double lo = std::max(ground.x.front(), base.x.front());
  const double hi = std::min(ground.x.back(), base.x.back());
  if (x_begin_m < lo - kStationEps || x_end_m > hi + kStationEps)
    throw ProfileError("soil body: station range [" + num(x_begin_m) + ", " + num(x_end_m) +
                       "] m leaves the stations both the ground and the base cover, [" + num(lo) +
                       ", " + num(hi) + "] m");

  std::vector<double> st{x_begin_m, x_end_m};
  for (double s : ground.x)
    if (s > x_begin_m + kStationEps && s < x_end_m - kStationEps) st.push_back(s);
  for (double s : base.x)
    if (s > x_begin_m + kStationEps && s < x_end_m - kStationEps) st.push_back(s);
  std::sort(st.begin(), st.end());
  st.erase(
      std::unique(st.begin(), st.end(), [](double a, double b) { return b - a <= kStationEps; }),
      st.end());

  SoilBody body;
  body.x_begin_m = x_begin_m;
  body.x_end_m = x_end_m;
  body.min_thickness_m = std::numeric_limits<double>::infinity();
  for (double s : st) {
    const double zt = ground.at(s), zb = base.at(s);
    const double h = zt - zb;
    if (h < 0.0)
      throw ProfileError("soil body: the base (" + num(zb) + " m) is above the ground (" + num(zt) +
                         " m) at station " + num(s) + " m; need base <= ground");
    if (h < min_thickness_m)
      throw ProfileError("soil body: " + num(h) + " m thick at station " + num(s) +
                         " m, below the minimum " + num(min_thickness_m) +
                         " m (one particle diameter); thicken the layer, use smaller "
                         "particles or shorten the range");
    if (h < body.min_thickness_m) {
      body.min_thickness_m = h;
      body.min_thickness_station_m = s;
    }
    body.top.x.push_back(s);
    body.top.z.push_back(zt);
    body.base.x.push_back(s);
    body.base.z.push_back(zb);
  }
  // Counter-clockwise: along the base left to right, back along the ground.
  CGAL::Polygon_2<K> poly;
  for (std::size_t i = 0; i < st.size(); ++i) {
    poly.push_back(Point(body.base.x[i], body.base.z[i]));
    body.px.push_back(body.base.x[i]);
    body.pz.push_back(body.base.z[i]);
  }
  for (std::size_t i = st.size(); i-- > 0;) {
    poly.push_back(Point(body.top.x[i], body.top.z[i]));
    body.px.push_back(body.top.x[i]);
    body.pz.push_back(body.top.z[i]);
  }
  const K traits{};  // a named traits object (Polygon_2::is_simple() trips GCC 12's
                     // -Wmaybe-uninitialized on CGAL's empty default traits)
  if (!CGAL::is_simple_2(poly.vertices_begin(), poly.vertices_end(), traits))
    throw ProfileError("soil body over [" + num(x_begin_m) + ", " + num(x_end_m) +
                       "] m: polygon is not simple (self-intersecting)");
  if (poly.orientation() != CGAL::COUNTERCLOCKWISE)
    throw ProfileError("soil body over [" + num(x_begin_m) + ", " + num(x_end_m) +
                       "] m: polygon is not counter-clockwise");
  body.area_m2 = poly.area();
  if (!(body.area_m2 > 0.0))
    throw ProfileError("soil body over [" + num(x_begin_m) + ", " + num(x_end_m) + "] m: area " +
                       num(body.area_m2) + " m^2; need > 0");
  body.mean_thickness_m = body.area_m2 / (x_end_m - x_begin_m);
  return body;
}

WallLines make_wall_lines(const Polyline& ground, const SoilBody& body, double end_height_m) {
  if (!(end_height_m > 0.0))
    throw ProfileError("walls: end wall height " + num(end_height_m) + " m; need > 0");
  WallLines w;
  auto& t = w.terrain;
  auto push = [&t](double x, double z) {
    t.x.push_back(x);
    t.z.push_back(z);
  };
  const double x0 = body.x_begin_m, x1 = body.x_end_m;
  for (std::size_t i = 0; i < ground.size() && ground.x[i] < x0 - kStationEps; ++i)
    push(ground.x[i], ground.z[i]);
  if (!t.x.empty()) push(x0, body.top.z.front());  // head scarp: step down to the base
  for (std::size_t i = 0; i < body.base.size(); ++i) push(body.base.x[i], body.base.z[i]);
  const bool beyond = ground.x.back() > x1 + kStationEps;
  if (beyond) push(x1, body.top.z.back());  // step up to the ground beyond the body
  for (std::size_t i = 0; i < ground.size(); ++i)
    if (ground.x[i] > x1 + kStationEps) push(ground.x[i], ground.z[i]);

  const double xl = t.x.front(), xr = t.x.back();
  const double zl = std::max(t.z.front(), ground.at(xl)) + end_height_m;
  const double zr = std::max(t.z.back(), ground.at(xr)) + end_height_m;
  w.left_end = Polyline{{xl, xl}, {t.z.front(), zl}};
  w.right_end = Polyline{{xr, xr}, {t.z.back(), zr}};
  return w;
}

WallIds add_walls(core::Walls& walls, const WallLines& lines, std::uint16_t material,
                  bool right_end) {
  // The terrain has a vertical step at each body end; core::Walls takes any polyline
  // without zero-length segments, so x need not increase there.
  WallIds ids;
  ids.terrain = walls.add_polyline(lines.terrain.x, lines.terrain.z, material);
  ids.left_end = walls.add_polyline(lines.left_end.x, lines.left_end.z, material);
  if (right_end) ids.right_end = walls.add_polyline(lines.right_end.x, lines.right_end.z, material);
  return ids;
}

std::vector<double> inclinations_deg(const Polyline& p) {
  std::vector<double> a;
  for (std::size_t i = 1; i < p.size(); ++i)
    a.push_back(std::atan2(std::abs(p.z[i] - p.z[i - 1]), p.x[i] - p.x[i - 1]) * 180.0 /
                std::numbers::pi);
  return a;
}

std::vector<int> zones_by_inclination(const Polyline& p, const std::vector<double>& breaks_deg) {
  if (!std::is_sorted(breaks_deg.begin(), breaks_deg.end()))
    throw ProfileError("zones: inclination breaks must be increasing");
  std::vector<int> z;
  for (double a : inclinations_deg(p))
    z.push_back(1 + static_cast<int>(std::upper_bound(breaks_deg.begin(), breaks_deg.end(), a) -
                                     breaks_deg.begin()));
  return z;
}

int zone_at(const Polyline& p, const std::vector<int>& segment_zones, double s) {
  auto it = std::upper_bound(p.x.begin(), p.x.end(), s);
  std::size_t k = static_cast<std::size_t>(it - p.x.begin());
  k = std::clamp<std::size_t>(k, 1, p.size() - 1);
  return segment_zones[k - 1];
}

std::vector<GroundMarker> place_markers(const std::vector<Marker>& markers,
                                        const Polyline& ground) {
  std::vector<GroundMarker> out;
  for (const auto& m : markers) {
    if (m.x < ground.x.front() - kStationEps || m.x > ground.x.back() + kStationEps)
      throw ProfileError("marker '" + m.name + "' at station " + num(m.x) +
                         " m lies outside the ground line [" + num(ground.x.front()) + ", " +
                         num(ground.x.back()) + "] m");
    out.push_back({m.name, m.x, ground.at(m.x)});
  }
  return out;
}

}  // namespace runout::profiles
