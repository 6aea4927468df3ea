#pragma once
// Rigid walls as polylines of line segments. A disk touches a wall at a segment interior
// or at a vertex. Each vertex is one contact feature shared by the two segments that meet
// there, so a disk resting across a joint is counted once (see closest_feature()).
#include <cstdint>
#include <vector>

namespace runout::core {

struct Walls {
  std::vector<double> vx, vy;            ///< vertex positions [m]
  std::vector<std::int32_t> polyline;    ///< polyline index of each vertex
  std::vector<std::uint16_t> material;   ///< material of each polyline
  std::vector<double> velocity_x, velocity_y;  ///< rigid translation of each polyline [m/s]
  std::vector<std::int32_t> first_vertex;      ///< first vertex of each polyline (size+1 entries)

  Walls() { first_vertex.push_back(0); }

  /// Adds an open polyline through the points (px[k], py[k]) [m]; returns its index.
  /// Needs at least two points and no zero-length segment.
  int add_polyline(const std::vector<double>& px, const std::vector<double>& py,
                   std::uint16_t mat = 0);
  /// Adds a single segment from (x0, y0) to (x1, y1) [m].
  int add_segment(double x0, double y0, double x1, double y1, std::uint16_t mat = 0);

  [[nodiscard]] int polyline_count() const { return static_cast<int>(material.size()); }
  [[nodiscard]] std::size_t vertex_count() const { return vx.size(); }
  /// True if a segment starts at vertex k (k is not the last vertex of its polyline).
  [[nodiscard]] bool has_segment(std::int32_t k) const {
    return k + 1 < static_cast<std::int32_t>(vx.size()) && polyline[k + 1] == polyline[k];
  }
  /// True if a segment ends at vertex k.
  [[nodiscard]] bool has_incoming(std::int32_t k) const {
    return k > 0 && polyline[k - 1] == polyline[k];
  }
  /// Moves every vertex of polyline p by (dx, dy) [m].
  void translate(int p, double dx, double dy);
};

/// A contact feature of a wall: vertex k (code 2k) or the interior of the segment that
/// starts at vertex k (code 2k+1). Adjacent features along a polyline differ by one.
inline std::int32_t vertex_feature(std::int32_t k) { return 2 * k; }
inline std::int32_t segment_feature(std::int32_t k) { return 2 * k + 1; }

/// Closest point of feature f to the point (px, py). Returns false when (px, py) is not
/// in the feature's region: a segment owns the points that project strictly inside it
/// (0 < t < 1); a vertex owns those that project beyond the end of its incoming segment
/// (t >= 1) and before the start of its outgoing one (t <= 0). At a joint of collinear
/// segments the vertex region is a single ray, so one and only one feature applies.
bool closest_point(const Walls& w, std::int32_t feature, double px, double py, double& cx,
                   double& cy);

/// closest_point() for one point and several features: each segment's projection parameter
/// is worked out once and kept for the next features (a vertex needs those of its two
/// segments at most, which their interiors need too; a disk's candidates are sorted by
/// feature, so neighbours follow each other). The same arithmetic, so the same bits
/// (`Walls.ProbeAgreesWithTheFeatureRegionsExactly`).
class PointProbe {
 public:
  PointProbe(const Walls& w, double px, double py)
      : vx_(w.vx.data()), vy_(w.vy.data()), poly_(w.polyline.data()),
        nv_(static_cast<std::int32_t>(w.vx.size())), px_(px), py_(py) {}
  [[gnu::always_inline]] bool closest_point(std::int32_t feature, double& cx, double& cy) {
    const std::int32_t k = feature >> 1;
    if (feature & 1) {
      const double t = project(k);
      if (!(t > 0.0 && t < 1.0)) return false;
      cx = vx_[k] + t * (vx_[k + 1] - vx_[k]);
      cy = vy_[k] + t * (vy_[k + 1] - vy_[k]);
      return true;
    }
    // Walls::has_incoming() and has_segment(), on the probe's own pointers. Either test
    // rules the vertex out; the one already projected goes first, which gives the same
    // answer with fewer projections: over a segment's interior, its first vertex needs only
    // that segment's projection (which the interior needs next) and its last none.
    const bool in = k > 0 && poly_[k - 1] == poly_[k];
    const bool out = k + 1 < nv_ && poly_[k + 1] == poly_[k];
    if (in && kept(k - 1) && project(k - 1) < 1.0) return false;
    if (out && project(k) > 0.0) return false;
    if (in && project(k - 1) < 1.0) return false;
    cx = vx_[k];
    cy = vy_[k];
    return true;
  }

 private:
  [[gnu::always_inline]] bool kept(std::int32_t a) const { return seg_[0] == a || seg_[1] == a; }
  // Projection parameter of the point on the segment from vertex a to vertex a+1.
  [[gnu::always_inline]] double project(std::int32_t a) {
    if (seg_[0] == a) return t_[0];
    if (seg_[1] == a) return t_[1];
    const double ex = vx_[a + 1] - vx_[a], ey = vy_[a + 1] - vy_[a];
    const double t = ((px_ - vx_[a]) * ex + (py_ - vy_[a]) * ey) / (ex * ex + ey * ey);
    seg_[next_] = a;
    t_[next_] = t;
    next_ ^= 1;
    return t;
  }
  // Raw pointers, not the Walls: through the vectors the compiler reloaded each data pointer
  // after every store to the probe's cache.
  const double* vx_;
  const double* vy_;
  const std::int32_t* poly_;
  std::int32_t nv_;
  double px_, py_;
  std::int32_t seg_[2] = {-1, -1};  // the last two segments projected, and their parameters
  double t_[2] = {0.0, 0.0};
  int next_ = 0;
};

}  // namespace runout::core
