#pragma once
// Linear parallel bond (PFC 'linear pbond', paper eqs. 8-11). A bond of cement between two
// disks, in parallel with the linear contact (eq. 8: F_c = F^l + F^d + F_bar, M_c = M_bar).
//  Geometry (eq. 10, t = 1 m): R = min(R1, R2), A = 2 R t, I = (2/3) t R^3.
//  Stiffness: kn = pb_emod / (R1 + R2) [Pa/m] (PFC's deformability method, L = R1 + R2),
//             ks = kn / pb_kratio.
//  Incremental update (eq. 11 and its force analogues):
//    Fn += kn A dun      (dun: separation increment; Fn > 0 is tension)
//    Fs += ks A dus      (dus: tangential displacement increment of j relative to i)
//    Mb -= kn I dtheta   (dtheta = (omega_i - omega_j) dt; Mb acts on i, -Mb on j)
//  Strength: tension fails when Fn/A + |Mb| R / I > pb_ten; shear fails when
//  |Fs|/A > pb_coh + sigma_n tan(pb_fa), sigma_n = -Fn/A the compressive normal stress.
//  A broken bond is removed and leaves the ordinary frictional contact.
#include <cmath>

namespace runout::core::bond {

struct Geometry {
  double radius;   ///< R_bar = min(R1, R2) [m]
  double area;     ///< A_bar = 2 R_bar t [m^2 per m of thickness]
  double inertia;  ///< I_bar = (2/3) t R_bar^3 [m^4 per m]
};

inline Geometry geometry(double r1, double r2) {
  const double r = r1 < r2 ? r1 : r2;  // not std::fmin, whose NaN rule keeps SIMD loops scalar
  return {r, 2.0 * r, 2.0 / 3.0 * r * r * r};
}

struct Params {
  double kn = 0.0;      ///< normal stiffness per area [Pa/m]
  double ks = 0.0;      ///< shear stiffness per area [Pa/m]
  double ten = 0.0;     ///< tensile strength [Pa]
  double coh = 0.0;     ///< cohesion [Pa]
  double tan_fa = 0.0;  ///< tan of the bond friction angle [-]
};

struct State {
  double fn = 0.0;  ///< normal force, tension positive [N]
  double fs = 0.0;  ///< shear force on i along t [N]
  double mb = 0.0;  ///< bending moment on i [N m]
};

enum class Failure : unsigned char { None = 0, Tension = 1, Shear = 2 };

/// Advances the bond by one step of relative motion: vn separation rate, vt tangential rate
/// [m/s], wrel = omega_i - omega_j [rad/s]. Returns how it failed, if it did.
inline Failure update(const Params& p, const Geometry& g, State& s, double vn, double vt,
                      double wrel, double dt) {
  s.fn += p.kn * g.area * vn * dt;
  s.fs += p.ks * g.area * vt * dt;
  s.mb -= p.kn * g.inertia * wrel * dt;
  const double sigma = s.fn / g.area + std::abs(s.mb) * g.radius / g.inertia;
  const double tau = std::abs(s.fs) / g.area;
  const double strength = p.coh - (s.fn / g.area) * p.tan_fa;
  // Selections, no branches: the bond pass runs this in SIMD over bonds (Simulation::bond_block).
  return sigma > p.ten ? Failure::Tension : (tau > strength ? Failure::Shear : Failure::None);
}

/// Energy stored in the bond springs [J per m].
inline double strain_energy(const Params& p, const Geometry& g, const State& s) {
  return 0.5 * s.fn * s.fn / (p.kn * g.area) + 0.5 * s.fs * s.fs / (p.ks * g.area) +
         0.5 * s.mb * s.mb / (p.kn * g.inertia);
}

}  // namespace runout::core::bond
