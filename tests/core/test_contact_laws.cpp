// Contact laws against analytic answers: restitution from the damping ratio, the Coulomb
// limit on an incline, rolling resistance deceleration.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {
// Normal impact of a disk on a floor without gravity; returns rebound/impact speed.
double restitution(ContactLaw law, const Material& m, double dt_safety = 0.02) {
  const double v0 = 2.0;  // impact speed [m/s]
  const double r = 0.5;
  Particles p;
  p.add(0.0, r + 1e-3, r, m.density);
  p.vy[0] = -v0;
  Walls w;
  w.add_segment(-10.0, 0.0, 10.0, 0.0);
  Settings s;
  s.law = law;
  s.gravity_y = 0.0;
  s.dt_safety = dt_safety;  // 0.02: ~600 steps per contact
  Simulation sim(p, w, table_of(m), s);
  while (sim.particles().y[0] < r + 2e-3 || sim.particles().vy[0] < 0.0) {
    sim.step();
    if (sim.time() > 10.0) break;
  }
  return sim.particles().vy[0] / v0;
}

double e_theory(double zeta) { return std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)); }
}  // namespace

// Linear spring-dashpot: the overlap is a damped oscillator that leaves contact after half
// a damped period, with e = exp(-pi zeta / sqrt(1 - zeta^2)). 1 % as the issue asks; the
// time-discretisation error at ~100 steps per contact is well below it.
TEST(ContactLinear, RestitutionFromDampingRatio) {
  for (double zeta : {0.05, 0.2, 0.5}) {
    const double e = restitution(ContactLaw::Linear, linear_material(1e7, 0.0, zeta));
    EXPECT_NEAR(e, e_theory(zeta), 0.01 * e_theory(zeta)) << "zeta = " << zeta;
  }
}

// LAMMPS Hooke damping F = m_eff gamma_n v_n gives zeta = gamma_n / (2 omega_0),
// omega_0 = sqrt(kn/m_eff); against a wall m_eff = m. Velocity Verlet evaluates the
// dashpot with the half-step velocity, a first-order error in dt*zeta*omega_0 on ln(e):
// 1.3 % at zeta = 0.59 with ~600 steps per contact, so this test takes 4x more steps.
TEST(ContactHooke, RestitutionFromGamma) {
  const double kn = 2e7, rho = 1570.0, r = 0.5;
  const double m = disk_mass(rho, r);
  const double omega0 = std::sqrt(kn / m);
  for (double gn : {50.0, 100.0, 150.0}) {  // zeta = 0.20, 0.39, 0.59
    const double zeta = gn / (2.0 * omega0);
    const double e =
        restitution(ContactLaw::Hooke, hooke_material(kn, 1e7, gn, 50.0, 0.3, rho), 0.005);
    EXPECT_NEAR(e, e_theory(zeta), 0.01 * e_theory(zeta)) << "gamma_n = " << gn;
  }
}

namespace {
// A disk that cannot rotate (inv_inertia = 0) on a floor under gravity tilted by theta:
// the incline frame of the LAMMPS benchmark. Returns the displacement along the slope
// after t_end and the mean acceleration over [t_end/2, t_end].
struct SlideResult {
  double displacement;
  double acceleration;
};
SlideResult slide(double theta_deg, double mu, double t_end) {
  const double g = 9.81, r = 0.5, rho = 2000.0;
  const double th = theta_deg * kPi / 180.0;
  Particles p;
  const double m = disk_mass(rho, r);
  const double kn = 1e7;  // linear: 2 E* against a wall
  p.add(0.0, r - m * g * std::cos(th) / kn, r, rho);  // static overlap
  p.inv_inertia[0] = 0.0;
  Walls w;
  w.add_segment(-100.0, 0.0, 100.0, 0.0);
  Settings s;
  s.gravity_x = g * std::sin(th);
  s.gravity_y = -g * std::cos(th);
  s.dt_safety = 0.1;
  Material mat = linear_material(0.5 * kn, mu, 0.3);
  Simulation sim(p, w, table_of(mat), s);
  double t_half = 0.0, v_half = 0.0;
  while (sim.time() < t_end) {
    sim.step();
    if (t_half == 0.0 && sim.time() >= 0.5 * t_end) {
      t_half = sim.time();
      v_half = sim.particles().vx[0];
    }
  }
  return {sim.particles().x[0], (sim.particles().vx[0] - v_half) / (sim.time() - t_half)};
}
}  // namespace

// tan(theta) < mu: static friction holds; the only motion is the elastic shear deflection
// m g sin(theta)/ks, reached once the damped shear oscillation (period 0.11 s, damping
// ratio 0.3) has died out after 2 s. Within 1 % of that deflection, and no acceleration.
TEST(ContactLinear, StickBelowFrictionAngle) {
  const double theta = 20.0 * kPi / 180.0;  // tan 20 deg = 0.36 < mu = 0.5
  const SlideResult r = slide(20.0, 0.5, 2.0);
  const double m = disk_mass(2000.0, 0.5), ks = 0.5e7;
  const double deflection = m * 9.81 * std::sin(theta) / ks;
  EXPECT_NEAR(r.displacement, deflection, 0.01 * deflection);
  EXPECT_LT(std::abs(r.acceleration), 1e-3);
}

// tan(theta) > mu: sliding at a = g (sin(theta) - mu cos(theta)); within 0.5 %.
TEST(ContactLinear, SlideAtCoulombAcceleration) {
  const double theta = 30.0, mu = 0.3, g = 9.81;
  const double th = theta * kPi / 180.0;
  const double a = g * (std::sin(th) - mu * std::cos(th));
  const SlideResult r = slide(theta, mu, 1.0);
  EXPECT_NEAR(r.acceleration, a, 0.005 * a);
}

// Rolling resistance (eqs. 6-7): a disk rolling without slip on a floor under the limiting
// moment mu_r R m g decelerates at a = mu_r m g / (m + I/R^2) = (2/3) mu_r g for a disk.
// Within 1 %: the moment saturates after a few steps and stays at its limit.
TEST(ContactRolling, DeceleratesAsTheorySays) {
  const double g = 9.81, r = 0.5, rho = 2000.0, mu_r = 0.1, v0 = 2.0;
  Material mat = linear_material(5e6, 0.8, 0.3);
  mat.rr_fric = mu_r;
  const double m = disk_mass(rho, r);
  Particles p;
  p.add(0.0, r - m * g / (2.0 * mat.emod), r, rho);  // static overlap, kn = 2 E* on a wall
  p.vx[0] = v0;
  p.omega[0] = -v0 / r;  // rolling to +x without slip
  Walls w;
  w.add_segment(-100.0, 0.0, 100.0, 0.0);
  Settings s;
  s.dt_safety = 0.1;
  Simulation sim(p, w, table_of(mat), s);
  sim.run(200);  // let the moment reach its limit
  const double t0 = sim.time(), v_a = sim.particles().vx[0];
  while (sim.time() < t0 + 0.5) sim.step();
  const double decel = (v_a - sim.particles().vx[0]) / (sim.time() - t0);
  const double theory = 2.0 / 3.0 * mu_r * g;
  EXPECT_NEAR(decel, theory, 0.01 * theory);
  // Still rolling without slip: v = -omega R within 0.5 %.
  EXPECT_NEAR(sim.particles().vx[0], -sim.particles().omega[0] * r, 0.005 * std::abs(sim.particles().vx[0]));
}
