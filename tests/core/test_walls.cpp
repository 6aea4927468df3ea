// Wall contacts: one contact per joint, no force spike over a kink.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {
// A disk settled with local damping on a floor made of `pieces`; returns the wall force
// magnitude divided by the disk's weight.
double settled_weight_ratio(const Walls& w, double x0, double y0 = 0.51) {
  const double r = 0.5, rho = 2000.0, g = 9.81;
  Particles p;
  p.add(x0, y0, r, rho);
  Settings s;
  s.local_damping = 0.7;
  s.dt_safety = 0.2;
  Simulation sim(p, w, table_of(linear_material(1e7, 0.5, 0.5)), s);
  sim.run(20000);
  double fx = 0.0, fy = 0.0;
  for (int k = 0; k < sim.walls().polyline_count(); ++k) {
    double ax, ay;
    sim.wall_force(k, ax, ay);
    fx += ax;
    fy += ay;
  }
  return std::hypot(fx, fy) / (disk_mass(rho, r) * g);
}
}  // namespace

// Across the joint of two collinear segments the disk centre projects onto the shared
// vertex: it must feel its weight once, not twice. After settling with local damping the
// residual acceleration is < 1e-6 g, so the ratio is 1 within 1e-6.
TEST(Walls, CollinearJointCountsOnce) {
  Walls one_polyline;
  one_polyline.add_polyline({-5.0, 0.0, 5.0}, {0.0, 0.0, 0.0});
  EXPECT_NEAR(settled_weight_ratio(one_polyline, 0.0), 1.0, 1e-6);
  // Slightly off the joint, and on a polyline with many short segments.
  EXPECT_NEAR(settled_weight_ratio(one_polyline, 1e-9), 1.0, 1e-6);
  Walls fine;
  fine.add_polyline({-2.0, -1.0, -0.25, 0.0, 0.25, 1.0, 2.0}, {0, 0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(settled_weight_ratio(fine, 0.0), 1.0, 1e-6);
}

// Rolling slowly over a convex 10 degree kink: the contact passes from segment to vertex
// to segment. The normal force on a slow disk is m g cos(slope) minus a centripetal term
// (v^2/R ~ 1 % of g here), so it must never exceed m g by more than 2 %, and must not jump
// between steps by more than 1 % of m g (a double count would add 100 %).
TEST(Walls, NoForceSpikeOverConvexKink) {
  const double r = 0.5, rho = 2000.0, g = 9.81, v0 = 0.2;
  const double drop = std::tan(10.0 * kPi / 180.0) * 5.0;
  Walls w;
  w.add_polyline({-5.0, 0.0, 5.0}, {0.0, 0.0, -drop});
  Particles p;
  const double m = disk_mass(rho, r);
  Material mat = linear_material(1e7, 0.8, 0.3);
  p.add(-1.5, r - m * g / (2.0 * mat.emod), r, rho);  // static overlap, kn = 2 E* on a wall
  p.vx[0] = v0;
  p.omega[0] = -v0 / r;
  Settings s;
  s.dt_safety = 0.2;
  Simulation sim(p, w, table_of(mat), s);
  const double weight = m * g;
  double fmax = 0.0, jump = 0.0, prev = -1.0;
  sim.step();
  while (sim.particles().x[0] < 1.5) {
    sim.step();
    const double f = wall_force_magnitude(sim, 0);
    fmax = std::max(fmax, f);
    if (prev >= 0.0) jump = std::max(jump, std::abs(f - prev));
    prev = f;
    ASSERT_LT(sim.time(), 60.0);
  }
  EXPECT_LT(fmax, 1.02 * weight);
  EXPECT_LT(jump, 0.01 * weight);
}

// A disk must not tunnel between two segments meeting at a concave corner: it rests in
// the corner touching both.
TEST(Walls, RestsInConcaveCorner) {
  Walls w;
  w.add_polyline({-3.0, 0.0, 3.0}, {3.0, 0.0, 3.0});  // 90 degree V
  EXPECT_NEAR(settled_weight_ratio(w, 0.0, 0.8), 1.0, 1e-6);
}

// The wall grid is kept from build to build while the walls stand still and the disks stay
// in the box it serves (16 skins beyond them), then made anew. A frictionless disk sliding
// at 5 m/s along a 200 m floor leaves that box many times over (the skin is 0.1 m: the
// box's margin is 1.6 m, and the disk slides 25 m). At static overlap and with no friction
// the floor carries exactly its weight: a step where the grid missed the floor would show a
// wall force of zero, so every step must see the weight within 1e-6 (round-off of the
// overlap), and the speed must stay 5 m/s within 1e-9 (nothing but the floor acts on it).
TEST(Walls, KeptWallGridFollowsADiskFarAcrossIt) {
  const double r = 0.5, rho = 2000.0, g = 9.81, v0 = 5.0;
  Walls w;
  w.add_polyline({-10.0, 0.0, 190.0}, {0.0, 0.0, 0.0});
  Particles p;
  const double m = disk_mass(rho, r);
  const Material mat = linear_material(1e7, 0.0, 0.0);
  p.add(0.0, r - m * g / (2.0 * mat.emod), r, rho);  // static overlap, kn = 2 E* on a wall
  p.vx[0] = v0;
  Settings s;
  s.dt_safety = 0.2;
  Simulation sim(p, w, table_of(mat), s);
  const double weight = m * g;
  std::uint64_t steps = 0;
  while (sim.particles().x[0] < 25.0) {
    sim.step();
    ++steps;
    ASSERT_NEAR(wall_force_magnitude(sim, 0), weight, 1e-6 * weight) << "at x = " << sim.particles().x[0];
    ASSERT_LT(sim.time(), 10.0);
  }
  EXPECT_NEAR(sim.particles().vx[0], v0, 1e-9);
  // The lists are rebuilt each time the disk has moved half a skin (0.05 m): ~500 times in
  // 25 m, so the grid's box (1.6 m beyond the disk) was left ~15 times.
  EXPECT_GE(sim.stats().rebuilds, 400u);
  EXPECT_GT(steps, sim.stats().rebuilds);
}
