// Energy bookkeeping: conservation without dissipation, and the balance
// kinetic + potential + strain + dissipated = const in a damped, frictional collapse.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

// No friction, no damping: contacts are conservative springs and Verlet's energy error is
// bounded and O(dt^2). With 1/20 of the stable limit the relative error of the total over
// 1e5 steps stays below 1e-4, as the issue asks.
TEST(Energy, ElasticPackingConservesEnergy) {
  Settings s;
  s.dt_safety = 0.05;
  Simulation sim = box_of_disks(linear_material(1e7, 0.0, 0.0), 8, 8, 4.0, s, 12345);
  const double e0 = sim.energy().balance();
  const double scale = sim.energy().kinetic() + std::abs(sim.energy().potential);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    sim.run(1000);
    worst = std::max(worst, std::abs(sim.energy().balance() - e0) / scale);
  }
  EXPECT_GT(sim.stats().steps, 99999u);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.energy().strain + sim.energy().kinetic(), 0.0);
}

// Damped granular collapse with friction, dashpots and local damping off and on: the
// accumulated dissipation closes the balance within 1 % of the energy released.
TEST(Energy, BalanceClosesInDampedCollapse) {
  for (double alpha : {0.0, 0.3}) {
    Settings s;
    s.dt_safety = 0.2;
    s.local_damping = alpha;
    Material mat = linear_material(1e7, 0.5, 0.2);
    mat.rr_fric = 0.1;
    Simulation sim = box_of_disks(mat, 10, 10, 1.0, s, 12345);
    const double e0 = sim.energy().balance();
    sim.run(20000);
    const Energy e = sim.energy();
    const double released = e.dissipated();
    ASSERT_GT(released, 0.0);
    EXPECT_GT(e.dissipated_friction, 0.0);
    EXPECT_GT(e.dissipated_dashpot, 0.0);
    EXPECT_GT(e.dissipated_rolling, 0.0);
    if (alpha > 0.0) {
      EXPECT_GT(e.dissipated_local_damping, 0.0);
    }
    EXPECT_LT(std::abs(e.balance() - e0), 0.01 * released) << "alpha = " << alpha;
  }
}

// The same balance for the LAMMPS Hooke law, whose dashpot also acts while sliding.
TEST(Energy, BalanceClosesWithHookeLaw) {
  Settings s;
  s.law = ContactLaw::Hooke;
  s.dt = 2e-4;
  Material mat = hooke_material(2e7, 1e7, 100.0, 50.0, 0.3);
  mat.rr_fric = 0.1;
  mat.kroll = 1e7;
  Simulation sim = box_of_disks(mat, 10, 10, 1.0, s, 12345);
  const double e0 = sim.energy().balance();
  sim.run(20000);
  const Energy e = sim.energy();
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(std::abs(e.balance() - e0), 0.01 * e.dissipated());
}

// The stated stable limit is a true limit for a dense, frictional, undamped pile: at 0.9x
// of it the total energy never grows (it can only be dissipated by friction) and stays
// finite. Tolerance: 1e-3 of the released energy for the Verlet oscillation of the total.
TEST(Energy, StableAtNineTenthsOfTheLimit) {
  Settings probe;
  Material mat = linear_material(1e7, 0.5, 0.0);
  Simulation first = box_of_disks(mat, 12, 12, 1.0, probe, 12345);
  Settings s;
  s.dt = 0.9 * first.stable_dt();
  Simulation sim = box_of_disks(mat, 12, 12, 1.0, s, 12345);
  const double e0 = sim.energy().balance();
  const double scale = std::abs(sim.energy().potential) + sim.energy().kinetic();
  double worst_growth = 0.0;
  for (int k = 0; k < 50; ++k) {
    sim.run(400);
    const Energy e = sim.energy();
    ASSERT_TRUE(std::isfinite(e.balance()));
    worst_growth = std::max(worst_growth, (e.kinetic() + e.potential + e.strain) - e0);
  }
  EXPECT_LT(worst_growth, 1e-3 * scale);
}

// Simulation::set_friction (a slope settled as a holding material continues as the true
// one): a packing collapses with friction 1.0 and rolling resistance 0.5, then goes on with
// friction 0.3 and no rolling resistance. Contact history is kept, the stored rolling
// springs are released as rolling dissipation, and the balance closes across the change
// within the 1 % of BalanceClosesInDampedCollapse.
TEST(Energy, BalanceClosesAcrossAFrictionChange) {
  Settings s;
  s.dt_safety = 0.2;
  s.local_damping = 0.3;
  Material held = linear_material(1e7, 1.0, 0.2);
  held.rr_fric = 0.5;
  Simulation sim = box_of_disks(held, 6, 6, 1.0, s, 12345);
  const double e0 = sim.energy().balance();
  sim.run(20000);
  Material soft = held;
  soft.fric = 0.3;
  soft.rr_fric = 0.0;
  const Energy before = sim.energy();
  sim.set_friction(table_of(soft));
  const Energy after = sim.energy();
  EXPECT_FALSE(sim.materials().any_rolling());
  // The change itself moves the stored rolling spring energy into rolling dissipation and
  // nothing else: the balance is unchanged to round-off.
  const double released = before.strain - after.strain;
  ASSERT_GT(released, 0.0) << "the settled packing carries rolling moments";
  EXPECT_NEAR(after.dissipated_rolling - before.dissipated_rolling, released, 1e-12 * std::abs(e0) + 1e-12);
  EXPECT_NEAR(after.balance(), before.balance(), 1e-12 * std::abs(e0) + 1e-12);
  sim.run(20000);
  const Energy e = sim.energy();
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(std::abs(e.balance() - e0), 0.01 * e.dissipated());
  // Anything but friction is refused: a stiffer material would change the time step.
  Material stiffer = soft;
  stiffer.emod = 2e7;
  EXPECT_THROW(sim.set_friction(table_of(stiffer)), InputError);
}
