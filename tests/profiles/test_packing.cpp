// Disk packing: porosity, containment, overlap limit and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "profiles/packing.hpp"

namespace rp = runout::profiles;

namespace {

struct Poly {
  std::vector<double> x, y;
};

double segment_distance(double ax, double ay, double bx, double by, double px, double py) {
  const double dx = bx - ax, dy = by - ay;
  const double t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

bool inside(const Poly& p, double x, double y) {
  bool in = false;
  for (std::size_t k = 0, l = p.x.size() - 1; k < p.x.size(); l = k++)
    if ((p.y[k] > y) != (p.y[l] > y) &&
        x < p.x[l] + (y - p.y[l]) * (p.x[k] - p.x[l]) / (p.y[k] - p.y[l]))
      in = !in;
  return in;
}

// Checks every disk lies inside the polygon, no pair overlaps beyond the limit, and the
// reported porosity is 1 - disk area / polygon area.
void check_packing(const Poly& poly, const rp::Packing& pk, const rp::PackingOptions& opt) {
  ASSERT_GT(pk.size(), 100u);
  double area2 = 0.0;
  for (std::size_t k = 0; k < poly.x.size(); ++k) {
    const std::size_t l = (k + 1) % poly.x.size();
    area2 += poly.x[k] * poly.y[l] - poly.x[l] * poly.y[k];
  }
  double solid = 0.0;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < pk.size(); ++i) {
    EXPECT_GE(pk.r[i], opt.r_min_m);
    EXPECT_LE(pk.r[i], opt.r_max_m);
    solid += std::numbers::pi * pk.r[i] * pk.r[i];
    double dmin = 1e300;
    for (std::size_t k = 0; k < poly.x.size(); ++k) {
      const std::size_t l = (k + 1) % poly.x.size();
      dmin = std::min(
          dmin, segment_distance(poly.x[k], poly.y[k], poly.x[l], poly.y[l], pk.x[i], pk.y[i]));
    }
    // 1e-9 m: rounding of the projection onto the boundary (coordinates of order 100 m).
    if (!inside(poly, pk.x[i], pk.y[i]) || dmin < pk.r[i] - 1e-9) ++outside;
  }
  EXPECT_EQ(outside, 0u) << "disks crossing the polygon boundary";
  EXPECT_NEAR(pk.porosity, 1.0 - solid / (0.5 * std::abs(area2)), 1e-12);
  // Brute-force overlap check against the limit the packer promises.
  double worst = 0.0;
  for (std::size_t i = 0; i < pk.size(); ++i)
    for (std::size_t j = i + 1; j < pk.size(); ++j) {
      const double ov = pk.r[i] + pk.r[j] - std::hypot(pk.x[j] - pk.x[i], pk.y[j] - pk.y[i]);
      if (ov > 0.0) worst = std::max(worst, ov / std::min(pk.r[i], pk.r[j]));
    }
  EXPECT_LE(worst, opt.max_overlap_ratio + 1e-12);
  EXPECT_NEAR(worst, pk.max_overlap_ratio, 1e-12);
}

}  // namespace

TEST(Packing, RectangleReachesTargetPorosity) {
  const Poly rect{{0, 60, 60, 0}, {0, 0, 30, 30}};
  rp::PackingOptions opt;  // r 0.3-0.5 m (Malin field scale), target 0.15
  const rp::Packing pk = rp::pack_polygon(rect.x, rect.y, opt);
  // Tolerance 0.02: the brief's requirement; near-wall layers pack looser than the bulk,
  // so a bounded packing cannot match a bulk porosity exactly.
  EXPECT_NEAR(pk.porosity, 0.15, 0.02) << pk.note;
  EXPECT_TRUE(pk.within_tolerance) << pk.note;
  check_packing(rect, pk, opt);
}

TEST(Packing, MalinLikeTrapezoidReachesTargetPorosity) {
  // A 30 deg slope body 100 m long, 10 m thick at its head and 6 m at its toe (vertical),
  // with disks at half the field scale so that it holds some thousands of them.
  const double t = std::tan(30.0 * std::numbers::pi / 180.0);
  const Poly trap{{0, 100, 100, 0}, {0, -100 * t, -100 * t + 6, 10}};
  rp::PackingOptions opt;
  opt.r_min_m = 0.15;
  opt.r_max_m = 0.25;
  opt.seed = 7;
  const rp::Packing pk = rp::pack_polygon(trap.x, trap.y, opt);
  EXPECT_NEAR(pk.porosity, 0.15, 0.02) << pk.note;
  check_packing(trap, pk, opt);
}

TEST(Packing, SameSeedSamePackingOtherSeedOtherPacking) {
  const std::vector<double> px{0, 20, 20, 0}, py{0, 0, 10, 10};
  rp::PackingOptions opt;
  const rp::Packing a = rp::pack_polygon(px, py, opt);
  const rp::Packing b = rp::pack_polygon(px, py, opt);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]);
    EXPECT_EQ(a.r[i], b.r[i]);
  }
  opt.seed = 2;
  const rp::Packing c = rp::pack_polygon(px, py, opt);
  EXPECT_TRUE(c.size() != a.size() || c.x != a.x);
}

TEST(Packing, ThinLayerReportsWhyTheTargetIsMissed) {
  // 1.6 m thick with 0.6-1.0 m disks: two disk layers at most, far from bulk density.
  const std::vector<double> px{0, 50, 50, 0}, py{0, 0, 1.6, 1.6};
  rp::PackingOptions opt;
  const rp::Packing pk = rp::pack_polygon(px, py, opt);
  EXPECT_GT(pk.size(), 0u);
  if (!pk.within_tolerance) {
    EXPECT_NE(pk.note.find("diameters thick"), std::string::npos) << pk.note;
  }
}

TEST(Packing, UnitIntervalMapsTheFull64BitRange) {
  EXPECT_EQ(rp::unit_interval(0), 0.0);
  EXPECT_LT(rp::unit_interval(~0ull), 1.0);
  EXPECT_EQ(rp::unit_interval(1ull << 63), 0.5);
}

TEST(Packing, InvalidOptionsAreErrors) {
  const std::vector<double> px{0, 1, 1, 0}, py{0, 0, 1, 1};
  rp::PackingOptions opt;
  opt.r_min_m = 0.6;
  opt.r_max_m = 0.5;
  EXPECT_THROW(rp::pack_polygon(px, py, opt), rp::ProfileError);
  opt = {};
  opt.target_porosity = 1.2;
  EXPECT_THROW(rp::pack_polygon(px, py, opt), rp::ProfileError);
}
