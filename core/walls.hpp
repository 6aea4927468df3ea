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
/// segments, which their interiors need too; a disk's candidates are sorted by feature, so
/// neighbours follow each other). The same arithmetic, so the same bits.
class PointProbe {
 public:
  PointProbe(const Walls& w, double px, double py) : w_(w), px_(px), py_(py) {}
  [[gnu::always_inline]] bool closest_point(std::int32_t feature, double& cx, double& cy) {
    const std::int32_t k = feature >> 1;
    if (feature & 1) {
      const double t = project(k);
      if (!(t > 0.0 && t < 1.0)) return false;
      cx = w_.vx[k] + t * (w_.vx[k + 1] - w_.vx[k]);
      cy = w_.vy[k] + t * (w_.vy[k + 1] - w_.vy[k]);
      return true;
    }
    if (w_.has_incoming(k) && project(k - 1) < 1.0) return false;
    if (w_.has_segment(k) && project(k) > 0.0) return false;
    cx = w_.vx[k];
    cy = w_.vy[k];
    return true;
  }

 private:
  // Projection parameter of the point on the segment from vertex a to vertex a+1.
  [[gnu::always_inline]] double project(std::int32_t a) {
    for (int m = 0; m < kKept; ++m)
      if (seg_[m] == a) return t_[m];
    const double ex = w_.vx[a + 1] - w_.vx[a], ey = w_.vy[a + 1] - w_.vy[a];
    const double t = ((px_ - w_.vx[a]) * ex + (py_ - w_.vy[a]) * ey) / (ex * ex + ey * ey);
    seg_[next_] = a;
    t_[next_] = t;
    next_ = (next_ + 1) % kKept;
    return t;
  }
  static constexpr int kKept = 2;
  const Walls& w_;
  double px_, py_;
  std::int32_t seg_[kKept] = {-1, -1};
  double t_[kKept] = {0.0, 0.0};
  int next_ = 0;
};

}  // namespace runout::core
