#pragma once
// Profile geometry: simplification, the soil body between ground and its base, wall
// polylines for the kernel, zones by inclination and markers. x is the horizontal
// station [m] (increasing), z the elevation [m].
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/walls.hpp"
#include "profiles/profile_csv.hpp"

namespace runout::profiles {

/// An x-monotone polyline (a profile line).
struct Polyline {
  std::vector<double> x;  ///< station, strictly increasing [m]
  std::vector<double> z;  ///< elevation [m]
  [[nodiscard]] std::size_t size() const { return x.size(); }
  /// Elevation at station s by linear interpolation [m] (clamped at the ends).
  [[nodiscard]] double at(double s) const { return interpolate(x, z, s); }
};

/// Largest distances of the original points from a simplified line.
struct Deviation {
  double perpendicular_m = 0.0;  ///< largest distance to the simplified segment [m]
  double vertical_m = 0.0;       ///< largest |z - z_simplified(x)| [m]
  std::size_t worst_index = 0;   ///< original point with the largest perpendicular distance
};

struct Simplified {
  Polyline line;
  Deviation deviation;
};

/// Simplifies a profile so that no original point lies farther than tolerance_m
/// (perpendicular distance) from the simplified line. Uses CGAL Polyline_simplification_2
/// (Squared_distance_cost: the largest squared distance of the original points between
/// the neighbours of a candidate vertex to their new segment; Stop_above_cost_threshold at
/// tolerance_m^2). The end points are kept. A vertical tolerance follows from it: on a
/// segment inclined at theta the vertical deviation is at most tolerance_m / cos(theta).
Simplified simplify(const Polyline& p, double tolerance_m);

/// Deviation of the original points from a line through a subset of them (x-monotone).
Deviation deviation(const Polyline& original, const Polyline& simplified);

/// The base polyline ground minus a uniform thickness measured vertically [m].
Polyline offset_down(const Polyline& ground, double thickness_m);

/// The soil body: the region between the ground and a base line (bedrock, ground minus a
/// thickness, or a slip surface) over stations [x_begin, x_end].
struct SoilBody {
  double x_begin_m = 0.0, x_end_m = 0.0;
  Polyline top;                  ///< ground over the range [m]
  Polyline base;                 ///< base over the range [m], at the union of both lines' stations
  std::vector<double> px, pz;    ///< polygon, counter-clockwise, no repeated closing vertex [m]
  double area_m2 = 0.0;          ///< per metre of width [m^2]
  double min_thickness_m = 0.0;  ///< smallest vertical thickness [m]
  double min_thickness_station_m = 0.0;
  double mean_thickness_m = 0.0;  ///< area / length [m]
};

/// Builds the soil body and checks it with CGAL (simple, counter-clockwise, area > 0).
/// Throws ProfileError naming the station where the base is above the ground, or where
/// the vertical thickness is below min_thickness_m (e.g. one particle diameter), or when
/// the range lies outside either line.
SoilBody build_body(const Polyline& ground, const Polyline& base, double x_begin_m, double x_end_m,
                    double min_thickness_m);

/// Wall polylines for the kernel: the terrain (ground before the body, a vertical step
/// down to the base at x_begin (head scarp), the base under the body, a step up at x_end,
/// the ground beyond) and vertical walls at both ends of the domain.
struct WallLines {
  Polyline terrain;
  Polyline left_end, right_end;  ///< vertical segments (two points each)
};

/// end_height_m: height of the domain-end walls above the terrain's end points [m].
WallLines make_wall_lines(const Polyline& ground, const SoilBody& body, double end_height_m);

/// Indices of the polylines added to a core::Walls.
struct WallIds {
  int terrain = -1, left_end = -1, right_end = -1;
};
/// Adds the terrain and the end walls; without right_end the downstream end is open
/// (WallIds::right_end stays -1).
WallIds add_walls(core::Walls& walls, const WallLines& lines, std::uint16_t material,
                  bool right_end = true);

/// Inclination of each segment [deg], 0 = horizontal, always >= 0.
std::vector<double> inclinations_deg(const Polyline& p);

/// Zone of each segment by inclination: zone = 1 + number of breaks <= inclination.
/// The default breaks 15, 25, 35 deg separate the four inclination classes of the Malin
/// slope (10, 20, 30, 40 deg; malin-site-facts.md, paper Fig. 2 caption and text).
std::vector<int> zones_by_inclination(const Polyline& p,
                                      const std::vector<double>& breaks_deg = {15.0, 25.0, 35.0});

/// Zone at station s given per-segment zones (the segment that contains s).
int zone_at(const Polyline& p, const std::vector<int>& segment_zones, double s);

/// A marker placed on the ground line.
struct GroundMarker {
  std::string name;
  double x = 0.0;  ///< [m]
  double z = 0.0;  ///< ground elevation at x [m]
};
std::vector<GroundMarker> place_markers(const std::vector<Marker>& markers, const Polyline& ground);

}  // namespace runout::profiles
