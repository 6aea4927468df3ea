// Linear parallel bonds (paper eqs. 8-11) against beam theory and their strength envelope.
#include <gtest/gtest.h>

#include <cmath>

#include "core/contact_bond.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {
Material bonded_material(double pb_emod, double ten, double coh, double fa_deg) {
  Material m = linear_material(1e8, 0.5, 0.0);
  m.pb_emod = pb_emod;
  m.pb_kratio = 2.0;
  m.pb_ten = ten;
  m.pb_coh = coh;
  m.pb_fa_deg = fa_deg;
  return m;
}
}  // namespace

// A straight chain of N + 1 bonded disks, clamped at disk 0, under a tip load F. Each bond
// is a beam segment of length 2R with EI = pb_emod * I_bar (I_bar = 2/3 R^3, eq. 10), so
// Euler-Bernoulli gives delta = F L^3 / (3 EI), L = 2 N R. The chain of rigid disks and bond
// springs departs from it by 1/(4 N^2) (discrete moments) plus bond shear (N F kratio/E):
// 0.2 % for N = 20, well inside the 5 % the issue allows.
TEST(Bonds, CantileverDeflectsAsEulerBernoulli) {
  const int N = 20;
  const double R = 0.5, E = 1e8, F = 1.0, gap = 1e-3 * R;
  Particles p;
  for (int k = 0; k <= N; ++k) p.add(k * (2.0 * R + gap), 0.0, R, 2000.0);
  p.fix(0);
  Settings s;
  s.gravity_y = 0.0;
  s.local_damping = 0.7;
  s.dt_safety = 0.9;  // 0.9 of the stable limit is stable (Energy.StableAtNineTenthsOfTheLimit)
  Simulation sim(p, Walls{}, table_of(bonded_material(E, 1e12, 1e12, 0.0)), s);
  ASSERT_EQ(sim.install_bonds(0.01), static_cast<std::size_t>(N));
  sim.set_external_force(static_cast<std::uint32_t>(N), 0.0, -F);
  sim.run(120000);  // local damping settles the lowest mode (period ~10 s) in ~60 s
  double tip = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().id[i] == static_cast<std::uint32_t>(N)) tip = sim.particles().y[i];
  const double L = N * (2.0 * R + gap);
  const double EI = E * 2.0 / 3.0 * R * R * R;
  const double theory = F * L * L * L / (3.0 * EI);
  EXPECT_NEAR(-tip, theory, 0.05 * theory);
  EXPECT_NEAR(-tip, theory, 0.01 * theory) << "closer than the issue's 5 %: discrete chain";
  EXPECT_LT(sim.energy().kinetic(), 1e-12);
}

// Two disks moved apart at constant speed (kinematically, both fixed): the bond force grows
// as kn A v t and the bond breaks in tension when Fn / A exceeds pb_ten, within one step.
TEST(Bonds, BreaksInTensionAtItsStrength) {
  const double R = 0.5, E = 1e8, ten = 1e5, v = 1e-3;
  Particles p;
  p.add(0.0, 0.0, R, 2000.0);
  p.add(2.0 * R, 0.0, R, 2000.0);
  p.fix(0);
  p.fix(1);
  p.vx[1] = v;
  Settings s;
  s.gravity_y = 0.0;
  Simulation sim(p, Walls{}, table_of(bonded_material(E, ten, 1e12, 0.0)), s);
  ASSERT_EQ(sim.install_bonds(1e-3), 1u);
  const bond::Geometry g = bond::geometry(R, R);
  const double kn = E / (2.0 * R);
  const double t_break = ten / (kn * v);  // Fn/A = kn v t
  while (sim.bonds().size() == 1 && sim.time() < 2.0 * t_break) sim.step();
  ASSERT_EQ(sim.bond_breaks().size(), 1u);
  EXPECT_EQ(sim.bond_breaks()[0].mode, static_cast<std::uint8_t>(bond::Failure::Tension));
  EXPECT_NEAR(sim.bond_breaks()[0].time_s, t_break, 1.01 * sim.dt());
  EXPECT_GT(sim.energy().released_bond_breakage, 0.0);
  // The released energy is the stored 0.5 Fn^2 / (kn A) at the strength.
  const double fn = ten * g.area;
  EXPECT_NEAR(sim.energy().released_bond_breakage, 0.5 * fn * fn / (kn * g.area),
              0.01 * 0.5 * fn * fn / (kn * g.area));
}

// Shear envelope: compress the bond to a normal stress sigma_n, then slide the disks past
// each other; it breaks in shear when |Fs| / A = pb_coh + sigma_n tan(pb_fa). Within 1 %:
// the tangential motion also turns the bond axis by ~1e-3 rad, a second-order effect.
TEST(Bonds, BreaksInShearPerItsEnvelope) {
  const double R = 0.5, E = 1e8, coh = 2e4, fa = 30.0, v = 1e-3;
  for (double sigma_n : {0.0, 1e4, 3e4}) {
    Particles p;
    p.add(0.0, 0.0, R, 2000.0);
    p.add(2.0 * R, 0.0, R, 2000.0);
    p.fix(0);
    p.fix(1);
    Settings s;
    s.gravity_y = 0.0;
    Simulation sim(p, Walls{}, table_of(bonded_material(E, 1e12, coh, fa)), s);
    ASSERT_EQ(sim.install_bonds(1e-3), 1u);
    const bond::Geometry g = bond::geometry(R, R);
    const double kn = E / (2.0 * R);
    // Phase 1: approach until Fn = -sigma_n A.
    const double t_press = sigma_n / (kn * v);
    sim.particles_mutable().vx[1] = -v;
    while (sim.time() < t_press) sim.step();
    sim.particles_mutable().vx[1] = 0.0;
    const double fn_reached = sim.bonds().fn[0];
    // Phase 2: shear, from the time phase 1 actually ended (a whole number of steps).
    const double t_start = sim.time();
    sim.particles_mutable().vy[1] = v;
    while (sim.bonds().size() == 1 && sim.time() < 10.0 * t_press + 1e3) sim.step();
    ASSERT_EQ(sim.bond_breaks().size(), 1u) << "sigma_n = " << sigma_n;
    EXPECT_EQ(sim.bond_breaks()[0].mode, static_cast<std::uint8_t>(bond::Failure::Shear));
    const double strength = coh - fn_reached / g.area * std::tan(fa * kPi / 180.0);
    const double ks = kn / 2.0;
    // Shear force at failure from the shear displacement v * (t_break - t_press).
    const double fs_break = ks * g.area * v * (sim.bond_breaks()[0].time_s - t_start);
    EXPECT_NEAR(fs_break / g.area, strength, 0.01 * strength) << "sigma_n = " << sigma_n;
  }
}
