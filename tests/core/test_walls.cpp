// Wall contacts: one contact per joint, no force spike over a kink.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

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

// PointProbe (the force pass's test of a disk's candidates) against the definition in
// walls.hpp, written out afresh: a segment owns the points that project strictly inside
// it, a vertex those beyond its incoming segment (t >= 1) and before its outgoing one
// (t <= 0). The walls have a convex and a concave kink, a collinear joint and a second
// polyline whose first vertex follows the first one's last in the vertex arrays (they
// must not be taken for a joint). Points are scattered around the walls and each is probed
// on random sorted subsets of the features, as the candidate lists are, so the probe's
// cache of projections is exercised in every order it meets. Same arithmetic, so the
// answers and the closest points must be exactly equal; and along any one polyline's
// collinear joint exactly one feature owns a point.
TEST(Walls, ProbeAgreesWithTheFeatureRegionsExactly) {
  Walls w;
  // Vertex 1 a collinear joint, vertex 2 a convex crest, vertex 3 a concave foot.
  w.add_polyline({-4.0, -1.0, 0.0, 2.0, 4.0}, {0.0, 0.0, 0.0, -1.0, -1.0});
  w.add_polyline({4.5, 7.0}, {0.5, -1.0});
  const auto nv = static_cast<std::int32_t>(w.vertex_count());
  auto t_of = [&](std::int32_t a, double px, double py) {
    const double ex = w.vx[a + 1] - w.vx[a], ey = w.vy[a + 1] - w.vy[a];
    return ((px - w.vx[a]) * ex + (py - w.vy[a]) * ey) / (ex * ex + ey * ey);
  };
  auto owns = [&](std::int32_t f, double px, double py, double& cx, double& cy) {
    const std::int32_t k = f >> 1;
    if (f & 1) {
      if (!w.has_segment(k)) return false;
      const double t = t_of(k, px, py);
      if (!(t > 0.0 && t < 1.0)) return false;
      cx = w.vx[k] + t * (w.vx[k + 1] - w.vx[k]);
      cy = w.vy[k] + t * (w.vy[k + 1] - w.vy[k]);
      return true;
    }
    if (w.has_incoming(k) && !(t_of(k - 1, px, py) >= 1.0)) return false;
    if (w.has_segment(k) && !(t_of(k, px, py) <= 0.0)) return false;
    cx = w.vx[k];
    cy = w.vy[k];
    return true;
  };
  std::vector<std::int32_t> features;  // every feature: vertices, and segment interiors
  for (std::int32_t k = 0; k < nv; ++k) {
    features.push_back(vertex_feature(k));
    if (w.has_segment(k)) features.push_back(segment_feature(k));
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-5.0, 8.0), uy(-2.0, 3.0);
  std::bernoulli_distribution take(0.5);
  std::vector<std::size_t> owned_by(static_cast<std::size_t>(2 * nv), 0);
  for (int n = 0; n < 4000; ++n) {
    const double px = ux(rng), py = uy(rng);
    for (int subset = 0; subset < 4; ++subset) {
      PointProbe probe(w, px, py);
      for (const std::int32_t f : features) {
        if (subset > 0 && !take(rng)) continue;
        double cx = 0.0, cy = 0.0, rx = 0.0, ry = 0.0;
        const bool got = probe.closest_point(f, cx, cy);
        const bool want = owns(f, px, py, rx, ry);
        ASSERT_EQ(got, want) << "feature " << f << " at (" << px << ", " << py << ")";
        if (!want) continue;
        ++owned_by[static_cast<std::size_t>(f)];
        ASSERT_EQ(cx, rx) << "feature " << f;
        ASSERT_EQ(cy, ry) << "feature " << f;
      }
    }
  }
  // Along the collinear joint (vertex 1, between segments 0 and 1, on y = 0) exactly one of
  // the three features owns each point that projects onto (-4, 0): the vertex's region is
  // the single line x = -1.
  std::uniform_real_distribution<double> along(-3.999, -0.001);
  for (int n = 0; n < 2000; ++n) {
    const double px = n % 10 == 0 ? -1.0 : along(rng), py = uy(rng);
    PointProbe probe(w, px, py);
    double cx, cy, rx, ry;
    int n_own = 0;
    for (const std::int32_t f : {segment_feature(0), vertex_feature(1), segment_feature(1)}) {
      const bool got = probe.closest_point(f, cx, cy);
      ASSERT_EQ(got, owns(f, px, py, rx, ry)) << "feature " << f << " at (" << px << ", " << py << ")";
      if (got) ++owned_by[static_cast<std::size_t>(f)];
      n_own += got ? 1 : 0;
    }
    ASSERT_EQ(n_own, 1) << "at (" << px << ", " << py << ")";
  }
  // The scatter reaches every feature's region (else a branch of the probe went untested).
  for (const std::int32_t f : features) EXPECT_GT(owned_by[f], 0u) << "feature " << f;
}
