#pragma once
// Small scenes shared by the kernel tests.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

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

/// splitmix64: reproducible uniform numbers in [0, 1) on every platform.
struct SplitMix64 {
  std::uint64_t state;
  double operator()() {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

/// nx x ny disks on a 1 m lattice from (0.5, 0.5) m, radii uniform in [0.3, 0.45) m, each
/// velocity component uniform in [-v_scale/2, v_scale/2) m/s, in an open box of width nx and
/// height 3 ny [m]: a bouncing packing, the same for the same seed.
inline Simulation box_of_disks(const Material& mat, int nx, int ny, double v_scale, Settings s,
                               std::uint64_t seed) {
  Particles p;
  SplitMix64 uniform{seed};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double r = 0.3 + 0.15 * uniform();
      p.add(0.5 + 1.0 * i, 0.5 + 1.0 * j, r, mat.density);
      p.vx.back() = v_scale * (uniform() - 0.5);
      p.vy.back() = v_scale * (uniform() - 0.5);
    }
  Walls w;
  const double W = nx + 0.0, H = 3.0 * ny;
  w.add_polyline({0.0, 0.0, W, W}, {H, 0.0, 0.0, H});
  return Simulation(std::move(p), std::move(w), table_of(mat), s);
}

/// x, y, vx, vy and omega of each particle, by id (5 per particle): the state to compare
/// between runs whose particles are stored in other orders.
inline std::vector<double> state_by_id(const Particles& q) {
  std::vector<double> s(5 * q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    double* d = s.data() + 5 * q.id[i];
    d[0] = q.x[i];
    d[1] = q.y[i];
    d[2] = q.vx[i];
    d[3] = q.vy[i];
    d[4] = q.omega[i];
  }
  return s;
}

/// Largest |force| on polyline k of the simulation at the last evaluation [N].
inline double wall_force_magnitude(const Simulation& sim, int k) {
  double fx, fy;
  sim.wall_force(k, fx, fy);
  return std::hypot(fx, fy);
}

}  // namespace runout::test
