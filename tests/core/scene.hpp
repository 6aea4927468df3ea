#pragma once
// Small scenes shared by the kernel tests.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/simulation.hpp"

namespace runout::test {

using namespace runout::core;

inline constexpr double kPi = std::numbers::pi;

/// Linear (PFC) material with the given modulus [Pa], friction and damping ratio.
inline Material linear_material(double emod, double fric, double damping_ratio = 0.0,
                                double density = 2000.0) {
  Material m;
  m.density = density;
  m.emod = emod;
  m.kratio = 2.0;
  m.fric = fric;
  m.dp_nratio = damping_ratio;
  m.dp_sratio = damping_ratio;
  return m;
}

/// LAMMPS gran/hooke/history material.
inline Material hooke_material(double kn, double kt, double gn, double gt, double fric,
                               double density = 1570.0) {
  Material m;
  m.density = density;
  m.kn = kn;
  m.kt = kt;
  m.gamma_n = gn;
  m.gamma_t = gt;
  m.fric = fric;
  return m;
}

inline MaterialTable table_of(const Material& m) {
  MaterialTable t;
  t.add(m);
  return t;
}

/// Largest |force| on polyline k of the simulation at the last evaluation [N].
inline double wall_force_magnitude(const Simulation& sim, int k) {
  double fx, fy;
  sim.wall_force(k, fx, fy);
  return std::hypot(fx, fy);
}

}  // namespace runout::test
