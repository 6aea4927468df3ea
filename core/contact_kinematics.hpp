#pragma once
// What a contact law needs to know about one contact, in the contact frame.
// Frame: n is the unit normal from piece i to piece j (or to the wall point); t = (-n_y, n_x).
namespace runout::core {

struct ContactKinematics {
  double overlap;   ///< interpenetration, > 0 in contact [m]
  double vn;        ///< relative normal velocity of j w.r.t. i along n, > 0 separating [m/s]
  double vt;        ///< relative tangential velocity of j w.r.t. i at the contact along t [m/s]
  double wrel;      ///< omega_i - omega_j [rad/s]
  double meff;      ///< effective mass m_i m_j/(m_i + m_j); m_i for a wall [kg]
  double r_min;     ///< min(R_i, R_j); R_i for a wall [m]
  double r_sum;     ///< R_i + R_j; R_i for a wall (PFC's L) [m]
  double r_roll;    ///< effective radius 1/R = 1/R_i + 1/R_j (eq. 7); R_i for a wall [m]
};

/// Result of a contact law for one step: forces on piece i in the contact frame and the
/// energy terms the bookkeeping needs.
struct ContactForce {
  double fn = 0.0;           ///< total normal force, compressive positive; on i it is -fn*n [N]
  double fs = 0.0;           ///< total tangential force on i along t [N]
  double m_roll = 0.0;       ///< rolling-resistance moment on i (-m_roll on j) [N m]
  double e_dashpot = 0.0;    ///< energy dissipated by dashpots this step [J]
  double e_friction = 0.0;   ///< energy dissipated by Coulomb slip this step [J]
  double e_rolling = 0.0;    ///< energy dissipated by rolling slip this step [J]
};

}  // namespace runout::core
