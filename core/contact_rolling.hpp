#pragma once
// Rolling resistance, linear (PFC 'rrlinear', paper eqs. 6-7):
//   M_r += -kr * dtheta_b, |M_r| <= mu_r * R * Fn, 1/R = 1/R1 + 1/R2,
// with dtheta_b = (omega_i - omega_j) dt the relative bend rotation; M_r acts on i, -M_r on j.
#include <algorithm>
#include <cmath>

namespace runout::core::rolling {

/// Updates the rolling moment history m_hist [N m]; kr [N m/rad]; fn_cap [N] is the
/// normal force the limit uses. Returns the energy dissipated by rolling slip [J].
template <bool Energy>
inline double update(double kr, double rr_fric, double r_roll, double fn_cap, double wrel,
                     double dt, double& m_hist) {
  const double m_old = m_hist;
  double m = m_old - kr * wrel * dt;
  const double limit = rr_fric * r_roll * std::max(fn_cap, 0.0);
  m = std::abs(m) > limit ? std::copysign(limit, m) : m;
  m_hist = m;
  if constexpr (Energy) return -0.5 * (m_old + m) * (wrel * dt + (m - m_old) / kr);
  return 0.0;
}

}  // namespace runout::core::rolling
