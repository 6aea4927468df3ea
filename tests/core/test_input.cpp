// Bad input gets a clear error (InputError with the value and the limit), never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {
std::string error_of(Particles p, Settings s = {}, Material m = linear_material(1e7, 0.5)) {
  try {
    Walls w;
    w.add_segment(-10, -5, 10, -5);
    Simulation sim(std::move(p), std::move(w), table_of(m), s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
Particles one(double x, double y, double r, double rho) {
  Particles p;
  p.add(x, y, r, rho);
  return p;
}
}  // namespace

TEST(Input, NonFinitePosition) {
  const std::string e = error_of(one(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.5, 2000));
  EXPECT_NE(e.find("particle 0"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(Input, InfiniteVelocity) {
  Particles p = one(0, 0, 0.5, 2000);
  p.vx[0] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(p).find("velocity"), std::string::npos);
}

TEST(Input, NonPositiveRadius) {
  const std::string e = error_of(one(0, 0, -0.1, 2000));
  EXPECT_NE(e.find("radius -0.1"), std::string::npos) << e;
  EXPECT_NE(e.find("need > 0"), std::string::npos) << e;
}

TEST(Input, NonPositiveDensity) {
  const std::string e = error_of(one(0, 0, 0.5, 0.0));
  EXPECT_NE(e.find("mass 0"), std::string::npos) << e;
}

TEST(Input, OverlapBeyondTolerance) {
  Particles p;
  p.add(0.0, 0.0, 0.5, 2000);
  p.add(0.8, 0.0, 0.5, 2000);  // overlap 0.2 m = 40 % of the radius
  const std::string e = error_of(p);
  EXPECT_NE(e.find("particles 0 and 1 overlap by 0.2 m"), std::string::npos) << e;
  EXPECT_NE(e.find("limit is 10 %"), std::string::npos) << e;
}

TEST(Input, TimeStepAboveStableLimit) {
  Particles p = one(0, 0, 0.5, 2000);
  Settings s;
  s.dt = 1.0;
  const std::string e = error_of(p, s);
  EXPECT_NE(e.find("above the stable limit"), std::string::npos) << e;
  // The stated limit is the one the kernel computes.
  Walls w;
  w.add_segment(-10, -5, 10, -5);
  const double limit = stable_time_step(p, w, table_of(linear_material(1e7, 0.5)), ContactLaw::Linear);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", limit);
  EXPECT_NE(e.find(buf), std::string::npos) << e << " vs " << buf;
}

TEST(Input, BadMaterial) {
  Material m = linear_material(-1.0, 0.5);
  const std::string e = error_of(one(0, 0, 0.5, 2000), Settings{}, m);
  EXPECT_NE(e.find("emod"), std::string::npos) << e;
}

TEST(Input, BadWallPolyline) {
  Walls w;
  EXPECT_THROW(w.add_polyline({0.0}, {0.0}), InputError);
  EXPECT_THROW(w.add_polyline({0.0, 0.0}, {1.0, 1.0}), InputError);
  EXPECT_THROW(w.add_polyline({0.0, std::nan("")}, {1.0, 1.0}), InputError);
}
