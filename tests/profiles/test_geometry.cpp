// Profile geometry: simplification tolerance, soil body checks, walls and zones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/walls.hpp"
#include "profiles/geometry.hpp"

namespace rp = runout::profiles;

namespace {

// A wavy, steepening slope sampled every 0.5 m (801 points over 400 m).
rp::Polyline synthetic_slope() {
  rp::Polyline p;
  for (int i = 0; i <= 800; ++i) {
    const double x = 0.5 * i;
    p.x.push_back(x);
    p.z.push_back(900.0 - 0.4 * x - 0.0008 * x * x + 1.5 * std::sin(x / 9.0) +
                  0.2 * std::sin(x / 1.3));
  }
  return p;
}

double deg(double d) { return d * std::numbers::pi / 180.0; }

// Slope made of segments at the given inclinations [deg], each 50 m long horizontally.
rp::Polyline stepped_slope(std::initializer_list<double> angles_deg) {
  rp::Polyline p{{0.0}, {500.0}};
  for (double a : angles_deg) {
    p.x.push_back(p.x.back() + 50.0);
    p.z.push_back(p.z.back() - 50.0 * std::tan(deg(a)));
  }
  return p;
}

std::string message_of(auto&& f) {
  try {
    f();
  } catch (const rp::ProfileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ProfileError";
  return {};
}

}  // namespace

TEST(Simplify, MaxDeviationWithinTolerance) {
  const rp::Polyline p = synthetic_slope();
  for (double tol : {0.02, 0.1, 0.5}) {
    const rp::Simplified s = rp::simplify(p, tol);
    // CGAL stops before a removal whose squared distance exceeds tol^2, so the bound is
    // exact; 1e-9 m allows for rounding in the distance computations.
    EXPECT_LE(s.deviation.perpendicular_m, tol + 1e-9) << "tol " << tol;
    // Recomputed independently of the result's own report.
    EXPECT_DOUBLE_EQ(rp::deviation(p, s.line).perpendicular_m, s.deviation.perpendicular_m);
    // Vertical deviation <= perpendicular / cos(steepest segment).
    double steepest = 0.0;
    for (double a : rp::inclinations_deg(s.line)) steepest = std::max(steepest, a);
    EXPECT_LE(s.deviation.vertical_m, tol / std::cos(deg(steepest)) + 1e-9);
    EXPECT_LT(s.line.size(), p.size());
    EXPECT_EQ(s.line.x.front(), p.x.front());
    EXPECT_EQ(s.line.x.back(), p.x.back());
  }
  // A tighter tolerance keeps more points.
  EXPECT_GT(rp::simplify(p, 0.02).line.size(), rp::simplify(p, 0.5).line.size());
}

TEST(Simplify, ZeroToleranceKeepsEveryPoint) {
  const rp::Polyline p = synthetic_slope();
  const rp::Simplified s = rp::simplify(p, 0.0);
  EXPECT_EQ(s.line.size(), p.size());
  EXPECT_EQ(s.deviation.perpendicular_m, 0.0);
}

TEST(SoilBody, UniformThicknessHasAreaThicknessTimesLength) {
  const rp::Polyline g = stepped_slope({40, 30, 20, 10});
  const double h = 1.6;
  const rp::SoilBody b = rp::build_body(g, rp::offset_down(g, h), 20.0, 170.0, 1.0);
  // Vertical offset: area = h * length exactly; 1e-9 relative for the shoelace sum of
  // coordinates of order 500 m.
  EXPECT_NEAR(b.area_m2, h * 150.0, 1e-9 * 500.0 * 150.0);
  EXPECT_NEAR(b.min_thickness_m, h, 1e-12 * 500.0);
  EXPECT_NEAR(b.mean_thickness_m, h, 1e-9);
  // Counter-clockwise: positive signed area.
  double a2 = 0.0;
  for (std::size_t k = 0; k < b.px.size(); ++k) {
    const std::size_t l = (k + 1) % b.px.size();
    a2 += b.px[k] * b.pz[l] - b.px[l] * b.pz[k];
  }
  EXPECT_GT(a2, 0.0);
}

TEST(SoilBody, BaseAboveGroundNamesTheStation) {
  const rp::Polyline g{{0, 10, 20, 30}, {10, 9, 8, 7}};
  const rp::Polyline base{{0, 10, 20, 30}, {8, 9.5, 6, 5}};  // above ground at x = 10
  const std::string m = message_of([&] { rp::build_body(g, base, 0.0, 30.0, 0.5); });
  EXPECT_NE(m.find("station 10 m"), std::string::npos) << m;
  EXPECT_NE(m.find("above the ground"), std::string::npos) << m;
}

TEST(SoilBody, TooThinForAParticleNamesTheStation) {
  const rp::Polyline g{{0, 10, 20, 30}, {10, 9, 8, 7}};
  const rp::Polyline base{{0, 10, 20, 30}, {8, 7, 7.6, 5}};  // 0.4 m thick at x = 20
  const std::string m = message_of([&] { rp::build_body(g, base, 0.0, 30.0, 1.0); });
  EXPECT_NE(m.find("0.4 m thick at station 20 m"), std::string::npos) << m;
  EXPECT_NE(m.find("particle diameter"), std::string::npos) << m;
}

TEST(SoilBody, RangeOutsideTheProfileIsAnError) {
  const rp::Polyline g{{0, 10}, {10, 9}};
  EXPECT_THROW(rp::build_body(g, rp::offset_down(g, 2.0), -5.0, 10.0, 0.5), rp::ProfileError);
  EXPECT_THROW(rp::build_body(g, rp::offset_down(g, 2.0), 6.0, 6.0, 0.5), rp::ProfileError);
}

TEST(Walls, TerrainStepsDownToTheBaseUnderTheBodyAndEndWallsStandUp) {
  const rp::Polyline g = stepped_slope({40, 30, 20, 10});
  const double h = 1.6, x0 = 20.0, x1 = 170.0, wall_h = 5.0;
  const rp::SoilBody b = rp::build_body(g, rp::offset_down(g, h), x0, x1, 1.0);
  const rp::WallLines w = rp::make_wall_lines(g, b, wall_h);
  // Between the steps the terrain is the base, 1.6 m under the ground; elsewhere the ground.
  for (std::size_t k = 0; k < w.terrain.size(); ++k) {
    const double x = w.terrain.x[k], z = w.terrain.z[k];
    const bool at_step = std::abs(x - x0) < 1e-12 || std::abs(x - x1) < 1e-12;
    if (!at_step && x > x0 && x < x1) {
      EXPECT_NEAR(z, g.at(x) - h, 1e-9);
    }
    if (x < x0 || x > x1) {
      EXPECT_NEAR(z, g.at(x), 1e-9);
    }
  }
  EXPECT_EQ(w.terrain.x.front(), g.x.front());
  EXPECT_EQ(w.terrain.x.back(), g.x.back());
  EXPECT_NEAR(w.left_end.z[1] - w.left_end.z[0], wall_h, 1e-12);
  EXPECT_NEAR(w.right_end.z[1] - w.right_end.z[0], wall_h, 1e-12);
  runout::core::Walls walls;
  const rp::WallIds ids = rp::add_walls(walls, w, 0);
  EXPECT_EQ(walls.polyline_count(), 3);
  EXPECT_EQ(ids.terrain, 0);
}

TEST(Zones, AutomaticClassesOfTheFourMalinInclinations) {
  const rp::Polyline g = stepped_slope({40, 30, 20, 10, 18});
  const std::vector<int> z = rp::zones_by_inclination(g);
  EXPECT_EQ(z, (std::vector<int>{4, 3, 2, 1, 2}));
  EXPECT_EQ(rp::zone_at(g, z, 25.0), 4);
  EXPECT_EQ(rp::zone_at(g, z, 175.0), 1);
  // User breaks.
  EXPECT_EQ(rp::zones_by_inclination(g, {25.0}), (std::vector<int>{2, 2, 1, 1, 1}));
}

TEST(Markers, PlacedOnTheGround) {
  const rp::Polyline g{{0, 10}, {10, 8}};
  const auto m = rp::place_markers({{"road", 5.0}}, g);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].z, 9.0);
  EXPECT_THROW(rp::place_markers({{"off", 11.0}}, g), rp::ProfileError);
}
