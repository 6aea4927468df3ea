// Short-range attraction ('arrlinear' adhesion, core/contact_attraction.hpp): the force
// law, capture of a pair, the energy balance, and that scenes without it are unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/contact_attraction.hpp"
#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

// The paper's Table 2 values: arr_f0 = 0.555 N, arr_d0 = 3 mm.
constexpr double kF0 = 0.555, kD0 = 3e-3, kR = 0.01;

Material attracting(double f0 = kF0, double d0 = kD0, double damping = 0.0) {
  Material m = linear_material(1e7, 0.3, damping, 2650.0);
  m.arr_f0 = f0;
  m.arr_d0 = d0;
  return m;
}

std::size_t index_of(const Simulation& sim, std::uint32_t id) {
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().id[i] == id) return i;
  return sim.particles().size();
}

// Surface gap of particles with ids 0 and 1.
double gap01(const Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t a = index_of(sim, 0), b = index_of(sim, 1);
  return std::hypot(p.x[b] - p.x[a], p.y[b] - p.y[a]) - p.radius[a] - p.radius[b];
}

}  // namespace

// The force on a free disk next to a fixed one follows the documented law at every gap:
// f0 in contact (plus the spring), f0 (1 - g/d0) on the ramp, nothing at and beyond d0.
// Tolerance: round-off of a few operations on O(1) numbers (1e-12 relative).
TEST(Attraction, ForceFollowsTheLawAtEveryGap) {
  const double kn = 1e7;  // linear::normal_stiffness = 2 E* min(R)/(R1+R2) = E* for equal disks
  for (double g : {-1e-4, 0.0, 0.5e-3, 1.5e-3, 2.9e-3, 3e-3, 4e-3, 1e-2}) {
    Particles p;
    p.add(0.0, 0.0, kR, 2650.0);
    p.add(2.0 * kR + g, 0.0, kR, 2650.0);
    p.fix(0);
    Settings s;
    s.gravity_y = 0.0;
    Simulation sim(p, Walls{}, table_of(attracting()), s);
    // d0 = 3 mm exceeds the default skin (0.2 R = 2 mm): the list must still hold the pair.
    EXPECT_EQ(sim.attraction_range(), kD0);
    sim.prepare();
    const double attraction = kF0 * std::clamp(1.0 - g / kD0, 0.0, 1.0);
    const double spring = g < 0.0 ? kn * (-g) : 0.0;
    const double fx = sim.particles().fx[index_of(sim, 1)];
    EXPECT_NEAR(fx, spring - attraction, 1e-12 * (kF0 + spring)) << "gap " << g;
    EXPECT_EQ(sim.particles().fy[index_of(sim, 1)], 0.0);
    EXPECT_EQ(sim.particles().moment[index_of(sim, 1)], 0.0) << "central force: no moment";
    if (g > 0.0 && g < kD0) {
      EXPECT_GT(-fx, 0.0) << "gap " << g << ": inside the range the pair attracts";
    }
    if (g > kD0) {
      EXPECT_EQ(fx, 0.0) << "gap " << g << ": beyond d0 nothing, exactly";
    }
    // The potential's derivative is the force (central difference; error O(h^2) = 0 on a
    // piecewise-quadratic potential away from the kinks at 0 and d0).
    if (g > 1e-4 && g < kD0 - 1e-4) {
      const double h = 1e-6;
      const double du = (attraction::potential(kF0, kD0, g + h) -
                         attraction::potential(kF0, kD0, g - h)) / (2.0 * h);
      EXPECT_NEAR(du, attraction, 1e-8 * kF0);
    }
  }
}

// Unlike pairs: attraction only between two attracting materials, with the smaller force
// and range; validate() refuses a force without a range and negative values.
TEST(Attraction, CombinationRuleAndValidation) {
  MaterialTable t;
  t.add(attracting(0.5, 2e-3));
  t.add(attracting(0.2, 4e-3));
  t.add(linear_material(1e7, 0.3));
  EXPECT_EQ(t.pair(0, 1).arr_f0, 0.2);
  EXPECT_EQ(t.pair(0, 1).arr_d0, 2e-3);
  EXPECT_EQ(t.pair(0, 2).arr_f0, 0.0);
  EXPECT_EQ(t.pair(2, 2).arr_inv_d0, 0.0);
  EXPECT_EQ(t.attraction_range(), 4e-3);
  EXPECT_EQ(Material{}.arr_f0, 0.0) << "default materials do not attract";
  EXPECT_THROW(validate(attracting(0.5, 0.0), ContactLaw::Linear), InputError);
  EXPECT_THROW(validate(attracting(-1.0, 1e-3), ContactLaw::Linear), InputError);
  EXPECT_THROW(validate(attracting(0.5, std::nan("")), ContactLaw::Linear), InputError);
  try {
    validate(attracting(0.5, 0.0), ContactLaw::Linear);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arr_d0"), std::string::npos) << e.what();
  }
}

// Two free disks, no gravity, released at half the range with a separating speed below
// the escape speed (relative kinetic energy half the well depth f0 (d0 - g)^2 / (2 d0)
// left at g = d0/2): with attraction they are pulled back and, the normal dashpot taking
// the energy at each impact, rest in contact at the overlap f0/kn where the spring
// balances the attraction. Without attraction they drift apart at constant speed.
TEST(Attraction, HoldsAPairThatWouldDriftApart) {
  const double m = 2650.0 * kPi * kR * kR, mu = 0.5 * m;
  const double g0 = 0.5 * kD0;
  const double barrier = kF0 * (kD0 - g0) * (kD0 - g0) / (2.0 * kD0);
  const double v_rel = std::sqrt(2.0 * 0.5 * barrier / mu);
  for (bool on : {true, false}) {
    Particles p;
    p.add(0.0, 0.0, kR, 2650.0);
    p.add(2.0 * kR + g0, 0.0, kR, 2650.0);
    p.vx[0] = -0.5 * v_rel;
    p.vx[1] = 0.5 * v_rel;
    Settings s;
    s.gravity_y = 0.0;
    Simulation sim(p, Walls{}, table_of(on ? attracting(kF0, kD0, 0.5) : attracting(0.0, 0.0, 0.5)), s);
    const double t_end = 2.0;
    sim.run(static_cast<std::uint64_t>(t_end / sim.dt()));
    if (on) {
      // At rest in contact: overlap f0/kn (kn = E* = 1e7 N/m), to 1 % (residual ringing
      // of the damped contact after ~100 periods is far below that).
      EXPECT_LT(gap01(sim), 0.0);
      EXPECT_NEAR(-gap01(sim), kF0 / 1e7, 0.01 * kF0 / 1e7);
      EXPECT_LT(sim.energy().kinetic(), 1e-6 * barrier);
    } else {
      // Free flight: g = g0 + v_rel t, to round-off of ~1e5 Verlet steps.
      EXPECT_NEAR(gap01(sim), g0 + v_rel * sim.time(), 1e-9);
      EXPECT_GT(gap01(sim), kD0);
    }
  }
}

// No friction, no damping, no gravity: springs and attraction are conservative, so the
// total (kinetic + strain + attraction potential) is conserved to Verlet's O(dt^2) error;
// at 1/20 of the stable limit the error stays below 1e-4 of the initial kinetic energy
// over 4e4 steps (the tolerance of Energy.ElasticPackingConservesEnergy). The attraction
// is strong enough (well depth ~ kinetic energy per disk) for the disks to clump, so its
// potential is a large part of the ledger.
TEST(Attraction, EnergyIsConservedWithoutDissipation) {
  Settings s;
  s.dt_safety = 0.05;
  s.gravity_y = 0.0;
  const double f0 = 4000.0, d0 = 0.1;  // disks of ~600 kg/m, speeds ~0.5 m/s: 0.5 f0 d0 = 200 J
  Material mat = attracting(f0, d0, 0.0);
  mat.fric = 0.0;
  Simulation sim = box_of_disks(mat, 6, 6, 1.0, s, 987654321);
  const double e0 = sim.energy().balance();
  const double k0 = sim.energy().kinetic();
  double worst = 0.0, deepest = 0.0;
  for (int k = 0; k < 40; ++k) {
    sim.run(1000);
    const Energy e = sim.energy();
    worst = std::max(worst, std::abs(e.balance() - e0) / k0);
    deepest = std::min(deepest, e.potential_attraction);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(deepest, -0.1 * k0) << "the attraction must take part in the exchange";
}

// Damped, frictional collapse under gravity with attraction: the ledger closes within 1 %
// of the dissipated energy (the tolerance of Energy.BalanceClosesInDampedCollapse).
TEST(Attraction, BalanceClosesInDampedCollapse) {
  Settings s;
  s.dt_safety = 0.2;
  s.local_damping = 0.2;
  Material mat = attracting(2000.0, 0.1, 0.2);
  mat.rr_fric = 0.1;
  Simulation sim = box_of_disks(mat, 8, 8, 1.0, s, 987654321);
  const double e0 = sim.energy().balance();
  sim.run(20000);
  const Energy e = sim.energy();
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(e.potential_attraction, 0.0);
  EXPECT_LT(std::abs(e.balance() - e0), 0.01 * e.dissipated());
}

// A range given without a force changes nothing: same list cut-off, same numbers, bit for
// bit, as a default material (arr_f0 = arr_d0 = 0).
TEST(Attraction, RangeWithoutForceIsBitIdentical) {
  Settings s;
  s.dt_safety = 0.2;
  Material plain = linear_material(1e7, 0.5, 0.2);
  Material ranged = plain;
  ranged.arr_d0 = 0.1;
  Simulation a = box_of_disks(plain, 6, 6, 1.0, s, 987654321);
  Simulation b = box_of_disks(ranged, 6, 6, 1.0, s, 987654321);
  EXPECT_EQ(b.attraction_range(), 0.0);
  a.run(3000);
  b.run(3000);
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(a.particles().x[i], b.particles().x[i]);
    EXPECT_EQ(a.particles().vy[i], b.particles().vy[i]);
  }
  EXPECT_EQ(a.energy().balance(), b.energy().balance());
}
