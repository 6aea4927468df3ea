// Velocity Verlet (paper eqs. 1-3): exactness for constant acceleration and second-order
// accuracy for a linear oscillator.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene.hpp"

using namespace runout::test;

// Under constant gravity, velocity Verlet integrates x = x0 + v0 t + g t^2/2 exactly; the
// only error is round-off (relative 1e-12 over 1000 steps of double arithmetic).
TEST(Integrator, FreeFallIsExact) {
  Particles p;
  p.add(0.0, 100.0, 0.5, 2000.0);
  p.vx[0] = 3.0;
  p.vy[0] = 4.0;
  Settings s;
  s.dt = 1e-3;
  s.gravity_x = 0.5;
  s.gravity_y = -9.81;
  Simulation sim(p, Walls{}, table_of(linear_material(1e7, 0.5)), s);
  sim.run(1000);
  const double t = sim.time();
  EXPECT_NEAR(t, 1.0, 1e-12);
  EXPECT_NEAR(sim.particles().x[0], 0.0 + 3.0 * t + 0.5 * 0.5 * t * t, 1e-11);
  EXPECT_NEAR(sim.particles().y[0], 100.0 + 4.0 * t - 0.5 * 9.81 * t * t, 1e-11);
  EXPECT_NEAR(sim.particles().vy[0], 4.0 - 9.81 * t, 1e-11);
}

namespace {
// A disk pressed into a floor, no gravity, Hooke law without damping: while in contact the
// overlap obeys m d'' = -kn d, a harmonic oscillator with omega = sqrt(kn/m). Returns the
// error of the overlap after a quarter period against the exact solution.
double oscillator_error(double dt) {
  const double kn = 1e6, r = 0.5, rho = 1000.0;
  const double m = disk_mass(rho, r);
  const double omega = std::sqrt(kn / m);
  const double v0 = 1.0;  // [m/s] into the floor, starting at first touch
  Particles p;
  p.add(0.0, r, r, rho);
  p.vy[0] = -v0;
  Walls w;
  w.add_segment(-10.0, 0.0, 10.0, 0.0);
  Settings s;
  s.law = ContactLaw::Hooke;
  s.gravity_y = 0.0;
  const double quarter = 0.5 * runout::test::kPi / omega;
  const auto steps = static_cast<std::uint64_t>(std::llround(quarter / dt));
  s.dt = quarter / static_cast<double>(steps);
  Simulation sim(p, w, table_of(hooke_material(kn, kn, 0.0, 0.0, 0.0, rho)), s);
  sim.run(steps);
  const double overlap = r - sim.particles().y[0];
  const double exact = v0 / omega * std::sin(omega * sim.time());
  return std::abs(overlap - exact);
}
}  // namespace

// Halving dt must divide the error by 4 for a second-order method; we accept an observed
// order between 1.8 and 2.2 (the leading-term ratio is exact only as dt -> 0).
TEST(Integrator, SecondOrderAccurate) {
  const double e1 = oscillator_error(2e-4);
  const double e2 = oscillator_error(1e-4);
  const double e3 = oscillator_error(5e-5);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GT(order12, 1.8);
  EXPECT_LT(order12, 2.2);
  EXPECT_GT(order23, 1.8);
  EXPECT_LT(order23, 2.2);
}
