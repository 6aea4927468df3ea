// Sleeping disks (core/sleep.cpp, SleepOptions in core/simulation.hpp): a pile at rest goes to
// sleep and stays in equilibrium, a projectile wakes it and the outcome matches the run
// without sleeping, a flow beside a sleeping pile is the flow without it, and the numbers do
// not depend on the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

constexpr double kG = 9.81;

// The field-scale soil of the Malin scenarios (paper Table 3: density 1570 kg/m^3, fric 0.3,
// dp_nratio 0.2, emod 20 MPa), as in test_hard_cases.cpp.
Material field_material() {
  Material m = linear_material(20e6, 0.3, 0.0, 1570.0);
  m.dp_nratio = 0.2;
  return m;
}

double mechanical(const Energy& e) { return e.kinetic() + e.potential + e.strain + e.potential_attraction; }

std::size_t index_of(const Simulation& sim, std::uint32_t id) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

// Frees the fixed disk `id` (finite mass and inertia) and launches it at (vx, vy) [m/s].
void release(Simulation& sim, std::uint32_t id, double vx_m_s, double vy_m_s) {
  Particles& q = sim.particles_mutable();
  const std::size_t k = index_of(sim, id);
  q.inv_mass[k] = 1.0 / q.mass[k];
  q.inv_inertia[k] = 1.0 / disk_inertia(q.mass[k], q.radius[k]);
  q.vx[k] = vx_m_s;
  q.vy[k] = vy_m_s;
}

// A pile of nx x ny disks (r = 0.4-0.5 m, staggered rows) in a box of width `width` with its
// floor at y = 0 and its left wall at x = x0, plus optional extra disks; settled with local
// damping 0.7 for 20,000 steps, then 5,000 without: at rest.
struct Pile {
  int nx = 6, ny = 5;
  double x0 = 0.0, width = 6.2;
};

void add_pile(Particles& p, const Pile& pile, double density, std::uint64_t seed) {
  SplitMix64 u{seed};
  for (int j = 0; j < pile.ny; ++j)
    for (int i = 0; i < pile.nx; ++i)
      p.add(pile.x0 + 0.55 + 1.0 * i + 0.05 * (j % 2), 0.51 + 1.0 * j, 0.4 + 0.1 * u(), density);
}

void settle(Simulation& sim) {
  sim.set_local_damping(0.7);
  sim.run(20000);
  sim.set_local_damping(0.0);
  sim.run(5000);
}

SleepOptions sleep_on() {
  SleepOptions o;
  o.enabled = true;
  return o;
}

double total_weight(const Simulation& sim) {
  double w = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().inv_mass[i] > 0.0) w += sim.particles().mass[i] * kG;
  return w;
}

}  // namespace

// A settled pile of 30 disks in a box, sleeping on. Within 0.5 s every disk sleeps (their
// residual vibration decays at the dashpots' rate beta sqrt(kn/m) ~ 30/s, from ~1e-3 m/s to
// the threshold 0.01 g dt ~ 1e-5 m/s in ~0.15 s, plus the 200 steps at rest). Then over
// 200,000 steps (about 130 s):
// - nothing moves at all (a sleeping disk is frozen; 0 exactly) and nothing wakes: the pile
//   is in equilibrium, and the stored forces that hold it are kept;
// - the floor carries the pile's weight within 2.5 %: each disk fell asleep with an
//   unbalanced force below half the wake ratio (0.025 of its weight), so the wall reactions
//   differ from the weight by less than 0.025 of it (measured: far less);
// - mechanical energy does not grow (kinetic 0, strain and potential unchanged: exactly),
//   and the ledger closes: the kinetic energy taken when they fell asleep is booked as
//   dissipated_sleep (1e-9 of the mechanical energy's scale).
TEST(Sleep, PackedColumnSleepsAndStaysInEquilibrium) {
  const Material m = field_material();
  Particles p;
  const Pile pile;
  add_pile(p, pile, m.density, 21);
  Walls w;
  w.add_polyline({0.0, 0.0, pile.width, pile.width}, {10.0, 0.0, 0.0, 10.0});
  Simulation sim(p, w, table_of(m), Settings{});
  settle(sim);
  const Energy e_before = sim.energy();
  sim.set_sleep(sleep_on());
  const auto half_second = static_cast<std::uint64_t>(0.5 / sim.dt());
  sim.run(half_second);
  ASSERT_EQ(sim.sleeping_count(), p.size()) << "of " << p.size() << " after 0.5 s";
  const Energy e0 = sim.energy();
  const std::vector<double> x0 = sim.particles().x, y0 = sim.particles().y;
  const std::uint64_t woke0 = sim.stats().woke;
  sim.run(200000);
  double moved = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    moved = std::max(moved, std::hypot(sim.particles().x[i] - x0[i], sim.particles().y[i] - y0[i]));
  EXPECT_EQ(moved, 0.0);
  EXPECT_EQ(sim.stats().woke, woke0);
  EXPECT_EQ(sim.sleeping_count(), p.size());
  double fx, fy;
  sim.wall_force(0, fx, fy);
  const double weight = total_weight(sim);
  EXPECT_NEAR(-fy, weight, 0.025 * weight);
  const Energy e = sim.energy();
  EXPECT_EQ(e.kinetic(), 0.0);
  EXPECT_LE(mechanical(e), mechanical(e0));
  const double scale = std::abs(e0.potential) + e0.strain;
  EXPECT_NEAR(e.balance(), e_before.balance(), 1e-9 * scale);
  std::printf("[ measured ] all %zu asleep after %.2f s; floor carries %.6f of the weight; frozen "
              "kinetic energy %.3e J; ledger %.2e of the scale\n",
              p.size(), 0.5, -fy / weight, e.dissipated_sleep, (e.balance() - e_before.balance()) / scale);
}

// A projectile (r = 0.45 m, 8 m/s down and 2 m/s sideways) strikes the sleeping pile of the
// test above; the same from the same settled state without sleeping is the reference, and
// the reference with every pile disk moved sideways by 1 um measures how sensitive the
// outcome is. 1.5 s after release (the pile is thrown about: disks move up to ~1 m):
// - the pile woke (all 30 disks);
// - the projectile's final momentum differs from the reference's by less than the 1 um
//   nudge makes it differ (measured 1.3e-4 of its initial momentum against 2.7e-4), and
//   every disk ends closer to its reference position than the nudge's worst (7.7e-5 r
//   against 1.2e-3 r): the sleeping run is the run without sleeping, to within a micrometre
//   of initial uncertainty. (When disks woke only on touch, not on approach, the difference
//   was 2.3e-2 and 0.13 r: that test failed, see core/sleep.cpp.)
// - the ledger closes within 1 % of the dissipated energy plus the dashpots' first-order
//   error (see test_hard_cases.cpp, ledger_tolerance).
TEST(Sleep, ProjectileWakesASleepingPileAndMatchesTheRunWithout) {
  const Material m = field_material();
  Particles p;
  const Pile pile;
  add_pile(p, pile, m.density, 21);
  const std::uint32_t proj = p.add(2.3, 9.0, 0.45, m.density);
  p.fix(proj);  // parked above the pile until released
  Walls w;
  w.add_polyline({0.0, 0.0, pile.width, pile.width}, {12.0, 0.0, 0.0, 12.0});
  Simulation ref(p, w, table_of(m), Settings{});
  settle(ref);
  Simulation sim = ref;
  sim.set_sleep(sleep_on());
  const auto half_second = static_cast<std::uint64_t>(0.5 / sim.dt());
  sim.run(half_second);
  ref.run(half_second);
  ASSERT_EQ(sim.sleeping_count(), p.size() - 1);
  release(sim, proj, 2.0, -8.0);
  release(ref, proj, 2.0, -8.0);
  // The spread of the outcome: the reference with every pile disk moved by 1 um.
  Simulation nudged = ref;
  for (std::size_t i = 0; i < nudged.particles().size(); ++i)
    if (nudged.particles().id[i] != proj)
      nudged.particles_mutable().x[i] += 1e-6 * (static_cast<double>(nudged.particles().id[i] % 3) - 1.0);
  const Energy e_rel = sim.energy();
  const std::uint64_t woke0 = sim.stats().woke;
  const double p_init = std::hypot(2.0, 8.0) * sim.particles().mass[index_of(sim, proj)];
  const auto steps = static_cast<std::uint64_t>(1.5 / sim.dt());
  sim.run(steps);
  ref.run(steps);
  nudged.run(steps);
  EXPECT_GT(sim.stats().woke, woke0);
  const std::size_t ks = index_of(sim, proj), kr = index_of(ref, proj);
  const double mp = sim.particles().mass[ks];
  const double dpx = mp * (sim.particles().vx[ks] - ref.particles().vx[kr]);
  const double dpy = mp * (sim.particles().vy[ks] - ref.particles().vy[kr]);
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const std::uint32_t id = sim.particles().id[i];
    const std::size_t j = index_of(ref, id);
    worst = std::max(worst, std::hypot(sim.particles().x[i] - ref.particles().x[j],
                                       sim.particles().y[i] - ref.particles().y[j]) /
                                sim.particles().radius[i]);
  }
  for (std::size_t i = 0; i < ref.particles().size(); ++i)
    if (ref.particles().id[i] != proj)
      moved = std::max(moved, std::hypot(ref.particles().x[i] - p.x[ref.particles().id[i]],
                                         ref.particles().y[i] - p.y[ref.particles().id[i]]));
  double spread = 0.0;
  for (std::size_t i = 0; i < nudged.particles().size(); ++i) {
    const std::size_t j = index_of(ref, nudged.particles().id[i]);
    spread = std::max(spread, std::hypot(nudged.particles().x[i] - ref.particles().x[j],
                                         nudged.particles().y[i] - ref.particles().y[j]) /
                                  nudged.particles().radius[i]);
  }
  const std::size_t kn = index_of(nudged, proj);
  const double dp_spread = mp * std::hypot(nudged.particles().vx[kn] - ref.particles().vx[kr],
                                           nudged.particles().vy[kn] - ref.particles().vy[kr]);
  EXPECT_LT(worst, spread);
  EXPECT_LT(std::hypot(dpx, dpy), dp_spread);
  const Energy e = sim.energy();
  const double w_ = std::sqrt(2.0 * m.emod / sim.particles().mass[0]);
  const double tol = 1.5 * m.dp_nratio * w_ * sim.dt() * e.dissipated_dashpot +
                     0.01 * (e.dissipated() - e.dissipated_dashpot);
  EXPECT_LT(std::abs(e.balance() - e_rel.balance()), tol);
  std::printf("[ measured ] woke %llu; projectile momentum differs by %.3e of its initial (1 um "
              "nudge: %.3e); worst position difference %.3e r (1 um nudge: %.3e r; largest pile "
              "displacement %.3f m); ledger %.2e J (tolerance %.2e J)\n",
              static_cast<unsigned long long>(sim.stats().woke - woke0), std::hypot(dpx, dpy) / p_init,
              dp_spread / p_init, worst, spread, moved, e.balance() - e_rel.balance(), tol);
}

// A pile at rest on the left of a floor and, 4 m to its right, disks sliding and rolling
// down a 30 degree ramp onto the floor and away from the pile (never touching it). With
// sleeping on, the pile sleeps while the flow goes on; the flow's disks end where they end
// without sleeping to round-off (1e-9 m over 2 s): the sleeping disks' stored forces are
// exactly those a recomputation gives, and nothing else couples them to the flow.
TEST(Sleep, FlowBesideASleepingPileIsUnchanged) {
  const Material m = field_material();
  Particles p;
  Pile pile;
  add_pile(p, pile, m.density, 5);
  const std::size_t n_pile = p.size();
  // The flow: 12 disks stacked loosely on a ramp from (10.2, 6) down to (20.6, 0).
  for (int k = 0; k < 12; ++k) {
    const double s = 1.2 + 1.05 * (k % 6), up = 1.0 * (k / 6);
    const double c = std::cos(kPi / 6), sn = std::sin(kPi / 6);
    p.add(10.2 + s * c + (0.5 + up) * sn, 6.0 - s * sn + (0.5 + up) * c + 0.02, 0.45, m.density);
  }
  Walls w;
  // Box of the pile, open floor to the right, the ramp, and a far wall.
  w.add_polyline({0.0, 0.0, 40.0, 40.0}, {10.0, 0.0, 0.0, 10.0});
  w.add_segment(pile.width, 0.0, pile.width, 10.0);
  const double c = std::cos(kPi / 6), sn = std::sin(kPi / 6);
  w.add_polyline({10.2, 10.2 + 12.0 * c}, {6.0, 6.0 - 12.0 * sn});
  // Hold the flow's disks fixed while the pile settles.
  for (std::size_t i = n_pile; i < p.size(); ++i) p.fix(i);
  Simulation ref(p, w, table_of(m), Settings{});
  settle(ref);
  for (std::size_t i = 0; i < ref.particles().size(); ++i) {
    Particles& q = ref.particles_mutable();
    if (q.id[i] < n_pile) continue;
    q.inv_mass[i] = 1.0 / q.mass[i];
    q.inv_inertia[i] = 1.0 / disk_inertia(q.mass[i], q.radius[i]);
  }
  Simulation sim = ref;
  sim.set_sleep(sleep_on());
  const auto steps = static_cast<std::uint64_t>(2.0 / sim.dt());
  std::size_t asleep_max = 0;
  for (std::uint64_t k = 0; k < steps; k += 100) {
    sim.run(100);
    ref.run(100);
    asleep_max = std::max(asleep_max, sim.sleeping_count());
  }
  EXPECT_EQ(asleep_max, n_pile);  // the pile slept, the flow did not
  double worst = 0.0, travel = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const std::uint32_t id = sim.particles().id[i];
    if (id < n_pile) continue;
    const std::size_t j = index_of(ref, id);
    worst = std::max(worst, std::hypot(sim.particles().x[i] - ref.particles().x[j],
                                       sim.particles().y[i] - ref.particles().y[j]));
    travel = std::max(travel, std::hypot(ref.particles().x[j] - p.x[id], ref.particles().y[j] - p.y[id]));
  }
  EXPECT_GT(travel, 2.0);  // it did flow
  EXPECT_LT(worst, 1e-9);
  std::printf("[ measured ] flow travelled up to %.2f m; differs by %.2e m with the pile asleep "
              "(%zu disks)\n", travel, worst, asleep_max);
}

// A bonded pile, 16 x 4 disks, asleep; a projectile strikes its left end and breaks bonds
// there (8 m/s into bonds of 50 kPa tensile strength) while the right end sleeps on. At every
// check (each 100 steps for 1.35 s) the forces that the sleeping disks keep (those touching
// sleeping or fixed disks only) equal a fresh evaluation of the same state (a copy, woken,
// its forces recomputed in place), to 1e-9 of their weight (round-off of the re-ordered
// sums; measured 0 or ~1e-16): skipping pairs, bonds and disks reproduced
// what recomputing gives, also after broken bonds were removed from the list. (It did not
// before the removal moved the bonds' stored forces with them.)
TEST(Sleep, SleepingDisksKeepTheForcesAFreshEvaluationGives) {
  Material m = field_material();
  m.pb_emod = m.emod;
  m.pb_ten = 5e4;
  m.pb_coh = 5e4;
  m.pb_fa_deg = 10.0;
  Particles p;
  Pile pile;
  pile.nx = 16;
  pile.ny = 4;
  pile.width = 16.2;
  add_pile(p, pile, m.density, 3);
  const std::uint32_t proj = p.add(1.0, 9.0, 0.45, m.density);
  p.fix(proj);
  Walls w;
  w.add_polyline({0.0, 0.0, pile.width, pile.width}, {12.0, 0.0, 0.0, 12.0});
  Settings st;
  st.skin = 0.1;
  Simulation sim(p, w, table_of(m), st);
  settle(sim);
  ASSERT_GT(sim.install_bonds(0.05), 40u);
  sim.set_sleep(sleep_on());
  sim.run(static_cast<std::uint64_t>(0.5 / sim.dt()));
  ASSERT_EQ(sim.sleeping_count(), p.size() - 1);
  release(sim, proj, 1.0, -8.0);
  sim.wake_all();  // as set_sleep's documentation asks after a change by hand
  sim.run(static_cast<std::uint64_t>(0.3 / sim.dt()));  // they sleep again, then it strikes
  double worst = 0.0;
  std::size_t checked = 0, breaks_while_asleep = 0;
  for (int c = 0; c < 15; ++c) {
    const std::size_t breaks = sim.bond_breaks().size();
    sim.run(100);
    if (sim.bond_breaks().size() > breaks && sim.sleeping_count() > 0) ++breaks_while_asleep;
    Simulation fresh = sim;
    fresh.invalidate();  // wakes, re-lists and re-sorts
    fresh.prepare();     // forces of the same state, every pair, bond and wall evaluated
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (!sim.asleep(i)) continue;
      // Only disks whose touching neighbours sleep too (or are fixed): a moving neighbour's
      // dashpot acts with the half-step velocity in the step and the full-step one here.
      bool still_around = true;
      for (std::size_t k = 0; k < q.size(); ++k)
        if (k != i && !sim.asleep(k) && q.inv_mass[k] > 0.0 &&
            std::hypot(q.x[k] - q.x[i], q.y[k] - q.y[i]) < q.radius[i] + q.radius[k])
          still_around = false;
      if (!still_around) continue;
      const std::size_t j = index_of(fresh, sim.particles().id[i]);
      const double weight = sim.particles().mass[i] * kG;
      worst = std::max(worst, std::hypot(sim.particles().fx[i] - fresh.particles().fx[j],
                                         sim.particles().fy[i] - fresh.particles().fy[j]) / weight);
      worst = std::max(worst, std::abs(sim.particles().moment[i] - fresh.particles().moment[j]) /
                                  (weight * sim.particles().radius[i]));
      ++checked;
    }
  }
  EXPECT_GT(sim.bond_breaks().size(), 0u);
  EXPECT_GT(breaks_while_asleep, 0u);
  EXPECT_GT(checked, 50u);
  EXPECT_LT(worst, 1e-9);
  std::printf("[ measured ] %zu bonds broke (%zu checks with breaks while disks slept); %zu "
              "sleeping disks checked, largest difference %.2e of the weight\n",
              sim.bond_breaks().size(), breaks_while_asleep, checked, worst);
}

// Sleep options are checked.
TEST(Sleep, InvalidOptionsAreRefused) {
  Particles p;
  p.add(0.0, 1.0, 0.5, 2000.0);
  Simulation sim(p, Walls{}, table_of(field_material()), Settings{});
  SleepOptions o = sleep_on();
  o.force_ratio = 0.0;
  EXPECT_THROW(sim.set_sleep(o), InputError);
  o = sleep_on();
  o.speed_m_s = -1.0;
  EXPECT_THROW(sim.set_sleep(o), InputError);
  o = sleep_on();
  o.steps = 0;
  EXPECT_THROW(sim.set_sleep(o), InputError);
}

// The projectile scene with sleeping on, at 1 and 2 threads (every pass threaded:
// parallel_min = 0), twice each: bit-identical positions, velocities and energy.
TEST(Determinism, SleepRepeatAndThreadCountGiveIdenticalNumbers) {
  const Material m = field_material();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Particles p;
    add_pile(p, Pile{}, m.density, 21);
    const std::uint32_t proj = p.add(2.3, 7.0, 0.45, m.density);
    p.vx[proj] = 2.0;
    p.vy[proj] = -8.0;
    Walls w;
    w.add_polyline({0.0, 0.0, 6.2, 6.2}, {12.0, 0.0, 0.0, 12.0});
    Settings s;
    s.parallel_min = 0;
    s.sleep = sleep_on();
    s.sleep.steps = 50;
    s.sleep.speed_m_s = 0.05;  // loose: disks sleep and wake while the pile is struck
    Simulation sim(p, w, table_of(m), s);
    sim.run(6000);
    std::vector<double> out;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      out.push_back(sim.particles().x[i]);
      out.push_back(sim.particles().vy[i]);
      out.push_back(sim.particles().omega[i]);
    }
    out.push_back(sim.energy().balance());
    out.push_back(static_cast<double>(sim.stats().fell_asleep));
    out.push_back(static_cast<double>(sim.stats().woke));
    return out;
  };
  const auto a = run(1), b = run(1), c = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(a[a.size() - 2], 0.0);  // disks fell asleep
  EXPECT_GT(a.back(), 0.0);         // and woke
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}
