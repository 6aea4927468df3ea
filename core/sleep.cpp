// Sleeping disks (SleepOptions in simulation.hpp): disks at rest, whose contacts are at rest
// too, are frozen, and the passes skip the work that would only reproduce stored values.
//
// Why skipping is exact: a sleeping disk has v = omega = 0 and does not move, so a pair of
// two of them has no relative motion. Recomputing it would give the same normal force
// (kn * overlap), no shear or rolling increment (vt = wrel = 0), no dashpot force, no slip
// and no dissipation, and the same attraction: its stored forces and history are what a
// recomputation would produce. The same holds for their bonds, their pore-water forces and
// their contacts with walls that do not move. A disk that has just fallen asleep (state 1)
// still had a small velocity when its pairs were last evaluated; its pairs are evaluated once
// more at rest before they are skipped (state 2), so the stored dashpot parts vanish.
//
// The approximation is only the freezing itself: a disk whose unbalanced force is below the
// wake threshold does not accelerate. Its kinetic energy when it falls asleep is booked as
// Energy::dissipated_sleep, so the balance closes.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/simulation.hpp"

namespace runout::core {

namespace {
constexpr std::uint8_t kAwake = 0, kJustAsleep = 1, kAsleep = 2;
}  // namespace

void Simulation::set_sleep(const SleepOptions& o) {
  if (!(std::isfinite(o.speed_m_s) && o.speed_m_s >= 0.0))
    throw InputError("sleep speed = " + std::to_string(o.speed_m_s) +
                     " m/s is invalid; need >= 0 (0 = 0.01 |g| dt)");
  if (!(std::isfinite(o.force_ratio) && o.force_ratio > 0.0 && o.force_ratio <= 1.0))
    throw InputError("sleep force ratio = " + std::to_string(o.force_ratio) +
                     " is invalid; need 0 < ratio <= 1 (unbalanced force / weight)");
  if (o.steps < 1) throw InputError("sleep steps = 0 is invalid; need >= 1");
  s_.sleep = o;
  const std::size_t n = p_.size();
  if (o.enabled) {
    asleep_.assign(n, kAwake);
    calm_.assign(n, 0);
  } else {
    std::vector<std::uint8_t>().swap(asleep_);
    std::vector<std::uint32_t>().swap(calm_);
    std::vector<std::uint8_t>().swap(woke_);
    // No per-pair force buffers without sleeping (ensure_pair_outputs()).
    for (auto* v : {&pairs_.out_fx, &pairs_.out_fy, &pairs_.out_mi, &pairs_.out_mj})
      std::vector<double>().swap(*v);
  }
  sleeping_ = 0;
  skip_valid_ = false;
}

double Simulation::sleep_speed() const {
  if (s_.sleep.speed_m_s > 0.0) return s_.sleep.speed_m_s;
  // 0.01 |g| dt: a hundredth of what gravity adds in one step. At that speed a PFC dashpot
  // (2 beta sqrt(m kn) v) carries about 2 beta sqrt(kn/m) dt / 100 <~ 1 % of the weight for
  // beta <= 0.5 and dt at half the stable limit, well below the wake threshold (5 %).
  return 0.01 * std::hypot(s_.gravity_x, s_.gravity_y) * dt_;
}

void Simulation::wake_all() {
  if (asleep_.empty()) return;
  std::fill(asleep_.begin(), asleep_.end(), kAwake);
  std::fill(calm_.begin(), calm_.end(), 0u);
  sleeping_ = 0;
  skip_valid_ = false;
}

void Simulation::wake(std::size_t i) {
  if (asleep_.empty() || asleep_[i] == kAwake) return;
  asleep_[i] = kAwake;
  calm_[i] = 0;
  --sleeping_;
  ++stats_.woke;
  skip_valid_ = false;
}

void Simulation::sleep_update() {
  const std::size_t n = p_.size();
  if (asleep_.size() != n) {  // particles added or removed by hand: start over awake
    asleep_.assign(n, kAwake);
    calm_.assign(n, 0);
    sleeping_ = 0;
  }
  const double gx = s_.gravity_x, gy = s_.gravity_y;
  const double g = std::hypot(gx, gy);
  const double vs = sleep_speed(), vs2 = vs * vs;
  const double ratio = s_.sleep.force_ratio;
  const std::uint32_t need = s_.sleep.steps;
  const std::size_t np = pairs_.size();

  // Unbalanced force |F + m g| or moment |M| / r above `r` times the weight.
  auto unbalanced = [&](std::size_t i, double r) {
    const double m = p_.mass[i], lim = r * m * g, rad = p_.radius[i];
    const double ux = p_.fx[i] + m * gx, uy = p_.fy[i] + m * gy;
    return ux * ux + uy * uy > lim * lim || p_.moment[i] * p_.moment[i] > lim * lim * rad * rad;
  };
  auto moving = [&](std::size_t i) {
    const double s = p_.omega[i] * p_.radius[i];
    return p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] > vs2 || s * s > vs2;
  };
  auto touching = [&](std::uint32_t i, std::uint32_t j) {
    const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
    const double rs = p_.radius[i] + p_.radius[j];
    return dx * dx + dy * dy < rs * rs;
  };
  bool walls_move = false;
  for (int k = 0; k < w_.polyline_count(); ++k)
    walls_move = walls_move || w_.velocity_x[k] != 0.0 || w_.velocity_y[k] != 0.0;
  auto near_moving_wall = [&](std::size_t i) {
    if (!walls_move) return false;
    for (std::uint32_t q = wc_.start[i]; q < wc_.start[i + 1]; ++q) {
      const int poly = w_.polyline[wc_.feature[q] >> 1];
      if (w_.velocity_x[poly] != 0.0 || w_.velocity_y[poly] != 0.0) return true;
    }
    return false;
  };

  // 0. Disks that fell asleep last step have now had their pairs evaluated at rest.
  bool changed = !skip_valid_;
  if (sleeping_ > 0)
    for (auto& a : asleep_)
      if (a == kJustAsleep) {
        a = kAsleep;
        changed = true;
      }

  // 1. Wake. Decisions use the state of this step only (then applied together), so they do
  //    not depend on the order of the particles.
  woke_.assign(sleeping_ > 0 ? n : 0, 0);
  if (sleeping_ > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (asleep_[i] == kAwake) continue;
      if (p_.inv_mass[i] == 0.0) {  // fixed by the caller meanwhile: no longer ours
        asleep_[i] = kAwake;
        --sleeping_;
        continue;
      }
      if (unbalanced(i, ratio) || near_moving_wall(i)) woke_[i] = 1;
    }
    // Approached by a moving disk: listed with it (closer than R_i + R_j + skin). Waking
    // only on touch froze the struck disk for its first step of contact, and the next one
    // for its first, ...: a projectile on a pile (Sleep.ProjectileWakesASleepingPile...)
    // then rebounded with 2 % more momentum change than without sleeping; waking on approach
    // brings that to 1e-4, the spread of a 0.1 um nudge of the pile.
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t i = pairs_.i[q], j = pairs_.j[q];
      const bool si = asleep_[i] != kAwake, sj = asleep_[j] != kAwake;
      if (si == sj) continue;
      const std::uint32_t s = si ? i : j, a = si ? j : i;
      if (p_.inv_mass[a] > 0.0 && moving(a)) woke_[s] = 1;
    }
    bool any = false;
    for (std::size_t i = 0; i < n && !any; ++i) any = woke_[i] != 0;
    // A change nearby: the sleeping disks touching one woken above wake with it.
    for (std::size_t q = 0; any && q < np; ++q) {
      const std::uint32_t i = pairs_.i[q], j = pairs_.j[q];
      if (woke_[i] == 1 && woke_[j] == 0 && asleep_[j] != kAwake && touching(i, j)) woke_[j] = 2;
      else if (woke_[j] == 1 && woke_[i] == 0 && asleep_[i] != kAwake && touching(i, j)) woke_[i] = 2;
    }
    for (std::size_t i = 0; any && i < n; ++i)
      if (woke_[i]) {
        asleep_[i] = kAwake;
        calm_[i] = 0;
        --sleeping_;
        ++stats_.woke;
        changed = true;
      }
  }

  // 2. Steps at rest of the awake movable disks, looked at every 8th step (the rest count
  //    goes up by 8 each time): a pass over all disks every step cost 7 % of a 20,000-disk
  //    dam break's step with nothing at rest (bench/micro_kernel.cpp).
  constexpr std::uint32_t kEvery = 8;
  const bool look = stats_.steps % kEvery == 0;
  std::size_t ready = 0;
  for (std::size_t i = 0; look && i < n; ++i) {
    if (asleep_[i] != kAwake || p_.inv_mass[i] == 0.0) continue;
    const bool calm = (woke_.empty() || !woke_[i]) && !moving(i) && !unbalanced(i, 0.5 * ratio);
    calm_[i] = calm ? std::min(calm_[i] + kEvery, need) : 0;
    if (calm_[i] >= need) ++ready;
  }

  // 3. Fall asleep: at rest long enough, and so is every disk it touches or is bonded to.
  if (ready > 0) {
    auto settled = [&](std::uint32_t j) {
      return asleep_[j] != kAwake || p_.inv_mass[j] == 0.0 || calm_[j] >= need;
    };
    std::vector<std::uint8_t> ok(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      ok[i] = asleep_[i] == kAwake && p_.inv_mass[i] > 0.0 && calm_[i] >= need && !near_moving_wall(i);
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t i = pairs_.i[q], j = pairs_.j[q];
      if (!(ok[i] || ok[j]) || !touching(i, j)) continue;
      if (!settled(j)) ok[i] = 0;
      if (!settled(i)) ok[j] = 0;
    }
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      const std::uint32_t i = bonds_.i[k], j = bonds_.j[k];
      if (!settled(j)) ok[i] = 0;
      if (!settled(i)) ok[j] = 0;
    }
    double ke = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i]) continue;
      const double m = p_.mass[i];
      ke += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) +
            0.5 * disk_inertia(m, p_.radius[i]) * p_.omega[i] * p_.omega[i];
      p_.vx[i] = p_.vy[i] = p_.omega[i] = 0.0;
      asleep_[i] = kJustAsleep;
      ++sleeping_;
      ++stats_.fell_asleep;
      changed = true;
    }
    dissipated_.dissipated_sleep += ke;
  }

  // The flags change with the sleep states; every 64 steps they are renewed anyway (a disk
  // fixed by the caller meanwhile becomes still).
  if (changed || ++flags_age_ >= 64) sleep_flags();
}

void Simulation::sleep_flags() {
  flags_age_ = 0;
  if (sleeping_ == 0) {
    skip_valid_ = false;
    return;
  }
  const std::size_t n = p_.size(), np = pairs_.size();
  // Still: asleep with its pairs evaluated at rest, or fixed and not moving. Quiet: still,
  // with still partners only, no moving wall nearby and walls of one polyline at most.
  std::vector<std::uint8_t> still(n);
  quiet_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    still[i] = asleep_[i] == kAsleep ||
               (p_.inv_mass[i] == 0.0 && p_.vx[i] == 0.0 && p_.vy[i] == 0.0 && p_.omega[i] == 0.0);
  bool walls_move = false;
  for (int k = 0; k < w_.polyline_count(); ++k)
    walls_move = walls_move || w_.velocity_x[k] != 0.0 || w_.velocity_y[k] != 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    bool q = asleep_[i] == kAsleep && sleep_wpoly_.size() == n && sleep_wpoly_[i] != -2;
    if (q && walls_move)
      for (std::uint32_t c = wc_.start[i]; c < wc_.start[i + 1]; ++c) {
        const int poly = w_.polyline[wc_.feature[c] >> 1];
        if (w_.velocity_x[poly] != 0.0 || w_.velocity_y[poly] != 0.0) q = false;
      }
    quiet_[i] = q;
  }
  const std::size_t npb = (np + kBlock - 1) / kBlock;
  pair_skip_.assign(npb, 1);
  for (std::size_t q = 0; q < np; ++q) {
    const std::uint32_t i = pairs_.i[q], j = pairs_.j[q];
    if (still[i] && still[j]) continue;
    pair_skip_[q / kBlock] = 0;
    quiet_[i] = quiet_[j] = 0;
  }
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = bonds_.i[k], j = bonds_.j[k];
    if (!(still[i] && still[j])) quiet_[i] = quiet_[j] = 0;
  }
  skip_valid_ = true;
}

}  // namespace runout::core
