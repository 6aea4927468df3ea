// Pore-water forces (core/pore_water.hpp): buoyancy, seepage and drag per particle, the
// weight of a submerged column, limit equilibrium of a disk and of a bonded layer on an
// inclined frictional base dry and saturated, the energy ledger, and bond degradation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

constexpr double kG = 9.81, kRhoS = 2650.0, kRhoW = 1000.0;

double deg(double d) { return d * kPi / 180.0; }

std::size_t index_of(const Simulation& sim, std::uint32_t id) {
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().id[i] == id) return i;
  return sim.particles().size();
}

// A phreatic surface far above everything, flat in the simulation frame.
PoreWater flat_water_table(double y, PoreWater::Seepage seepage) {
  PoreWater w;
  w.surface_x_m = {-1e3, 1e3};
  w.surface_y_m = {y, y};
  w.seepage = seepage;
  return w;
}

// A slope of angle beta is modelled by a horizontal base and gravity tilted by beta
// (downhill = +x). The tilt is ramped from 0 over t_ramp with local damping on (quasi-
// static loading, no dynamic overshoot of the stuck shear springs); then damping is
// switched off. Returns nothing; the caller measures from there.
void tilt_gravity(Simulation& sim, double beta, double t_ramp) {
  const auto n = static_cast<std::uint64_t>(t_ramp / sim.dt());
  sim.set_local_damping(0.7);
  for (std::uint64_t k = 1; k <= n; ++k) {
    const double b = beta * static_cast<double>(k) / static_cast<double>(n);
    sim.set_gravity(kG * std::sin(b), -kG * std::cos(b));
    sim.step();
  }
  sim.set_local_damping(0.0);
}

// Mean x position and x velocity of the mobile particles.
void mean_motion(const Simulation& sim, double& x, double& vx) {
  const Particles& p = sim.particles();
  x = vx = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0.0) continue;
    x += p.x[i];
    vx += p.vx[i];
    ++n;
  }
  x /= n;
  vx /= n;
}

struct SlideResult {
  double displacement = 0.0;  ///< mean displacement over the observation window [m]
  double acceleration = 0.0;  ///< mean acceleration over the window [m/s^2]
};

// Tilts, then watches the particles for t_watch with no damping.
SlideResult watch(Simulation& sim, double beta, double t_watch) {
  tilt_gravity(sim, beta, 0.2);
  double x0, v0, x1, v1;
  mean_motion(sim, x0, v0);
  const double t0 = sim.time();
  sim.run(static_cast<std::uint64_t>(t_watch / sim.dt()));
  mean_motion(sim, x1, v1);
  return {x1 - x0, (v1 - v0) / (sim.time() - t0)};
}

// Coulomb friction mu between disk and base, normal and shear dashpots (ratio 0.7) to
// damp the contact.
Material base_material(double mu) { return linear_material(1e8, mu, 0.7, kRhoS); }

// One disk that cannot rotate (a sliding block; a free disk would roll) on a long
// frictional base, at its static overlap.
SlideResult single_disk(double beta, bool wet, double mu) {
  const double r = 0.05;
  const double weight = (kRhoS - (wet ? kRhoW : 0.0)) * kPi * r * r * kG;
  const double overlap = weight / 2e8;  // wall kn = 2 E* (L = R)
  Particles p;
  p.add(0.0, r - overlap, r, kRhoS);
  p.inv_inertia[0] = 0.0;
  Walls w;
  w.add_segment(-100.0, 0.0, 100.0, 0.0);
  Simulation sim(p, w, table_of(base_material(mu)), Settings{});
  if (wet) sim.set_pore_water(flat_water_table(10.0, PoreWater::Seepage::SlopeParallel));
  return watch(sim, beta, 0.5);
}

// Limit equilibrium of a rigid block of solid volume V on a plane of friction mu, dry or
// saturated with slope-parallel seepage (i = sin beta, seepage force on V): driving
// rho_s g V sin(beta) (weight less buoyancy plus seepage) against
// mu (rho_s - rho_w) g V cos(beta). The factor of safety and the sliding acceleration.
double factor_of_safety(double beta, bool wet, double mu) {
  const double buoyant = wet ? (kRhoS - kRhoW) / kRhoS : 1.0;
  return mu * buoyant / std::tan(beta);
}
double sliding_acceleration(double beta, bool wet, double mu) {
  const double buoyant = wet ? (kRhoS - kRhoW) / kRhoS : 1.0;
  return kG * (std::sin(beta) - mu * buoyant * std::cos(beta));
}

}  // namespace

// Forces on a free disk without contacts (Particles::fx excludes gravity, so it is the
// pore force alone): buoyancy -rho_w V g, slope-parallel seepage rho_w V (t.g) t along
// the phreatic segment above, nothing above the surface, flat beyond its end, fixed
// seepage rho_w |g| i V d, drag -drag V v. Tolerance: round-off (1e-12 relative).
TEST(PoreWater, ForcesOnAFreeDisk) {
  const double r = 0.1, v = kPi * r * r;
  const double th = deg(30.0);
  PoreWater w;
  w.surface_x_m = {0.0, 10.0, 20.0};
  w.surface_y_m = {10.0, 10.0 - 10.0 * std::tan(th), 10.0 - 10.0 * std::tan(th)};
  // Particles: under the sloping segment, above it, under the flat end, beyond the end.
  const std::vector<double> px = {5.0, 5.0, 15.0, 25.0}, py = {0.0, 9.0, 0.0, 0.0};
  Particles p;
  for (std::size_t k = 0; k < px.size(); ++k) p.add(px[k], py[k], r, kRhoS);
  Simulation sim(p, Walls{}, table_of(linear_material(1e7, 0.5)), Settings{});
  sim.set_pore_water(w);
  sim.prepare();
  const double fb = kRhoW * v * kG;  // buoyancy, upwards
  // Seepage on the 30-degree segment: downhill (+x, -y), magnitude rho_w g sin(30) V.
  const double tx = std::cos(th), ty = -std::sin(th);
  const double fs = kRhoW * kG * std::sin(th) * v;
  auto f = [&](std::uint32_t id, double& fx, double& fy) {
    fx = sim.particles().fx[index_of(sim, id)];
    fy = sim.particles().fy[index_of(sim, id)];
  };
  double fx, fy;
  f(0, fx, fy);
  EXPECT_NEAR(fx, fs * tx, 1e-12 * fb);
  EXPECT_NEAR(fy, fb + fs * ty, 1e-12 * fb);
  EXPECT_NEAR(std::hypot(fx, fy - fb), fs, 1e-12 * fb) << "seepage rho_w g i V, i = sin(theta)";
  f(1, fx, fy);
  EXPECT_EQ(fx, 0.0);
  EXPECT_EQ(fy, 0.0) << "above the phreatic surface: dry";
  f(2, fx, fy);
  EXPECT_NEAR(fx, 0.0, 1e-12 * fb);
  EXPECT_NEAR(fy, fb, 1e-12 * fb) << "flat segment: buoyancy only";
  f(3, fx, fy);
  EXPECT_NEAR(fy, fb, 1e-12 * fb) << "beyond the last vertex the surface continues flat";

  // Fixed seepage (direction normalised by the kernel) and drag on a moving disk.
  PoreWater fixed;
  fixed.saturated_all = true;
  fixed.seepage = PoreWater::Seepage::Fixed;
  fixed.seepage_dir_x = 3.0;
  fixed.seepage_dir_y = 4.0;
  fixed.seepage_gradient = 0.5;
  fixed.drag_kg_m3_s = 100.0;
  Particles q;
  q.add(0.0, 0.0, r, kRhoS);
  q.vx[0] = 2.0;
  Simulation moving(q, Walls{}, table_of(linear_material(1e7, 0.5)), Settings{});
  moving.set_pore_water(fixed);
  moving.prepare();
  const double fi = kRhoW * kG * 0.5 * v;
  EXPECT_NEAR(moving.particles().fx[0], 0.6 * fi - 100.0 * v * 2.0, 1e-12 * fb);
  EXPECT_NEAR(moving.particles().fy[0], fb + 0.8 * fi, 1e-12 * fb);
}

// Saturated debris above the phreatic surface (seepage_below_surface_only): buoyancy
// rho_w V g but no seepage, while a disk below the surface keeps both (same forces to
// round-off as ForcesOnAFreeDisk).
TEST(PoreWater, DebrisAboveTheSurfaceFeelsBuoyancyOnly) {
  const double r = 0.1, v = kPi * r * r;
  const double th = deg(30.0);
  PoreWater w;
  w.saturated_all = true;
  w.seepage_below_surface_only = true;
  w.surface_x_m = {0.0, 10.0};
  w.surface_y_m = {10.0, 10.0 - 10.0 * std::tan(th)};
  Particles p;
  p.add(5.0, 0.0, r, kRhoS);  // below the sloping surface
  p.add(5.0, 9.0, r, kRhoS);  // above it: debris that ran out over the ground
  Simulation sim(p, Walls{}, table_of(linear_material(1e7, 0.5)), Settings{});
  sim.set_pore_water(w);
  sim.prepare();
  const double fb = kRhoW * v * kG, fs = kRhoW * kG * std::sin(th) * v;
  const std::size_t below = index_of(sim, 0), above = index_of(sim, 1);
  EXPECT_NEAR(sim.particles().fx[below], fs * std::cos(th), 1e-12 * fb);
  EXPECT_NEAR(sim.particles().fy[below], fb - fs * std::sin(th), 1e-12 * fb);
  EXPECT_EQ(sim.particles().fx[above], 0.0);
  EXPECT_NEAR(sim.particles().fy[above], fb, 1e-12 * fb);
}

// Bad descriptions are refused with a message that names the field.
TEST(PoreWater, RefusesBadInput) {
  Particles p;
  p.add(0.0, 0.0, 0.1, kRhoS);
  Simulation sim(p, Walls{}, table_of(linear_material(1e7, 0.5)), Settings{});
  auto message = [&](const PoreWater& w) -> std::string {
    try {
      sim.set_pore_water(w);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  PoreWater w = flat_water_table(1.0, PoreWater::Seepage::SlopeParallel);
  w.surface_x_m = {0.0, 0.0};
  EXPECT_NE(message(w).find("increase strictly"), std::string::npos);
  w = PoreWater{};
  w.saturated_all = true;  // slope-parallel seepage without a surface to take it from
  EXPECT_NE(message(w).find("slope-parallel"), std::string::npos);
  w = flat_water_table(1.0, PoreWater::Seepage::None);
  w.rho_w_kg_m3 = 0.0;
  EXPECT_NE(message(w).find("rho_w"), std::string::npos);
  w = flat_water_table(1.0, PoreWater::Seepage::Fixed);
  EXPECT_NE(message(w).find("direction"), std::string::npos);
  w = flat_water_table(1.0, PoreWater::Seepage::None);
  w.drag_kg_m3_s = 1e12;  // drag dt / rho_s >> 1
  EXPECT_NE(message(w).find("unstable"), std::string::npos);
  w = flat_water_table(1.0, PoreWater::Seepage::None);
  w.porosity = 1.0;
  EXPECT_NE(message(w).find("porosity"), std::string::npos);
  EXPECT_FALSE(sim.has_pore_water());
}

// A packed column of disks in a box, at rest: the walls carry its weight. Dry that is
// sum rho_s g V; fully under water sum (rho_s - rho_w) g V; with the water table between
// two rows, only the disks below it lose rho_w g V; horizontal seepage of gradient i
// pushes the column sideways with rho_w g i sum V. The brief asks for 1 %; at rest (kinetic
// energy < 1e-12 of the potential scale) the residual is round-off, so 1e-4 is asserted.
TEST(PoreWater, SubmergedColumnWeighsItsBuoyantWeight) {
  Particles p;
  std::vector<double> volume;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 3; ++i) {
      const double r = (i + j) % 2 ? 0.045 : 0.05;
      p.add(0.06 + 0.1 * i + 0.005 * (j % 2), 0.05 + 0.1 * j, r, kRhoS);
    }
  Walls w;
  w.add_polyline({0.0, 0.0, 0.31, 0.31}, {1.5, 0.0, 0.0, 1.5});
  Settings s;
  s.local_damping = 0.7;
  Simulation sim(p, w, table_of(linear_material(1e8, 0.3, 0.3, kRhoS)), s);
  auto settle = [&]() { sim.run(static_cast<std::uint64_t>(1.5 / sim.dt())); };
  auto total = [&](auto&& take) {
    double sum = 0.0;
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      if (take(q.y[i])) sum += kPi * q.radius[i] * q.radius[i];
    return sum;
  };
  const double v_all = total([](double) { return true; });
  double fx, fy;

  settle();
  sim.wall_force(0, fx, fy);
  EXPECT_NEAR(-fy, kRhoS * kG * v_all, 1e-4 * kRhoS * kG * v_all) << "dry";

  PoreWater all;
  all.saturated_all = true;
  all.seepage = PoreWater::Seepage::None;
  sim.set_pore_water(all);
  settle();
  sim.wall_force(0, fx, fy);
  const double buoyant = (kRhoS - kRhoW) * kG * v_all;
  EXPECT_NEAR(-fy, buoyant, 1e-4 * buoyant) << "fully submerged";
  EXPECT_NEAR(-fy, buoyant, 0.01 * buoyant) << "the brief's 1 %";
  EXPECT_LT(sim.energy().kinetic(), 1e-12 * kRhoS * kG * v_all);

  // Water table in the middle of the widest gap between centre heights.
  std::vector<double> ys(sim.particles().y);
  std::sort(ys.begin(), ys.end());
  double gap = 0.0, y_table = 0.0;
  for (std::size_t k = 1; k < ys.size(); ++k)
    if (ys[k] - ys[k - 1] > gap && ys[k] > 0.3 && ys[k] < 0.6) {
      gap = ys[k] - ys[k - 1];
      y_table = 0.5 * (ys[k] + ys[k - 1]);
    }
  ASSERT_GT(gap, 0.02);
  sim.set_pore_water(flat_water_table(y_table, PoreWater::Seepage::None));
  settle();
  sim.wall_force(0, fx, fy);
  const double v_wet = total([&](double y) { return y < y_table; });
  ASSERT_GT(v_wet, 0.2 * v_all);
  ASSERT_LT(v_wet, 0.8 * v_all);
  const double partial = kRhoS * kG * v_all - kRhoW * kG * v_wet;
  EXPECT_NEAR(-fy, partial, 1e-4 * partial) << "water table at y = " << y_table;

  PoreWater seep = all;
  seep.seepage = PoreWater::Seepage::Fixed;
  seep.seepage_dir_x = 1.0;
  seep.seepage_gradient = 0.2;
  sim.set_pore_water(seep);
  settle();
  sim.wall_force(0, fx, fy);
  EXPECT_NEAR(fx, kRhoW * kG * 0.2 * v_all, 1e-4 * buoyant) << "horizontal seepage";
  EXPECT_NEAR(-fy, buoyant, 1e-4 * buoyant);
}

// A disk (no rotation) on an inclined base with friction mu = 0.5: dry it stands while
// tan(beta) < mu (26.6 deg); saturated with slope-parallel seepage the threshold drops to
// tan(beta) = mu (rho_s - rho_w)/rho_s (17.3 deg). Three degrees either side of each
// threshold: standing means no slip at all once loaded (< 1 um over 0.5 s: the stuck
// contact only carries its constant elastic shear), failing means sliding with the limit-
// equilibrium acceleration g (sin b - mu (rho'/rho_s) cos b), to 2 % (the ramp's local
// damping is off during the measurement; the remaining error is the contact's normal
// ringing and the step).
TEST(PoreWater, DiskOnInclineFailsWhereLimitEquilibriumSays) {
  const double mu = 0.5;
  const double dry = std::atan(mu);
  const double wet = std::atan(mu * (kRhoS - kRhoW) / kRhoS);
  EXPECT_NEAR(wet / deg(1.0), 17.29, 0.01);
  struct Case { double beta; bool wet; bool stands; };
  const Case cases[] = {{wet - deg(3.0), true, true},  {wet + deg(3.0), true, false},
                        {wet + deg(3.0), false, true}, {dry - deg(3.0), false, true},
                        {dry + deg(3.0), false, false}};
  for (const Case& c : cases) {
    ASSERT_EQ(factor_of_safety(c.beta, c.wet, mu) > 1.0, c.stands);
    const SlideResult r = single_disk(c.beta, c.wet, mu);
    const std::string what = (c.wet ? "saturated, beta = " : "dry, beta = ") +
                             std::to_string(c.beta / deg(1.0));
    if (c.stands) {
      EXPECT_LT(std::abs(r.displacement), 1e-6) << what;
    } else {
      const double a = sliding_acceleration(c.beta, c.wet, mu);
      EXPECT_GT(r.displacement, 0.05) << what;
      EXPECT_NEAR(r.acceleration, a, 0.02 * a) << what;
    }
  }
}

// An 'infinite slope': a bonded layer (3 rows x 40 disks, parallel bonds far stronger than
// the loads) on an inclined frictional base, dry and saturated with slope-parallel seepage.
// The bonds make the layer one rigid block, so it can only fail along the base, where only
// Coulomb friction acts (c = 0, phi = atan(mu)): the infinite-slope factor of safety
// FS = c/(gamma z sin b cos b) + (gamma'/gamma_sat) tan(phi)/tan(b) reduces to
// FS = (gamma'/gamma_sat) mu / tan(b), with gamma'/gamma_sat = (rho_s - rho_w)/rho_s in this
// per-solid-volume model (porosity = 0; 1 dry). The bond cohesion does not map to a
// base c here: it is the friction-only case. At b = 21 deg: FS_dry = 1.30 (stands),
// FS_sat = 0.81 (fails, accelerating as the block theory says); at b = 14 deg FS_sat = 1.25
// (stands). Tolerances as for the single disk.
TEST(PoreWater, BondedInfiniteSlopeFailsWhenSaturated) {
  const double mu = 0.5, r = 0.05;
  auto layer = [&](bool wet, double beta) {
    // Bonds ten times stiffer than the contacts: with pb_emod = E* the layer's undamped
    // bond vibrations let some base contacts stick for moments while the block slides
    // (mean base friction 0.497 instead of 0.5 measured), 2.5 % on the acceleration.
    Material m = base_material(mu);
    m.pb_emod = 1e9;
    m.pb_ten = 1e12;
    m.pb_coh = 1e12;
    const double weight = (kRhoS - (wet ? kRhoW : 0.0)) * kPi * r * r * kG;
    Particles p;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 40; ++i)
        p.add(i * 2.0001 * r, r + j * 2.0001 * r - (3 - j) * weight / 2e8, r, kRhoS);
    Walls w;
    w.add_segment(-1.0, 0.0, 100.0, 0.0);
    Simulation sim(p, w, table_of(m), Settings{});
    EXPECT_EQ(sim.install_bonds(1e-3 * r), static_cast<std::size_t>(40 * 2 + 39 * 3));
    if (wet) sim.set_pore_water(flat_water_table(10.0, PoreWater::Seepage::SlopeParallel));
    const SlideResult res = watch(sim, beta, 0.5);
    EXPECT_TRUE(sim.bond_breaks().empty());
    return res;
  };
  const double b21 = deg(21.0), b14 = deg(14.0);
  ASSERT_GT(factor_of_safety(b21, false, mu), 1.25);
  ASSERT_LT(factor_of_safety(b21, true, mu), 0.85);
  ASSERT_GT(factor_of_safety(b14, true, mu), 1.2);
  const SlideResult dry21 = layer(false, b21);
  EXPECT_LT(std::abs(dry21.displacement), 1e-6) << "dry, 21 deg: stands";
  const SlideResult wet14 = layer(true, b14);
  EXPECT_LT(std::abs(wet14.displacement), 1e-6) << "saturated, 14 deg: stands";
  const SlideResult wet21 = layer(true, b21);
  const double a = sliding_acceleration(b21, true, mu);
  EXPECT_GT(wet21.displacement, 0.05) << "saturated, 21 deg: fails";
  EXPECT_NEAR(wet21.acceleration, a, 0.02 * a);
}

// Energy ledger with pore water: a damped collapse of disks across a sloping water table
// with slope-parallel seepage and drag (particles enter the water as they fall). Buoyancy
// and seepage work (work_pore_water) and drag (dissipated_pore_drag) close the balance
// within 1 % of the dissipated energy, as Energy.BalanceClosesInDampedCollapse.
TEST(PoreWater, EnergyBalanceCloses) {
  Settings s;
  s.dt_safety = 0.2;
  Simulation sim = box_of_disks(linear_material(1e7, 0.5, 0.2, kRhoS), 10, 10, 1.0, s, 4242);
  PoreWater water;
  water.surface_x_m = {0.0, 10.0};
  water.surface_y_m = {7.0, 3.0};  // 22 degrees: seepage towards +x, down the table
  water.drag_kg_m3_s = 50.0;
  sim.set_pore_water(water);
  const double e0 = sim.energy().balance();
  sim.run(20000);
  const Energy e = sim.energy();
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_GT(e.dissipated_pore_drag, 0.0);
  EXPECT_NE(e.work_pore_water, 0.0);
  EXPECT_LT(std::abs(e.balance() - e0), 0.01 * e.dissipated());
}

// Pore water whose surface lies below every particle gives bit-identical numbers to a
// run without pore water (the pass adds exact zeros), and clearing it restores the dry
// path: the new parts cost nothing when they act on nothing.
TEST(PoreWater, WaterBelowEveryParticleIsBitIdentical) {
  auto make = [](bool water) {
    Particles p;
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) p.add(0.5 + i, 0.5 + j, 0.3 + 0.02 * ((i * 7 + j * 3) % 5), 2000.0);
    Walls w;
    w.add_polyline({0.0, 0.0, 6.0, 6.0}, {18.0, 0.0, 0.0, 18.0});
    Settings s;
    s.dt_safety = 0.2;
    Simulation sim(p, w, table_of(linear_material(1e7, 0.5, 0.2)), s);
    if (water) sim.set_pore_water(flat_water_table(-5.0, PoreWater::Seepage::SlopeParallel));
    sim.run(3000);
    return sim;
  };
  Simulation a = make(false), b = make(true);
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(a.particles().x[i], b.particles().x[i]);
    EXPECT_EQ(a.particles().y[i], b.particles().y[i]);
    EXPECT_EQ(a.particles().omega[i], b.particles().omega[i]);
  }
  EXPECT_EQ(a.energy().balance(), b.energy().balance());
  EXPECT_EQ(b.energy().work_pore_water, 0.0);
  b.clear_pore_water();
  a.run(500);
  b.run(500);
  EXPECT_EQ(a.particles().x.back(), b.particles().x.back());
}

// Bond degradation: two bonded disks pulled apart by a constant force at half the tensile
// strength hold; scaling the strength by 0.4 breaks the bond in tension within a few
// steps (the stress, 0.5 pb_ten, now exceeds 0.4 pb_ten). Factors < 0 are refused.
TEST(PoreWater, ScaledBondStrengthBreaksAStressedBond) {
  const double r = 0.5, ten = 1e5;
  Material m = linear_material(1e8, 0.5, 0.0);
  m.pb_emod = 1e8;
  m.pb_ten = ten;
  m.pb_coh = 1e12;
  Particles p;
  p.add(0.0, 0.0, r, 2000.0);
  p.add(2.0 * r, 0.0, r, 2000.0);
  p.fix(0);
  Settings s;
  s.gravity_y = 0.0;
  s.local_damping = 0.7;
  Simulation sim(p, Walls{}, table_of(m), s);
  ASSERT_EQ(sim.install_bonds(1e-3), 1u);
  const double area = 2.0 * r;  // A_bar = 2 R t
  sim.set_external_force(1, 0.5 * ten * area, 0.0);
  sim.run(20000);
  ASSERT_EQ(sim.bonds().size(), 1u) << "at half its strength the bond holds";
  EXPECT_THROW(sim.scale_bond_strength(-1.0), InputError);
  sim.scale_bond_strength(0.4);
  sim.run(10);
  ASSERT_EQ(sim.bond_breaks().size(), 1u);
  EXPECT_EQ(sim.bond_breaks()[0].mode, 1) << "tension";
}

// The kernel's table of the phreatic surface (PhreaticTable) gives phreatic_surface()'s
// numbers bit for bit, on a polyline of uneven segments: before the first vertex, on every
// vertex, inside every segment and beyond the last. A difference would be a change of the
// physics, not round-off, so the comparison is exact.
TEST(PoreWater, PhreaticTableMatchesTheSurfaceBitForBit) {
  PoreWater w;
  w.surface_x_m = {-3.0, 0.0, 0.7, 4.1, 4.15, 12.0};
  w.surface_y_m = {5.0, 4.2, 4.9, 1.3, 1.31, -2.0};
  const PhreaticTable t(w);
  std::vector<double> xs{-10.0, 20.0};
  for (std::size_t k = 0; k < w.surface_x_m.size(); ++k) {
    xs.push_back(w.surface_x_m[k]);
    if (k + 1 < w.surface_x_m.size())
      for (double f : {1e-9, 0.25, 0.5, 0.999})
        xs.push_back(w.surface_x_m[k] + f * (w.surface_x_m[k + 1] - w.surface_x_m[k]));
  }
  // With the hint of the call before (pore_pass() keeps one per block of disks): in order,
  // backwards, and jumping about (every fifth point).
  std::vector<double> order = xs;
  order.insert(order.end(), xs.rbegin(), xs.rend());
  for (std::size_t k = 0; k < xs.size(); ++k) order.push_back(xs[(5 * k) % xs.size()]);
  std::size_t hint = 0;
  for (const double x : order) {
    double y0 = 0, tx0 = 0, ty0 = 0, y1 = 0, tx1 = 0, ty1 = 0, y2 = 0, tx2 = 0, ty2 = 0;
    phreatic_surface(w, x, y0, tx0, ty0);
    t.at(x, y1, tx1, ty1);
    t.at(x, y2, tx2, ty2, hint);
    EXPECT_EQ(y0, y1) << "x = " << x;
    EXPECT_EQ(tx0, tx1) << "x = " << x;
    EXPECT_EQ(ty0, ty1) << "x = " << x;
    EXPECT_EQ(y0, y2) << "x = " << x << " with the hint";
    EXPECT_EQ(tx0, tx2) << "x = " << x << " with the hint";
    EXPECT_EQ(ty0, ty2) << "x = " << x << " with the hint";
  }
}
