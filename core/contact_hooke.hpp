#pragma once
// LAMMPS 'gran/hooke/history' contact (and 'granular hooke ... tangential linear_history
// ... damping mass_velocity', which gives the same forces): constant kn, kt; damping
// F = m_eff*gamma*v; the tangential spring stores a shear displacement that is rescaled
// when the total tangential force exceeds mu*|Fn_total| (damping included in both).
// See docs/lammps-laws.md for the correspondence with the LAMMPS source.
#include <cmath>

#include "core/contact_kinematics.hpp"
#include "core/material.hpp"

namespace runout::core::hooke {

/// Updates the shear displacement history [m] and returns the contact force.
template <bool Energy>
inline ContactForce force(const PairParams& p, const ContactKinematics& k, double& shear,
                          double dt) {
  ContactForce c;
  const double eta_n = k.meff * p.gamma_n;
  const double eta_t = k.meff * p.gamma_t;
  c.fn = p.kn * k.overlap - eta_n * k.vn;

  const double shear_old = shear;
  const double trial = shear_old + k.vt * dt;
  const double fs_trial = p.kt * trial + eta_t * k.vt;
  const double cap = p.fric * std::abs(c.fn);
  // Coulomb cap by selection (no jumps, so it vectorises): beyond the cap the force is
  // scaled to it and the history set to what the scaled force implies; a zero history
  // gives zero force, as LAMMPS does.
  const bool slides = std::abs(fs_trial) > cap;
  const double scale = cap / (slides ? std::abs(fs_trial) : 1.0);
  const double fs = slides ? (trial != 0.0 ? fs_trial * scale : 0.0) : fs_trial;
  shear = slides ? (fs_trial * scale - eta_t * k.vt) * p.inv_kt : trial;
  c.fs = fs;
  if constexpr (Energy) {
    c.e_dashpot = (eta_n * k.vn * k.vn + eta_t * k.vt * k.vt) * dt;
    const double f_old = p.kt * shear_old, f_new = p.kt * shear;
    c.e_friction = 0.5 * (f_old + f_new) * (k.vt * dt - (shear - shear_old));
  }
  return c;
}

inline double strain_energy(const PairParams& p, const ContactKinematics& k, double shear) {
  return 0.5 * p.kn * k.overlap * k.overlap + 0.5 * p.kt * shear * shear;
}

/// Rolling stiffness as a moment stiffness: LAMMPS 'rolling sds' acts on the rolling
/// displacement R*theta with a force stiffness kroll and lever arm R, so kr = kroll*R^2.
inline double rolling_stiffness(const PairParams& p, const ContactKinematics& k) {
  return p.kroll * k.r_roll * k.r_roll;
}

}  // namespace runout::core::hooke
