#pragma once
// PFC2D 'linear' contact: linear spring with Coulomb slider and dashpots (paper eqs. 4-5).
//  kn = A E*/L, A = 2 min(R1,R2) t (t = 1 m), L = R1 + R2, or L = R for a wall
//      (Itasca PFC 6 'linear' model, deformability method);  ks = kn/kratio.
//  Fn_l = kn*g_s (no tension: only while overlap > 0); Fs_l incremental, |Fs_l| <= fric*Fn_l.
//  Dashpots F_d = 2 beta sqrt(m_eff k) v (PFC dp_mode 0 in the normal direction); the shear
//  dashpot is inactive while the contact slides, so |Fs| never exceeds the Coulomb limit.
#include <cmath>

#include "core/contact_kinematics.hpp"
#include "core/material.hpp"

namespace runout::core::linear {

inline double normal_stiffness(const PairParams& p, const ContactKinematics& k) {
  return 2.0 * p.emod * k.r_min / k.r_sum;
}

/// Updates the shear force history fs_hist [N] and returns the contact force.
template <bool Energy>
inline ContactForce force(const PairParams& p, const ContactKinematics& k, double& fs_hist,
                          double dt) {
  ContactForce c;
  const double kn = normal_stiffness(p, k);
  const double ks = kn * p.inv_kratio;
  const double fn_spring = kn * k.overlap;
  const double cn = p.two_beta_n * std::sqrt(k.meff * kn);
  c.fn = fn_spring - cn * k.vn;

  const double fs_old = fs_hist;
  const double trial = fs_old + ks * k.vt * dt;        // eq. 4: (Fs)_{t+dt} = (Fs)_t + ks*delta_s
  const double limit = p.fric * fn_spring;             // eq. 4: |Fs| <= mu*Fn
  const bool sliding = std::abs(trial) > limit;
  const double fs = sliding ? std::copysign(limit, trial) : trial;
  fs_hist = fs;
  const double cs = sliding ? 0.0 : p.two_beta_s * std::sqrt(k.meff * ks);
  c.fs = fs + cs * k.vt;
  if constexpr (Energy) {
    c.e_dashpot = (cn * k.vn * k.vn + cs * k.vt * k.vt) * dt;
    // Slip work: mean force times the slip part of the shear increment (PFC's E_mu).
    c.e_friction = 0.5 * (fs_old + fs) * (k.vt * dt - (fs - fs_old) / ks);
  }
  return c;
}

inline double strain_energy(const PairParams& p, const ContactKinematics& k, double fs_hist) {
  const double kn = normal_stiffness(p, k);
  const double ks = kn * p.inv_kratio;
  return 0.5 * kn * k.overlap * k.overlap + 0.5 * fs_hist * fs_hist / ks;
}

/// Rolling stiffness kr = ks * R^2 (eq. 7).
inline double rolling_stiffness(const PairParams& p, const ContactKinematics& k) {
  return normal_stiffness(p, k) * p.inv_kratio * k.r_roll * k.r_roll;
}

}  // namespace runout::core::linear
