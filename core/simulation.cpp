#include "core/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>

#include "core/contact_attraction.hpp"
#include "core/contact_bond.hpp"
#include "core/contact_hooke.hpp"
#include "core/contact_linear.hpp"
#include "core/contact_rolling.hpp"
#include "core/error.hpp"
#include "core/omp_region.hpp"

namespace runout::core {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::size_t block_count(std::size_t n) { return (n + Simulation::kBlock - 1) / Simulation::kBlock; }

// Asks for the cache lines of the arrays over elements [i0, i1) all at once, to write them
// (Write) or to read them: ahead of a loop that would otherwise miss on them one after
// another. For the disks at a team share's boundary, whose lines the other core wrote last
// (pair_pass(): at 5k disks on 2 threads, vCPUs far apart, thread t's hand-off took 4.9k TSC
// cycles a step without, 3.0k with; bench/RESULTS.md, 2026-12-23 night). A hint only.
// Line by line from the address of element i0 to that of i1 - 1 (the arrays need not start
// on a line).
template <bool Write>
void prefetch_lines(std::initializer_list<const double*> arrays, std::size_t i0, std::size_t i1) {
  constexpr std::uintptr_t kLine = 64;
  if (i1 <= i0) return;
  for (const double* a : arrays) {
    const std::uintptr_t last = reinterpret_cast<std::uintptr_t>(a + i1 - 1);
    for (std::uintptr_t p = reinterpret_cast<std::uintptr_t>(a + i0) & ~(kLine - 1); p <= last; p += kLine)
      __builtin_prefetch(reinterpret_cast<const void*>(p), Write ? 1 : 0, 3);
  }
}

// Sum of v[0 .. n), in that order (per-block partial sums: a fixed order on any thread count).
double sum_in_order(const double* v, std::size_t n) {
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += v[k];
  return s;
}

double sum_blocks(std::vector<double>& blk) {
  const double s = sum_in_order(blk.data(), blk.size());
  std::fill(blk.begin(), blk.end(), 0.0);
  return s;
}

// Dispatch of the contact law's pure functions.
template <ContactLaw L, bool E>
inline ContactForce law_force(const PairParams& pp, const ContactKinematics& k, double& hist,
                              double dt) {
  if constexpr (L == ContactLaw::Linear) return linear::force<E>(pp, k, hist, dt);
  else return hooke::force<E>(pp, k, hist, dt);
}

template <ContactLaw L>
inline double law_strain(const PairParams& pp, const ContactKinematics& k, double hist) {
  if constexpr (L == ContactLaw::Linear) return linear::strain_energy(pp, k, hist);
  else return hooke::strain_energy(pp, k, hist);
}

template <ContactLaw L>
inline double law_kr(const PairParams& pp, const ContactKinematics& k) {
  if constexpr (L == ContactLaw::Linear) return linear::rolling_stiffness(pp, k);
  else return hooke::rolling_stiffness(pp, k);
}

// Normal force the rolling limit uses: the elastic part (PFC rrlinear) for Linear, the
// total normal force for Hooke (LAMMPS granular, see docs/lammps-laws.md).
template <ContactLaw L>
inline double rolling_fn(const PairParams& pp, const ContactKinematics& k, const ContactForce& c) {
  if constexpr (L == ContactLaw::Linear) return linear::normal_stiffness(pp, k) * k.overlap;
  else return std::abs(c.fn);
}

// Lever arm from a centre to the contact point: PFC places the contact point in the middle
// of the overlap; LAMMPS uses the radius.
template <ContactLaw L>
inline double lever_arm(double r, double overlap) {
  if constexpr (L == ContactLaw::Linear) return r - 0.5 * overlap;
  else return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Construction and validation

double stable_time_step(const Particles& p, const Walls& w, const MaterialTable& mat,
                        ContactLaw law) {
  const std::size_t nm = mat.size();
  std::vector<bool> used(nm, false), wall_used(nm, false);
  for (auto m : p.material) used[m] = true;
  for (auto m : w.material) wall_used[m] = true;
  // Stiffest normal, shear and rolling-force stiffness per particle material.
  std::vector<double> kn_max(nm, 0.0), ks_max(nm, 0.0), kroll_max(nm, 0.0);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) {
      const PairParams& pp = mat.pair(a, b);
      // Material b may be used by particles and by walls alike: each kind of contact is
      // bounded on its own (a wall contact is stiffer, but only a disk-disk contact carries
      // a bond). Bounding both by the wall case alone dropped the bond, so a wall of the
      // bonding material made the limit too large (a bonded lattice with pb_emod = 10 emod
      // blew up at 0.9x the stated limit: HardCases.BondedLatticeStableAtNineTenthsWithWall).
      for (const bool wall : {false, true}) {
        if (wall ? !wall_used[b] : !used[b]) continue;
        double kn = 0.0, ks = 0.0;
        if (law == ContactLaw::Linear) {
          // kn = 2 E* min(R1,R2)/(R1+R2) <= E* between disks; 2 E* against a wall (L = R).
          kn = (wall ? 2.0 : 1.0) * pp.emod;
          ks = kn * pp.inv_kratio;
        } else {
          kn = pp.kn;
          ks = pp.kt;
        }
        // A parallel bond adds kn_bar A_bar = pb_emod 2 min(R1,R2)/(R1+R2) <= pb_emod in
        // parallel with the contact, and kn_bar I_bar <= pb_emod R^2/3 in rotation.
        if (pp.pb_emod > 0.0 && !wall) {
          kn += pp.pb_emod;
          ks += pp.pb_emod * pp.pb_inv_kratio;
          kroll_max[a] = std::max(kroll_max[a], pp.pb_emod / 3.0);
        }
        kn_max[a] = std::max(kn_max[a], kn);
        ks_max[a] = std::max(ks_max[a], ks);
        if (pp.rr_fric > 0.0)
          kroll_max[a] = std::max(kroll_max[a], law == ContactLaw::Linear ? ks : pp.kroll);
      }
    }
  constexpr double kContacts = 6.0;
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0.0) continue;
    const auto m = p.material[i];
    const double r = p.radius[i];
    const double k_tran = kContacts * kn_max[m];
    // Rolling stiffness kr = k R^2 with R <= r (the wall case).
    const double k_rot = kContacts * (ks_max[m] + kroll_max[m]) * r * r;
    if (k_tran > 0.0) dt = std::min(dt, std::sqrt(p.mass[i] / k_tran));
    if (k_rot > 0.0) dt = std::min(dt, std::sqrt(disk_inertia(p.mass[i], r) / k_rot));
  }
  return dt;
}

Simulation::Simulation(Particles particles, Walls walls, MaterialTable materials,
                       Settings settings)
    : p_(std::move(particles)), w_(std::move(walls)), mat_(std::move(materials)), s_(settings) {
  if (mat_.size() == 0) throw InputError("no material defined");
  for (std::size_t m = 0; m < mat_.size(); ++m) validate(mat_[m], s_.law);
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string who = "particle " + std::to_string(p_.id[i]);
    if (!(std::isfinite(p_.x[i]) && std::isfinite(p_.y[i])))
      throw InputError(who + ": position (" + num(p_.x[i]) + ", " + num(p_.y[i]) +
                       ") is not finite");
    if (!(std::isfinite(p_.vx[i]) && std::isfinite(p_.vy[i]) && std::isfinite(p_.omega[i])))
      throw InputError(who + ": velocity or spin is not finite");
    if (!(std::isfinite(p_.radius[i]) && p_.radius[i] > 0.0))
      throw InputError(who + ": radius " + num(p_.radius[i]) + " m is invalid; need > 0");
    if (!(std::isfinite(p_.mass[i]) && p_.mass[i] > 0.0))
      throw InputError(who + ": mass " + num(p_.mass[i]) +
                       " kg is invalid; need a density > 0");
    if (p_.material[i] >= mat_.size())
      throw InputError(who + ": material index " + std::to_string(p_.material[i]) +
                       " is undefined; " + std::to_string(mat_.size()) + " materials exist");
    r_max_ = std::max(r_max_, p_.radius[i]);
  }
  if (!(p_.fx_ext.empty() && p_.fy_ext.empty()) && (p_.fx_ext.size() != n || p_.fy_ext.size() != n))
    throw InputError("external forces: fx_ext and fy_ext need one value per particle (" +
                     std::to_string(n) + "), got " + std::to_string(p_.fx_ext.size()) + " and " +
                     std::to_string(p_.fy_ext.size()));
  for (int k = 0; k < w_.polyline_count(); ++k)
    if (w_.material[k] >= mat_.size())
      throw InputError("wall " + std::to_string(k) + ": material index " +
                       std::to_string(w_.material[k]) + " is undefined");
  if (!(s_.local_damping >= 0.0 && s_.local_damping < 1.0))
    throw InputError("local_damping = " + num(s_.local_damping) + " is invalid; need 0 <= alpha < 1");
  if (!(std::isfinite(s_.gravity_x) && std::isfinite(s_.gravity_y)))
    throw InputError("gravity is not finite");
  if (s_.skin < 0.0 || !std::isfinite(s_.skin))
    throw InputError("skin = " + num(s_.skin) + " m is invalid; need >= 0 (0 = automatic)");
  skin_ = s_.skin > 0.0 ? s_.skin : 0.2 * std::max(r_max_, 1e-12);
  p_.pad_arrays();  // no page shared by two arrays: the threads split them by index
  rolling_ = mat_.any_rolling();
  range_ = mat_.attraction_range();
  attract_ = range_ > 0.0;

  dt_crit_ = stable_time_step(p_, w_, mat_, s_.law);
  if (!(s_.dt >= 0.0) || !std::isfinite(s_.dt))
    throw InputError("time step dt = " + num(s_.dt) + " s is invalid; need >= 0 (0 = automatic)");
  if (s_.dt > 0.0) {
    if (s_.dt > dt_crit_)
      throw InputError("time step dt = " + num(s_.dt) + " s is above the stable limit " +
                       num(dt_crit_) +
                       " s (sqrt(m/k) of the lightest disk and stiffest contact, PFC2D "
                       "estimate with 6 contacts); use dt <= " + num(dt_crit_) +
                       " s, or dt = 0 for " + num(s_.dt_safety) + " x the limit");
    dt_ = s_.dt;
  } else {
    if (!(s_.dt_safety > 0.0 && s_.dt_safety <= 1.0))
      throw InputError("dt_safety = " + num(s_.dt_safety) + " is invalid; need 0 < f <= 1");
    dt_ = std::isfinite(dt_crit_) ? s_.dt_safety * dt_crit_ : 1e-4;
  }
  wall_fx_.assign(w_.polyline_count(), 0.0);
  wall_fy_.assign(w_.polyline_count(), 0.0);
  set_sleep(s_.sleep);

  // Initial overlaps beyond the tolerance are refused: they would release spurious energy.
  rebuild();
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      const std::uint32_t j = pairs_.j[q];
      const double d = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]);
      const double ov = p_.radius[i] + p_.radius[j] - d;
      const double rmin = std::min(p_.radius[i], p_.radius[j]);
      if (ov > s_.max_initial_overlap * rmin)
        throw InputError("particles " + std::to_string(p_.id[i]) + " and " +
                         std::to_string(p_.id[j]) + " overlap by " + num(ov) + " m (" +
                         num(100.0 * ov / rmin) + " % of the smaller radius); the limit is " +
                         num(100.0 * s_.max_initial_overlap) +
                         " %: separate them or raise max_initial_overlap");
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = wc_.start[i]; q < wc_.start[i + 1]; ++q) {
      double cx, cy;
      if (!closest_point(w_, wc_.feature[q], p_.x[i], p_.y[i], cx, cy)) continue;
      const double ov = p_.radius[i] - std::hypot(cx - p_.x[i], cy - p_.y[i]);
      if (ov > s_.max_initial_overlap * p_.radius[i])
        throw InputError("particle " + std::to_string(p_.id[i]) + " overlaps wall " +
                         std::to_string(w_.polyline[wc_.feature[q] >> 1]) + " by " + num(ov) +
                         " m; the limit is " + num(100.0 * s_.max_initial_overlap) +
                         " % of its radius");
    }
}

void Simulation::set_wall_velocity(int k, double vx, double vy) {
  if (k < 0 || k >= w_.polyline_count())
    throw InputError("wall " + std::to_string(k) + " does not exist");
  const bool moved = walls_move();
  w_.velocity_x[k] = vx;
  w_.velocity_y[k] = vy;
  // Anchored disks have no wall candidates while the walls stand still (rebuild()).
  if (!anchored_id_.empty() && !moved && walls_move()) needs_rebuild_ = true;
  wake_all();
}

void Simulation::set_external_force(std::uint32_t id, double fx, double fy) {
  if (!(std::isfinite(fx) && std::isfinite(fy)))
    throw InputError("external force on particle " + std::to_string(id) + " is not finite");
  if (p_.fx_ext.empty()) {
    p_.fx_ext.assign(p_.size(), 0.0);
    p_.fy_ext.assign(p_.size(), 0.0);
  }
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.id[i] == id) {
      p_.fx_ext[i] = fx;
      p_.fy_ext[i] = fy;
      wake_all();
      return;
    }
  throw InputError("external force: no particle with id " + std::to_string(id));
}

void Simulation::set_gravity(double gx, double gy) {
  s_.gravity_x = gx;
  s_.gravity_y = gy;
  wake_all();
}

void Simulation::wall_force(int k, double& fx, double& fy) const {
  fx = wall_fx_.at(k);
  fy = wall_fy_.at(k);
}

// ---------------------------------------------------------------------------------------
// Time loop

// Calls f.template operator()<Law, Rolling, Energy>() for the parts this scene enables: the
// one place where the compiled combinations are listed.
template <class F>
void Simulation::dispatch(F&& f) {
  const bool e = s_.track_energy;
  if (s_.law == ContactLaw::Linear) {
    if (rolling_) e ? f.template operator()<ContactLaw::Linear, true, true>() : f.template operator()<ContactLaw::Linear, true, false>();
    else e ? f.template operator()<ContactLaw::Linear, false, true>() : f.template operator()<ContactLaw::Linear, false, false>();
  } else {
    if (rolling_) e ? f.template operator()<ContactLaw::Hooke, true, true>() : f.template operator()<ContactLaw::Hooke, true, false>();
    else e ? f.template operator()<ContactLaw::Hooke, false, true>() : f.template operator()<ContactLaw::Hooke, false, false>();
  }
}

void Simulation::step() {
  dispatch([this]<ContactLaw L, bool R, bool E>() { step_impl<L, R, E>(1); });
}

void Simulation::prepare() {
  if (forces_ready_) return;
  dispatch([this]<ContactLaw L, bool R, bool E>() { evaluate_forces<L, R, E>(); });
}

void Simulation::mark_step() {
  if (s_.time_steps) clock_.step_start_s.push_back(omp_get_wtime());
}

void Simulation::run(std::uint64_t n) {
  if (s_.time_steps) {  // room for n marks: no growth in a team region (geometric, for many short runs)
    std::vector<double>& v = clock_.step_start_s;
    if (v.capacity() < v.size() + n) v.reserve(std::max(v.size() + n, 2 * v.capacity()));
  }
  dispatch([this, n]<ContactLaw L, bool R, bool E>() {
    for (std::uint64_t k = 0; k < n;) k += step_impl<L, R, E>(n - k);
  });
}

template <ContactLaw L, bool Rolling, bool E>
void Simulation::evaluate_forces() {
  if (needs_rebuild_) rebuild();
  // Forces at the initial state: no history increment and no dissipation (dt = 0).
  const double dt = dt_;
  dt_ = 0.0;
  if (pore_) pore_pass();
  if (!bonds_.i.empty()) bond_pass();
  pair_pass<L, Rolling, E, false>();  // with the attraction, then the particle pass
  dt_ = dt;
  forces_ready_ = true;
}

template <ContactLaw L, bool Rolling, bool E>
std::uint64_t Simulation::step_impl(std::uint64_t n) {
  if (!forces_ready_) evaluate_forces<L, Rolling, E>();
  const bool timed = s_.time_phases;
  const double t0 = timed ? omp_get_wtime() : 0.0;
  // Eqs. 1-2: half kick with F(t), then x(t+dt). Where the scene allows (team_step_ok()),
  // in the parallel region of the pair pass, which then does the rest of the step, and of
  // up to n steps, until the list must be rebuilt (it returns false after that drift).
  TeamRun team;
  const bool teamed = team_step_ok();
  if (!teamed) mark_step();  // a team's thread 0 marks its steps
  const bool whole = teamed ? pair_pass<L, Rolling, E, true, true>(n, &team) : (drift(), false);
  double t1 = timed ? omp_get_wtime() : 0.0;
  if (timed) {
    const double d = teamed ? team.drift_seconds : t1 - t0;
    stats_.seconds_drift += d;
    stats_.seconds_forces += t1 - t0 - d;
  }
  std::uint64_t done = team.steps;
  if (!whole) {  // one more step, drifted: its forces
    if (rebuild_due()) {
      rebuild();
      const double t = timed ? omp_get_wtime() : 0.0;
      stats_.seconds_rebuild += t - t1;
      t1 = t;
    }
    if (pore_) pore_pass();            // F(t+dt): pore water, bonds,
    if (!bonds_.i.empty()) bond_pass();
    pair_pass<L, Rolling, E, true>();  // pairs and attraction, then the particle pass with
                                       // the second half kick (eq. 3)
    if (timed) stats_.seconds_forces += omp_get_wtime() - t1;
    ++done;
  }
  if (!bonds_.i.empty()) remove_failed_bonds();
  if (s_.sleep.enabled) sleep_update();
  for (std::uint64_t k = 0; k < done; ++k) {  // a sum per step: the same time as n step()s
    time_ += dt_;
    ++stats_.steps;
  }
  if (s_.time_steps) clock_.end_s = omp_get_wtime();
  return done;
}

// The Verlet criterion: a disk may have moved more than half the skin since the last build
// (walls included), or the store is stale.
bool Simulation::rebuild_due() const {
  return needs_rebuild_ || max_disp_ + wall_shift_ > 0.5 * skin_;
}

bool Simulation::team_step_ok() const {
  return !s_.sleep.enabled && !pore_ && bonds_.i.empty() && !needs_rebuild_ &&
         static_cast<std::int64_t>(p_.size()) >= s_.parallel_min && team_chunks(omp_get_max_threads());
}

void Simulation::drift() {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  // Without sleeping, the forces are zeroed here, where they are read anyway, for the pair
  // pass to add to (with sleeping, quiet disks keep theirs: the pair pass zeroes the rest).
  const bool zero = !s_.sleep.enabled;
  auto kick_drift = [this, zero](std::int64_t i0, std::int64_t i1) {
    return zero ? kick_drift_block<false>(i0, i1) : kick_drift_block<true>(i0, i1);
  };
  const auto blk = static_cast<std::int64_t>(kBlock);
  double v2max = 0.0;
  const bool parallel = n >= s_.parallel_min && omp_get_max_threads() > 1;  // see for_each_index()
  if (parallel && team_chunks(omp_get_max_threads())) {
    // Each thread the disks whose particle pass it did in the last step (team_share()),
    // in blocks, with stealing (TeamQueue; the largest speed is the same in any order).
    const int nt = omp_get_max_threads();
    plan_team_shares(nt);
    team_drift_.reset(nt);
    for (int t = 0; t < nt; ++t) {
      const TeamShare sh = team_share(t, nt);
      team_drift_.set(t, 0, static_cast<std::uint32_t>((sh.i1 - sh.i0 + kBlock - 1) / kBlock));
    }
#pragma omp parallel num_threads(nt) reduction(max : v2max)
    team_drift_.run(omp_get_thread_num(), [&](int s, std::uint32_t k) {
      const TeamShare sh = team_share(s, nt);  // block k of share s
      const auto i0 = static_cast<std::int64_t>(sh.i0 + k * kBlock);
      v2max = std::max(v2max, kick_drift(i0, std::min(i0 + blk, static_cast<std::int64_t>(sh.i1))));
    });
  } else if (parallel && !fused_particle_pass()) {
    // The particle pass ran in blocks on the threads (particle_pass()): the same split.
    // Fused into a pair pass on one thread, it left every disk in thread 0's cache, and a
    // drift on two threads cost more than on one: a sparse 5000-disk scene with fewer
    // than parallel_min pairs ran 17-21 % slower on 2 threads than on 1
    // (build/bin/runout_sparse_team, bench/RESULTS.md).
    const std::int64_t nb = (n + blk - 1) / blk;
#pragma omp parallel for schedule(static) reduction(max : v2max)
    for (std::int64_t b = 0; b < nb; ++b) v2max = std::max(v2max, kick_drift(b * blk, std::min(n, (b + 1) * blk)));
  } else {
    v2max = kick_drift(0, n);
  }
  max_disp_ += std::sqrt(v2max) * dt_;
  forces_zeroed_ = zero;
  move_walls();
}

// Eqs. 1-2 for disks [i0, i1): the half kick, then the drift; returns the largest squared
// speed [m^2/s^2]. Without sleeping (Sleep false: no disk is asleep) a plain loop that the
// compiler vectorises, with the forces zeroed after; with sleeping, sleeping disks stay and
// every disk keeps its force.
template <bool Sleep>
double Simulation::kick_drift_block(std::int64_t i0, std::int64_t i1) {
  const double dt = dt_, h = 0.5 * dt_;
  const double gx = s_.gravity_x, gy = s_.gravity_y;
  double* __restrict x = p_.x.data();
  double* __restrict y = p_.y.data();
  double* __restrict vx = p_.vx.data();
  double* __restrict vy = p_.vy.data();
  double* __restrict om = p_.omega.data();
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict mz = p_.moment.data();
  const double* __restrict im = p_.inv_mass.data();
  const double* __restrict ii = p_.inv_inertia.data();
  const std::uint8_t* __restrict sl = Sleep && sleeping_ > 0 ? asleep_.data() : nullptr;
  double m = 0.0;
#pragma omp simd reduction(max : m)
  for (std::int64_t i = i0; i < i1; ++i) {
    if constexpr (Sleep) {
      if (sl != nullptr && sl[i]) continue;
    }
    const double mobile = im[i] > 0.0 ? 1.0 : 0.0;  // fixed particles keep their velocity
    const double ux = vx[i] + h * (fx[i] * im[i] + gx * mobile);
    const double uy = vy[i] + h * (fy[i] * im[i] + gy * mobile);
    vx[i] = ux;
    vy[i] = uy;
    om[i] += h * mz[i] * ii[i];
    if constexpr (!Sleep) {
      fx[i] = 0.0;
      fy[i] = 0.0;
      mz[i] = 0.0;
    }
    x[i] += ux * dt;
    y[i] += uy * dt;
    const double v2 = ux * ux + uy * uy;
    m = m > v2 ? m : v2;
  }
  return m;
}

bool Simulation::walls_move() const {
  for (int k = 0; k < w_.polyline_count(); ++k)
    if (w_.velocity_x[k] != 0.0 || w_.velocity_y[k] != 0.0) return true;
  return false;
}

// Walls with a velocity move by it over one step (drift()).
void Simulation::move_walls() {
  const double dt = dt_;
  double wall_step = 0.0;  // largest wall displacement this step [m]
  for (int k = 0; k < w_.polyline_count(); ++k) {
    const double ux = w_.velocity_x[k], uy = w_.velocity_y[k];
    if (ux == 0.0 && uy == 0.0) continue;
    w_.translate(k, ux * dt, uy * dt);
    wg_current_ = false;
    wall_step = std::max(wall_step, std::hypot(ux, uy) * dt);
  }
  wall_shift_ += wall_step;
}

template <ContactLaw L, bool Rolling, bool E, bool Integrate, bool Drift>
bool Simulation::pair_pass(std::uint64_t steps, TeamRun* run) {
  // One flat loop over the listed pairs, in blocks of kBlock. The body is free of branches,
  // so the compiler vectorises it (SIMD over pairs, gathers for the particles); it writes
  // each pair's force and moments into a buffer (on the stack, or the list's out_* arrays
  // with sleeping on, kept between steps), to which the attraction is added. A plain loop
  // then adds the buffer to both particles (p_.fx, fy, moment) in pair order. Blocks run in
  // chunks of chunk_blocks_, each thread a contiguous share of them in order. rebuild()
  // picks a chunk size for which no particle is in two chunks of the same parity (the list
  // is in cell order, so a chunk spans a narrow band of particles): then only neighbouring
  // chunks share particles, and only the first chunk of each share needs care (below).
  // Without such a size, all chunks run on one thread. Each particle gets its pair forces
  // summed in pair order whatever the thread count and share sizes, and whether sleeping
  // is on or off. Then the particle pass (walls, bonds, external forces, damping, the
  // second half kick), fused into the chunks where they allow it (below), else as a pass
  // of its own.
  //
  // Drift: whole steps, up to `steps` of them, in one parallel region (team_step_ok()):
  // each thread drifts the disks it finishes; at a barrier per step, the largest speed of
  // all decides whether the list must be rebuilt first. If so, the region ends after that
  // drift and the call returns false (run->steps steps done, the next one drifted);
  // otherwise it returns true after `steps` steps. The caller books the steps' time.
  const std::size_t np = pairs_.size();
  const std::size_t n = p_.size();
  const std::int64_t nb = static_cast<std::int64_t>((np + kBlock - 1) / kBlock);
  const bool store = s_.sleep.enabled;
  if (store) ensure_pair_outputs();
  const double dt = dt_;
  const double* x_ = p_.x.data();
  const double* y_ = p_.y.data();
  const double* vx_ = p_.vx.data();
  const double* vy_ = p_.vy.data();
  const double* om_ = p_.omega.data();
  const double* rad_ = p_.radius.data();
  const double* im_ = p_.inv_mass.data();
  const std::uint16_t* mat_p = p_.material.data();
  const std::uint32_t* ii_ = pairs_.i.data();
  const std::uint32_t* jj_ = pairs_.j.data();
  double* ht_ = pairs_.hist_t.data();
  double* hr_ = Rolling ? pairs_.hist_r.data() : nullptr;
  const PairParams* table = mat_.pairs().data();
  const std::size_t nm = mat_.size();
  const PairParams pp0 = table[0];

  // Contact forces of pairs [q0, q1) into o*[q - q0].
  auto block = [=](std::size_t q0, std::size_t q1, auto params, double* ofx_, double* ofy_,
                   double* omi_, double* omj_, double& e_dash_out, double& e_fric_out,
                   double& e_roll_out) {
    // Local restrict copies: the vectoriser does not see through the closure.
    const double* __restrict x = x_, * __restrict y = y_, * __restrict vx = vx_,
                             * __restrict vy = vy_, * __restrict w = om_, * __restrict rad = rad_,
                             * __restrict im = im_;
    const std::uint32_t* __restrict ii = ii_ + q0, * __restrict jj = jj_ + q0;
    double* __restrict ht = ht_ + q0, * __restrict hr = Rolling ? hr_ + q0 : nullptr,
                       * __restrict ofx = ofx_, * __restrict ofy = ofy_, * __restrict omi = omi_,
                       * __restrict omj = omj_;
    double e_dash = 0.0, e_fric = 0.0, e_roll = 0.0;
    const std::size_t m = q1 - q0;
#pragma omp simd reduction(+ : e_dash, e_fric, e_roll)
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t i = ii[q], j = jj[q];
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double ri = rad[i], rj = rad[j];
      const double rsum = ri + rj;
      const double d2 = dx * dx + dy * dy;
      const double imsum = im[i] + im[j];
      // Apart, or two fixed particles: zero force and history reset, by selection.
      const bool touch = d2 < rsum * rsum && imsum > 0.0;
      const double d = std::sqrt(touch ? d2 : rsum * rsum);
      // One division for both 1/d and m_eff = 1/(1/m_i + 1/m_j).
      const double inv_both = 1.0 / (d * (touch ? imsum : 1.0));
      const double inv = (touch ? imsum : 1.0) * inv_both;
      const double nx = dx * inv, ny = dy * inv;
      ContactKinematics k;
      k.meff = d * inv_both;
      k.overlap = rsum - d;
      const double ai = lever_arm<L>(ri, k.overlap), aj = lever_arm<L>(rj, k.overlap);
      const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
      k.vn = dvx * nx + dvy * ny;
      k.vt = touch ? -dvx * ny + dvy * nx - (w[j] * aj + w[i] * ai) : 0.0;
      k.wrel = w[i] - w[j];
      k.r_min = std::min(ri, rj);
      k.r_sum = rsum;
      k.r_roll = ri * rj / rsum;
      const PairParams& pp = params(q);
      double h = touch ? ht[q] : 0.0;
      ContactForce c = law_force<L, E>(pp, k, h, dt);
      ht[q] = touch ? h : 0.0;
      double m_roll = 0.0;
      if constexpr (Rolling) {
        double hm = touch ? hr[q] : 0.0;
        const double kr = law_kr<L>(pp, k);
        const double er = rolling::update<E>(kr > 0.0 ? kr : 1.0, pp.rr_fric, k.r_roll,
                                             rolling_fn<L>(pp, k, c), k.wrel, dt, hm);
        hr[q] = touch ? hm : 0.0;
        m_roll = touch ? hm : 0.0;
        if constexpr (E) e_roll += touch ? er : 0.0;
      }
      const double fn = touch ? c.fn : 0.0, fs = touch ? c.fs : 0.0;
      // Force on i: -fn n + fs t, t = (-ny, nx); -F on j.
      ofx[q] = -fn * nx - fs * ny;
      ofy[q] = -fn * ny + fs * nx;
      omi[q] = ai * fs + m_roll;
      omj[q] = aj * fs - m_roll;
      if constexpr (E) {
        e_dash += touch ? c.e_dashpot : 0.0;
        e_fric += touch ? c.e_friction : 0.0;
      }
    }
    e_dash_out += e_dash;
    e_fric_out += e_fric;
    e_roll_out += e_roll;
  };

  // Short-range attraction (contact_attraction.hpp) of pairs [q0, q1), added to o*[q - q0]:
  // central, so no moments. The list covers every pair within the range (rebuild() extends
  // the cut-off by range_).
  auto attract = [=](std::size_t q0, std::size_t q1, auto params, double* ofx_, double* ofy_) {
    const double* __restrict x = x_, * __restrict y = y_, * __restrict rad = rad_,
                             * __restrict im = im_;
    const std::uint32_t* __restrict ii = ii_ + q0, * __restrict jj = jj_ + q0;
    double* __restrict ofx = ofx_, * __restrict ofy = ofy_;
    const std::size_t m = q1 - q0;
#pragma omp simd
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t i = ii[q], j = jj[q];
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double d2 = dx * dx + dy * dy;
      const bool ok = d2 > 0.0 && im[i] + im[j] > 0.0;  // coincident or both fixed: nothing
      const double inv = 1.0 / std::sqrt(ok ? d2 : 1.0);
      double f0, inv_d0;
      params(q, f0, inv_d0);
      const double gap = d2 * inv - rad[i] - rad[j];  // d - R_i - R_j
      const double f = ok ? attraction::force(f0, inv_d0, gap) * inv : 0.0;
      // Pulls i towards j (+n) and j towards i.
      ofx[q] += f * dx;
      ofy[q] += f * dy;
    }
  };

  const bool attract_on = attract_;
  // Pairs [q0, q1) into o*: contact, then attraction; energies into block b's sums.
  // With eblk (the skewed steps, E), the block energies go to that step's slice: dashpot,
  // friction and rolling, nb blocks each.
  const std::size_t nbs = static_cast<std::size_t>(nb);
  auto compute = [&, attract_on](std::int64_t b, std::size_t q0, std::size_t q1, double* ofx,
                                 double* ofy, double* omi, double* omj, double* eblk) {
    double e_dash = 0.0, e_fric = 0.0, e_roll = 0.0;
    if (nm == 1) {
      block(q0, q1, [&pp0](std::size_t) -> const PairParams& { return pp0; },
            ofx, ofy, omi, omj, e_dash, e_fric, e_roll);
      if (attract_on) {
        const double f0c = pp0.arr_f0, inv_d0c = pp0.arr_inv_d0;
        attract(q0, q1, [=](std::size_t, double& f0, double& inv_d0) {
          f0 = f0c;
          inv_d0 = inv_d0c;
        }, ofx, ofy);
      }
    } else {
      // Row of the pair table per pair, first in a scalar loop: GCC cannot vectorise
      // gathers of 16-bit material ids, and left the whole pair loop scalar (as in
      // bond_block()).
      std::array<std::uint32_t, kBlock> rows;
      for (std::size_t q = q0; q < q1; ++q)
        rows[q - q0] = static_cast<std::uint32_t>(mat_p[ii_[q]] * nm + mat_p[jj_[q]]);
      const std::uint32_t* row = rows.data();
      block(q0, q1, [table, row](std::size_t q) -> const PairParams& { return table[row[q]]; },
            ofx, ofy, omi, omj, e_dash, e_fric, e_roll);
      if (attract_on)
        attract(q0, q1, [=](std::size_t q, double& f0, double& inv_d0) {
          const PairParams& pp = table[row[q]];
          f0 = pp.arr_f0;
          inv_d0 = pp.arr_inv_d0;
        }, ofx, ofy);
    }
    if constexpr (E) {
      // Stores, not sums: sum_blocks() left the slots at 0, on one thread; on a team, a load
      // here would wait for the line from that core (as in particle_range()).
      if (eblk != nullptr) {
        const auto ub = static_cast<std::size_t>(b);
        eblk[ub] = e_dash;
        eblk[nbs + ub] = e_fric;
        eblk[2 * nbs + ub] = e_roll;
      } else {
        blk_dashpot_[b] = e_dash;
        blk_friction_[b] = e_fric;
        blk_rolling_[b] = e_roll;
      }
    } else {
      (void)eblk;
    }
  };

  // Sleeping: blocks whose pairs all join two still disks keep their stored forces and
  // history (recomputing them would give the same values: no relative motion, no increment,
  // no dissipation), and quiet disks keep their force (particle_pass()).
  const std::uint8_t* skip = store && skip_valid_ ? pair_skip_.data() : nullptr;
  const std::uint8_t* __restrict quiet = store && skip_valid_ ? quiet_.data() : nullptr;
  double* __restrict pfx = p_.fx.data();
  double* __restrict pfy = p_.fy.data();
  double* __restrict pmz = p_.moment.data();
  if (!forces_zeroed_ && !Drift)  // drift() zeroes them without sleeping
    for_each_index(static_cast<std::int64_t>(block_count(n)),
                   static_cast<std::int64_t>(n) >= s_.parallel_min, [&](std::int64_t b) {
      const std::size_t i1 = std::min(n, static_cast<std::size_t>(b + 1) * kBlock);
      for (std::size_t i = static_cast<std::size_t>(b) * kBlock; i < i1; ++i)
        if (quiet == nullptr || !quiet[i]) pfx[i] = pfy[i] = pmz[i] = 0.0;
    });
  forces_zeroed_ = false;
  const std::int64_t cb = std::max<std::int64_t>(chunk_blocks_, 1);
  const std::int64_t nchunk = chunk_count();
  // Adds the forces in o* of pairs [q0, q1) to their disks in [lo, hi), in pair order.
  auto scatter = [&](std::size_t q0, std::size_t q1, const double* __restrict ofx,
                     const double* __restrict ofy, const double* __restrict omi,
                     const double* __restrict omj, std::size_t lo, std::size_t hi) {
    const std::uint32_t* __restrict ii = ii_ + q0;
    const std::uint32_t* __restrict jj = jj_ + q0;
    const std::size_t m = q1 - q0;
    if (quiet == nullptr && lo == 0 && hi == n) {
      for (std::size_t q = 0; q < m; ++q) {
        const std::uint32_t i = ii[q], j = jj[q];
        pfx[i] += ofx[q];
        pfy[i] += ofy[q];
        pmz[i] += omi[q];
        pfx[j] -= ofx[q];
        pfy[j] -= ofy[q];
        pmz[j] += omj[q];
      }
      return;
    }
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t i = ii[q], j = jj[q];
      if (i >= lo && i < hi && (quiet == nullptr || !quiet[i])) {
        pfx[i] += ofx[q];
        pfy[i] += ofy[q];
        pmz[i] += omi[q];
      }
      if (j >= lo && j < hi && (quiet == nullptr || !quiet[j])) {
        pfx[j] -= ofx[q];
        pfy[j] -= ofy[q];
        pmz[j] += omj[q];
      }
    }
  };
  // The four output arrays of block b: the list's out_* with sleeping on, else those of
  // keep (a chunk's worth each, for a chunk whose sums are finished by another thread), else
  // the stack buffer.
  const std::size_t keep_stride = static_cast<std::size_t>(cb) * kBlock;
  struct Out {
    double *fx, *fy, *mi, *mj;
  };
  auto outputs = [&](std::int64_t b, std::int64_t c, double* keep, double* stack) -> Out {
    const std::size_t q0 = static_cast<std::size_t>(b) * kBlock;
    if (store)
      return {pairs_.out_fx.data() + q0, pairs_.out_fy.data() + q0, pairs_.out_mi.data() + q0,
              pairs_.out_mj.data() + q0};
    if (keep != nullptr) {
      double* k = keep + static_cast<std::size_t>(b - c * cb) * kBlock;
      return {k, k + keep_stride, k + 2 * keep_stride, k + 3 * keep_stride};
    }
    return {stack, stack + kBlock, stack + 2 * kBlock, stack + 3 * kBlock};
  };
  // Chunk c: its pairs' forces, added to their disks from lo on. With lo > 0 the outputs are
  // kept (in keep without sleeping), for handoff() to add the rest.
  auto chunk = [&](std::int64_t c, std::size_t lo, double* keep, double* eblk = nullptr) {
    alignas(64) double stack[4 * kBlock];
    const std::int64_t b1 = std::min(nb, (c + 1) * cb);
    for (std::int64_t b = c * cb; b < b1; ++b) {
      const std::size_t q0 = static_cast<std::size_t>(b) * kBlock;
      const std::size_t q1 = std::min(np, q0 + kBlock);
      const Out o = outputs(b, c, keep, stack);
      if (skip == nullptr || !skip[b]) compute(b, q0, q1, o.fx, o.fy, o.mi, o.mj, eblk);
      scatter(q0, q1, o.fx, o.fy, o.mi, o.mj, lo, n);
    }
  };
  // The rest of chunk(c, lo, keep): its forces on the disks below lo.
  auto handoff = [&](std::int64_t c, std::size_t lo, double* keep) {
    const std::int64_t b1 = std::min(nb, (c + 1) * cb);
    for (std::int64_t b = c * cb; b < b1; ++b) {
      const std::size_t q0 = static_cast<std::size_t>(b) * kBlock;
      const Out o = outputs(b, c, keep, nullptr);
      scatter(q0, std::min(np, q0 + kBlock), o.fx, o.fy, o.mi, o.mj, 0, lo);
    }
  };
  // The particle pass, fused: with chunks that keep the parities apart (rebuild()), the
  // disks of range c = [i of the first pair of chunk c, that of chunk c+1) are in chunks c-1
  // and c only (chunk c-2 ends below them, chunk c+1 starts above). So range c is complete
  // once chunks c-1 and c are done, and is passed on then, while its data are in cache. Per
  // disk the work is that of particle_pass(); the sums go by range, in range order.
  const bool fuse = fused_particle_pass();
  auto finish = [&](std::int64_t c) {
    particle_range<L, Rolling, E, Integrate>(range_start(c), range_start(c + 1), c);
  };
  if (fuse) {
    particle_pass_begin();
    range_sums_.resize(static_cast<std::size_t>(nchunk) * range_stride());  // each range writes its own
  }
  const int nt = omp_get_max_threads();
  const bool team = team_chunks(nt);
  if constexpr (Drift) {
    if (!team) {  // callers check team_chunks() first: this is one step without it
      drift();
      forces_zeroed_ = false;
      if (rebuild_due()) return false;
      if (run != nullptr) run->steps = 1;
    }
  }
  if constexpr (Drift) {
    if (team && !walls_move()) {
      // Skewed steps: the region of the lock step below without its barrier per step, where
      // no step needs the sums of the one before (walls at rest, so no wall moves between
      // steps; energies feed nothing back, and are added in step order, below). Thread t
      // waits only for what it reads: thread t + 1's drift before its last chunk (which
      // reads range c1 and adds forces to it), thread t - 1's signal before range c0. So one
      // thread's slow step need not hold up the other at once (the step times of two
      // threads scatter by ~10 % on this project's machines: bench/RESULTS.md, run 25),
      // but the slack is short: thread t + 1 cannot end step k
      // before thread t's last chunk of it, and thread t runs no more than its room for
      // copies (below) into step k + 1 before thread t + 1 has posted its drift of step k.
      // The rebuild test of step k, on the largest speed of all disks after their drift to
      // it, needs every thread's drift: each thread takes it from the counts and speeds the
      // threads post (team_drifted_), the same numbers in the same order, so all decide the
      // same, as between() would. A thread that does not know it yet runs step k anyway,
      // first copying what the step changes (undo_: pair and wall history, the velocities
      // before the second half kick), and puts it back if the test asks for a rebuild (the
      // forces are zeroed after the region). It must know before its drift, and waits when
      // its room for copies is full. So the steps, the rebuilds and every bit are those of
      // the lock step, on any number of threads. The shares stay as planned for the region.
      // On 2 threads at 5k disks this ran 4-6 % faster than the lock step (bench/RESULTS.md,
      // run 31); at 20k, the same within 1 %.
      plan_team_shares(nt);
      handoff_buf_.resize(static_cast<std::size_t>(nt) * 4 * keep_stride);
      // The sums of each range, and with E each pair block's energies, by step modulo
      // kSlices. With E, thread 0 adds them in step order, at the start of its steps, for
      // the steps every thread has finished (posted its next drift), and posts the count
      // (team_summed_); a thread starts writing step k's slice only once step k - kSlices
      // is added. On 2 threads that wait is never long: at the start of step k thread 0 can
      // add step k - 2 (its last chunk of step k - 1 waited for thread 1's drift to step
      // k - 1), while thread 1 needs step k - 3 added to start step k. The rest at the
      // region's end. So the energies are added as on one thread, bit for bit.
      constexpr std::uint64_t kSlices = 3;
      range_sums_.resize(kSlices * static_cast<std::size_t>(nchunk) * range_stride());
      if constexpr (E) skew_blk_.resize(kSlices * 3 * nbs);
      std::uint64_t summed = 0;  // steps whose sums are added (thread 0)
      team_summed_.reset(1);
      auto blk_slice = [&](std::uint64_t m) {  // step m's pair-block energies (E)
        return E ? skew_blk_.data() + (m % kSlices) * 3 * nbs : nullptr;
      };
      auto add_step = [&](std::uint64_t m) {
        particle_pass_end<E>(nchunk, static_cast<std::int64_t>(m % kSlices) * nchunk, blk_slice(m), nbs);
      };
      // Room for the copies: a fixed amount per thread (StepUndo), whatever the size of
      // the scene; a thread that has filled it waits for the test.
      const auto snt = static_cast<std::size_t>(nt);
      undo_.ht.resize(snt * StepUndo::kPairs);
      if constexpr (Rolling) undo_.hr.resize(snt * StepUndo::kPairs);
      undo_.vx.resize(snt * StepUndo::kDisks);
      undo_.vy.resize(snt * StepUndo::kDisks);
      undo_.w.resize(snt * StepUndo::kDisks);
      const bool wall_roll = !wc_.hist_r.empty();
      auto zero_forces = [this](std::size_t i0, std::size_t i1) {  // of disks [i0, i1)
        std::fill(p_.fx.data() + i0, p_.fx.data() + i1, 0.0);
        std::fill(p_.fy.data() + i0, p_.fy.data() + i1, 0.0);
        std::fill(p_.moment.data() + i0, p_.moment.data() + i1, 0.0);
      };
      undo_.wht.resize(snt * StepUndo::kWalls);
      undo_.wtouch.resize(snt * StepUndo::kWalls);
      if (wall_roll) undo_.whr.resize(snt * StepUndo::kWalls);
      team_drifted_.reset(nt);
      team_handed_.reset(nt);
      team_work_.resize(static_cast<std::size_t>(nt));
      const double disp0 = max_disp_, shift = wall_shift_, half_skin = 0.5 * skin_;
      std::uint64_t complete = 0;  // steps done
      bool go = true;              // false: the last step's positions need a new list
      double disp_end = disp0;     // max_disp_ after the last drift
      double drift_t0 = 0.0;       // thread 0's drifts [s]
      int team_size = nt;
      bool undone = false;  // some thread undid a step
#pragma omp parallel num_threads(nt) reduction(|| : undone)
      {
        const int t = omp_get_thread_num(), nth = omp_get_num_threads();
        const TeamShare sh = team_share(t, nth);
        const std::int64_t r_first = t > 0 ? sh.c0 + 1 : sh.c0;  // first range its chunk loop finishes
        double* keep = handoff_buf_.data() + static_cast<std::size_t>(t) * 4 * keep_stride;
        const double t_start = omp_get_wtime();
        double idle = 0.0;  // waiting for other threads [s]
        auto wait = [&](const TeamStamps& st, int u, std::uint64_t v) {
          if (st.reached(u, v)) return;
          const double w0 = omp_get_wtime();
          st.wait(u, v);
          idle += omp_get_wtime() - w0;
        };
        double disp = disp0;         // max_disp_ after the drifts tested so far
        std::uint64_t decided = 0;   // steps whose test this thread has taken
        bool stop = false;           // the last test taken asks for a rebuild
        // Takes the test of step k (k == decided) if every thread has drifted to it, or
        // waits until they have if blocking. Without waiting, the speeds posted so far
        // (this thread's at least) are a lower bound: if they fail the test, all fail it.
        // (Then disp is short of the lock step's max_disp_, which the rebuild resets.)
        auto decide = [&](std::uint64_t k, bool blocking) {
          bool all = true;
          double v2all = 0.0;
          for (int u = 0; u < nth; ++u) {
            if (!team_drifted_.reached(u, k + 1)) {
              if (!blocking) {
                all = false;
                continue;
              }
              wait(team_drifted_, u, k + 1);
            }
            v2all = std::max(v2all, team_drifted_.value(u, k + 1));
          }
          const double d = disp + std::sqrt(v2all) * dt;  // as between()
          const bool rebuild = d + shift > half_skin;     // rebuild_due(): needs_rebuild_ is false here
          if (!all && !rebuild) return false;
          disp = d;
          stop = rebuild;
          decided = k + 1;
          return true;
        };
        // Eqs. 1-2 for this thread's disks, to the positions of step k; then post count
        // k + 1, which overwrites that of drift k - TeamStamps::kValues: every thread read
        // it for that drift's test, before its next drift (count k - 2).
        auto drift_part = [&](std::size_t i0, std::size_t i1) {
          return kick_drift_block<false>(static_cast<std::int64_t>(i0), static_cast<std::int64_t>(i1));
        };
        auto post_drift = [&](std::uint64_t k, double v2) {
          if (k + 1 >= TeamStamps::kValues)
            for (int u = 0; u < nth; ++u) wait(team_drifted_, u, k + 2 - TeamStamps::kValues);
          team_drifted_.post(t, k + 1, v2);
        };
        auto drift_to = [&](std::uint64_t k) {
          const double w0 = omp_get_wtime();
          post_drift(k, drift_part(sh.i0, sh.i1));
          if (t == 0) drift_t0 += omp_get_wtime() - w0;
        };
        // The copies, and their undoing: the history of chunks [c0, saved_c) and the disks
        // of ranges [r_first, saved_r), copied in the step being run, each a prefix of the
        // thread's pairs, disks and wall candidates, stored from the thread's offset on.
        std::int64_t saved_c = sh.c0, saved_r = r_first;
        auto pair_end = [&](std::int64_t c) {  // first pair of chunk c
          return std::min(np, static_cast<std::size_t>(c * cb) * kBlock);
        };
        const std::size_t q_first = pair_end(sh.c0);
        const std::size_t i_first = range_start(r_first), w_first = wc_.start[i_first];
        const std::size_t uq = static_cast<std::size_t>(t) * StepUndo::kPairs;
        const std::size_t ui = static_cast<std::size_t>(t) * StepUndo::kDisks;
        const std::size_t uw = static_cast<std::size_t>(t) * StepUndo::kWalls;
        // Whether the copies of chunk c, and of range c unless first, fit.
        auto fits = [&](std::int64_t c, bool first) {
          const std::size_t i_end = range_start(first ? r_first : c + 1);
          return pair_end(c + 1) - q_first <= StepUndo::kPairs && i_end - i_first <= StepUndo::kDisks &&
                 wc_.start[i_end] - w_first <= StepUndo::kWalls;
        };
        auto save_chunk = [&](std::int64_t c) {
          const std::size_t q0 = pair_end(c), q1 = pair_end(c + 1), o = uq + (q0 - q_first);
          std::copy(ht_ + q0, ht_ + q1, undo_.ht.data() + o);
          if constexpr (Rolling) std::copy(hr_ + q0, hr_ + q1, undo_.hr.data() + o);
          saved_c = c + 1;
        };
        auto save_range = [&](std::int64_t c) {
          const std::size_t i0 = range_start(c), i1 = range_start(c + 1), o = ui + (i0 - i_first);
          std::copy(p_.vx.data() + i0, p_.vx.data() + i1, undo_.vx.data() + o);
          std::copy(p_.vy.data() + i0, p_.vy.data() + i1, undo_.vy.data() + o);
          std::copy(p_.omega.data() + i0, p_.omega.data() + i1, undo_.w.data() + o);
          const std::size_t w0 = wc_.start[i0], w1 = wc_.start[i1], ow = uw + (w0 - w_first);
          std::copy(wc_.hist_t.data() + w0, wc_.hist_t.data() + w1, undo_.wht.data() + ow);
          std::copy(wc_.touching.data() + w0, wc_.touching.data() + w1, undo_.wtouch.data() + ow);
          if (wall_roll) std::copy(wc_.hist_r.data() + w0, wc_.hist_r.data() + w1, undo_.whr.data() + ow);
          saved_r = c + 1;
        };
        auto undo = [&] {
          const std::size_t nq = pair_end(saved_c) - q_first;
          std::copy(undo_.ht.data() + uq, undo_.ht.data() + uq + nq, ht_ + q_first);
          if constexpr (Rolling) std::copy(undo_.hr.data() + uq, undo_.hr.data() + uq + nq, hr_ + q_first);
          const std::size_t i_end = range_start(saved_r), ni = i_end - i_first;
          std::copy(undo_.vx.data() + ui, undo_.vx.data() + ui + ni, p_.vx.data() + i_first);
          std::copy(undo_.vy.data() + ui, undo_.vy.data() + ui + ni, p_.vy.data() + i_first);
          std::copy(undo_.w.data() + ui, undo_.w.data() + ui + ni, p_.omega.data() + i_first);
          const std::size_t nw = wc_.start[i_end] - w_first;
          std::copy(undo_.wht.data() + uw, undo_.wht.data() + uw + nw, wc_.hist_t.data() + w_first);
          std::copy(undo_.wtouch.data() + uw, undo_.wtouch.data() + uw + nw, wc_.touching.data() + w_first);
          if (wall_roll) std::copy(undo_.whr.data() + uw, undo_.whr.data() + uw + nw, wc_.hist_r.data() + w_first);
        };
        drift_to(0);
        std::uint64_t k = 0;
        bool quit = false;
        for (;;) {  // step k, at the positions of drift k
          if (t == 0) mark_step();  // (a step left for a rebuild is run after the region)
          const std::int64_t slots = static_cast<std::int64_t>(k % kSlices) * nchunk;  // range_sums_ slice
          double* const eblk = blk_slice(k);
          if constexpr (E) {
            if (t == 0) {
              // Steps finished by every thread, in order; step k - kSlices at least.
              for (; summed < k; ++summed) {
                bool all = true;
                for (int u = 1; u < nth && all; ++u) all = team_drifted_.reached(u, summed + 2);
                if (!all && summed + kSlices > k) break;
                for (int u = 1; u < nth; ++u) wait(team_drifted_, u, summed + 2);
                add_step(summed);
              }
              team_summed_.post(0, summed);
            } else if (k >= kSlices) {
              wait(team_summed_, 0, k - kSlices + 1);
            }
          }
          saved_c = sh.c0;
          saved_r = r_first;
          bool known = decide(k, false);
          quit = known && stop;
          for (std::int64_t c = sh.c0; c < sh.c1 && !quit; ++c) {
            const bool first = t > 0 && c == sh.c0;
            // Range c1 (thread t + 1's), drifted, and its forces zeroed, by thread t + 1.
            if (t + 1 < nth && c + 1 == sh.c1) {
              wait(team_drifted_, t + 1, k + 1);
              prefetch_boundary_before(sh.c1);
            }
            if (!known) known = decide(k, !fits(c, first));  // out of room: wait for it
            if (known && stop) {
              quit = true;
              break;
            }
            if (!known) save_chunk(c);
            if (first) {
              chunk(c, range_start(c + 1), keep, eblk);
              continue;
            }
            chunk(c, 0, nullptr, eblk);
            if (!known) save_range(c);
            particle_range<L, Rolling, E, Integrate>(range_start(c), range_start(c + 1), slots + c);
          }
          if (!quit && !known) {
            decide(k, true);
            quit = stop;
          }
          if (!quit && t + 1 < nth) team_handed_.post(t, k + 1);  // its forces on range c1 added
          if (quit) {
            if (saved_c > sh.c0) {
              undo();
              undone = true;
            }
            // The forces added in the step undone: zero, as after a drift. Each thread its
            // own disks, so that they stay in its core's cache for the next step (zeroed on
            // thread 0 after the region, thread 1's half went to that core); range c0 of a
            // thread t > 0 after the region, as thread t - 1 may still be adding to it.
            zero_forces(t > 0 ? std::min(range_start(sh.c0 + 1), sh.i1) : sh.i0, sh.i1);
            break;
          }
          double v2_rest = 0.0;  // t > 0: the largest speed of the ranges past c0
          if (t > 0) {
            // Ranges c0 + 1 on are finished, and no other thread reads them: drifted while
            // thread t - 1 runs its last chunk, so that after its signal only range c0 is
            // left before this thread posts its drift, which the others' tests wait for.
            // (Drifting all after the signal, at 5k disks on 2 threads thread 0 waited for
            // that post in 770-910 of 5000 steps: docs/kernel.md, Threads, "Early drift".)
            if (k + 1 < steps) v2_rest = drift_part(range_start(sh.c0 + 1), sh.i1);
            wait(team_handed_, t - 1, k + 1);
            prefetch_boundary_after(sh.c0);
            handoff(sh.c0, range_start(sh.c0 + 1), keep);
            particle_range<L, Rolling, E, Integrate>(range_start(sh.c0), range_start(sh.c0 + 1),
                                                     slots + sh.c0);
          }
          if (++k == steps) break;
          if (t > 0) post_drift(k, std::max(v2_rest, drift_part(sh.i0, range_start(sh.c0 + 1))));
          else drift_to(k);
        }
        team_work_[t].seconds = omp_get_wtime() - t_start - idle;  // for learn_team_speeds()
        team_work_[t].chunks = (sh.c1 - sh.c0) * static_cast<std::int64_t>(k);
        if (t == 0) {
          complete = k;
          go = !quit;
          disp_end = disp;
          team_size = nth;
        }
      }
      stats_.team_steps_undone += undone ? 1 : 0;
      if (!go) {  // the rest of the forces of the step undone (above): ranges c0 of threads 1 on
        for (int u = 1; u < team_size; ++u) {
          const TeamShare sh = team_share(u, team_size);
          zero_forces(sh.i0, std::min(range_start(sh.c0 + 1), sh.i1));
        }
      }
      max_disp_ = disp_end;
      if (run != nullptr) {
        run->steps = complete;
        run->drift_seconds = s_.time_phases ? drift_t0 : 0.0;
      }
      learn_team_speeds(team_size);
      if constexpr (E) {
        for (; summed < complete; ++summed) add_step(summed);
      } else if (complete > 0) {
        add_step(complete - 1);  // the wall forces of the last step
      }
      forces_zeroed_ = !go;
      return go;
    }
  }
  if (team) {
    // One region, no barrier: thread t runs its chunks [c0, c1) (team_share()) in order and
    // finishes each range as it completes. Only the ranges at the share boundaries have
    // pairs in two threads' chunks: range c0 of thread t gets forces from chunk c0 - 1 of
    // thread t - 1 and from chunk c0. So thread t runs chunk c0 first, adds its forces on
    // range c0 + 1 on and keeps the rest; thread t - 1 adds the forces of its last chunk
    // c0 - 1 on range c0 directly and signals; thread t, after its last chunk, waits for that
    // signal, adds its kept forces on range c0 (after those of chunk c0 - 1, as in pair
    // order) and finishes the range. Each disk gets its pair forces in pair order on any
    // number of threads, so the thread count does not change a bit. Thread t finishes and
    // drifts the disks of its chunks' ranges [c0, c1), which stay in its core's cache from
    // step to step; what crosses to another core per boundary is range c0's state, which
    // chunk c0 - 1 reads, and its forces (an earlier design kept the per-pair forces of chunk
    // c0 for thread t - 1: three times the lines, bench/RESULTS.md, run 31). No stealing: a
    // chunk runs after the one before it (they share a range); a thread preempted by the
    // host holds up the step.
    // The shares follow the threads' measured speeds (plan_team_shares()), so a core the
    // host slows down gets fewer chunks; that changes no bit either.
    //
    // Drift: up to `steps` steps in the region. Each thread drifts the disks it has just
    // finished: no other thread reads them any more in that step (thread t - 1 read range
    // c0 of thread t in its last chunk, before the signal that thread t waited for). Then
    // one barrier per step (step_sync_), whose last thread runs between(): the step's sums
    // (particle_pass_end()) and the test of step_impl() on the largest speed of all, which
    // ends the region when the list must be rebuilt first; and the shares for the next
    // step, which may differ from those of the drift just done (the barrier is in between).
    plan_team_shares(nt);
    if (!store) handoff_buf_.resize(static_cast<std::size_t>(nt) * 4 * keep_stride);
    handoff_signals_.reset(nt);
    team_work_.resize(static_cast<std::size_t>(nt));
    int team_size = nt;
    bool go = true;              // Drift: whether the step after the barrier runs
    std::uint64_t complete = 0;  // Drift: steps whose sums between() has done
    double drift_t0 = 0.0;       // Drift: thread 0's drifts with their barrier [s]
    [[maybe_unused]] auto between = [&](std::uint64_t k, int nth) {
      if (k > 0) {  // step k is complete on every thread
        learn_team_speeds(nth);
        particle_pass_end<E>(nchunk);
        complete = k;
      }
      move_walls();  // with step k + 1's drift, just done
      double v2all = 0.0;
      for (int u = 0; u < nth; ++u) v2all = std::max(v2all, team_work_[u].v2);
      max_disp_ += std::sqrt(v2all) * dt;
      go = !rebuild_due();
      if (go) {
        plan_team_shares(nth);
        handoff_signals_.reset(nth);
      }
    };
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num(), nth = omp_get_num_threads();
      TeamShare sh = team_share(t, nth);
      double t0 = omp_get_wtime();  // start of this thread's work in the step
      double idle = 0.0;            // waiting for other threads [s]
      [[maybe_unused]] double td = t0;  // start of its drift
      auto note_work = [&](double now) {  // for learn_team_speeds()
        team_work_[t].seconds = now - t0 - idle;
        team_work_[t].chunks = sh.c1 - sh.c0;
      };
      auto keep_of = [&](int s) {
        return store ? nullptr : handoff_buf_.data() + static_cast<std::size_t>(s) * 4 * keep_stride;
      };
      // Eqs. 1-2 for this thread's disks.
      auto drift_mine = [&] {
        team_work_[t].v2 = kick_drift_block<false>(static_cast<std::int64_t>(sh.i0),
                                                   static_cast<std::int64_t>(sh.i1));
      };
      if constexpr (Drift) drift_mine();
      for (std::uint64_t k = 0;;) {
        if constexpr (Drift) {
          note_work(omp_get_wtime());
          step_sync_.arrive_and_wait(nth, [&] { between(k, nth); });
          if (t == 0) mark_step();  // (a step left for a rebuild is run after the region)
          const double w1 = omp_get_wtime();
          if (t == 0) drift_t0 += w1 - td;
          if (!go) break;
          sh = team_share(t, nth);
          t0 = w1;
          idle = 0.0;
        }
        for (std::int64_t c = sh.c0; c < sh.c1; ++c) {
          if (t > 0 && c == sh.c0) {
            chunk(c, range_start(c + 1), keep_of(t));
          } else {
            if (t + 1 < nth && c + 1 == sh.c1) prefetch_boundary_before(sh.c1);
            chunk(c, 0, nullptr);
            finish(c);
          }
        }
        if (t + 1 < nth) handoff_signals_.post(t);  // its forces on range c1 are added
        if (t > 0) {
          const double w0 = omp_get_wtime();
          handoff_signals_.wait(t - 1);
          idle += omp_get_wtime() - w0;
          prefetch_boundary_after(sh.c0);
          handoff(sh.c0, range_start(sh.c0 + 1), keep_of(t));
          finish(sh.c0);
        }
        ++k;
        if (!Drift || k == steps) break;
        td = omp_get_wtime();
        drift_mine();
      }
      if (!Drift || go) note_work(omp_get_wtime());
      if (t == 0) team_size = nth;
    }
    if constexpr (Drift) {
      if (run != nullptr) {
        run->steps = go ? steps : complete;
        run->drift_seconds = s_.time_phases ? drift_t0 : 0.0;
      }
      if (!go) {
        forces_zeroed_ = true;
        return false;
      }
    }
    learn_team_speeds(team_size);
  } else {
    for (std::int64_t c = 0; c < nchunk; ++c) {
      chunk(c, 0, nullptr);
      if (fuse) finish(c);
    }
  }
  if (fuse) particle_pass_end<E>(nchunk);
  else particle_pass<L, Rolling, E, Integrate>();
  return true;
}

std::int64_t Simulation::chunk_count() const {
  const std::int64_t nb = static_cast<std::int64_t>(block_count(pairs_.size()));
  const std::int64_t cb = std::max<std::int64_t>(chunk_blocks_, 1);
  return (nb + cb - 1) / cb;
}

std::size_t Simulation::range_start(std::int64_t c) const {
  if (c <= 0) return 0;
  if (c >= chunk_count()) return p_.size();
  return pairs_.i[static_cast<std::size_t>(c * std::max<std::int64_t>(chunk_blocks_, 1)) * kBlock];
}

bool Simulation::team_pair_pass() const {
  return chunk_blocks_ > 0 && static_cast<std::int64_t>(pairs_.size()) >= s_.parallel_min;
}

bool Simulation::fused_particle_pass() const { return chunk_blocks_ > 0 && chunk_count() >= 3; }

bool Simulation::team_chunks(int nt) const {
  return team_pair_pass() && nt > 1 && chunk_count() >= 2 * nt;
}

// Thread t runs the chunks [c0, c1), as plan_team_shares() set them for this list (an equal
// number each otherwise). Range c is finished by the thread that runs chunk c (pair_pass()).
// So thread t's particles are the ranges [c0, c1).
Simulation::TeamShare Simulation::team_share(int t, int nt) const {
  const std::int64_t nc = chunk_count();
  const bool planned = team_first_.size() == static_cast<std::size_t>(nt) + 1 && team_first_nc_ == nc;
  TeamShare s;
  s.c0 = planned ? team_first_[t] : nc * t / nt;
  s.c1 = planned ? team_first_[t + 1] : nc * (t + 1) / nt;
  s.i0 = range_start(s.c0);
  s.i1 = range_start(s.c1);
  return s;
}

// The lines of range c (the first of a team share) that the thread before reads and adds to
// in its last chunk, once the range's owner has drifted it: its state to read, its forces to
// add to (prefetch_lines()).
void Simulation::prefetch_boundary_before(std::int64_t c) const {
  const std::size_t i0 = range_start(c), i1 = range_start(c + 1);
  prefetch_lines<false>({p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(), p_.omega.data()}, i0, i1);
  prefetch_lines<true>({p_.fx.data(), p_.fy.data(), p_.moment.data()}, i0, i1);
}

// The same range's lines for its owner, after the thread before has signalled: the forces it
// adds to, and the state that the second half kick and the next drift write.
void Simulation::prefetch_boundary_after(std::int64_t c) const {
  const std::size_t i0 = range_start(c), i1 = range_start(c + 1);
  prefetch_lines<true>({p_.fx.data(), p_.fy.data(), p_.moment.data(), p_.vx.data(), p_.vy.data(),
                        p_.omega.data(), p_.x.data(), p_.y.data()},
                       i0, i1);
}

// The first chunk of each thread's share, for a team of nt: in proportion to the threads'
// speeds (learn_team_speeds()), equal until they are known; at least one chunk each. A
// boundary moves only when the speeds put it more than 0.8 of a chunk away: each move sends
// a range of disks to the other core's cache, and at 5k disks the smoothed speeds put the
// boundary in another chunk in ~1 step of 5 otherwise.
void Simulation::plan_team_shares(int nt) {
  const std::int64_t nc = chunk_count();
  const bool fresh = team_first_.size() != static_cast<std::size_t>(nt) + 1 || team_first_nc_ != nc;
  if (fresh) team_first_.assign(static_cast<std::size_t>(nt) + 1, 0);
  team_first_nc_ = nc;
  const bool known = static_cast<int>(team_cost_.size()) == nt &&
                     std::all_of(team_cost_.begin(), team_cost_.end(), [](double c) { return c > 0.0; });
  double all = 0.0;
  if (known)
    for (double c : team_cost_) all += 1.0 / c;
  double before = 0.0;
  for (int u = 1; u < nt; ++u) {
    if (known) before += 1.0 / team_cost_[u - 1];
    const double x = static_cast<double>(nc) * (known ? before / all : static_cast<double>(u) / nt);
    std::int64_t& b = team_first_[u];
    if (fresh || std::abs(x - static_cast<double>(b)) > 0.8) b = std::llround(x);
    b = std::clamp<std::int64_t>(b, team_first_[u - 1] + 1, nc - (nt - u));
  }
  team_first_[nt] = nc;
}

// Each thread's time per chunk in the team pair pass just run, smoothed over steps; one
// step's figure is taken within a factor of 2 of the estimate, so that one preemption does
// not move the shares far.
void Simulation::learn_team_speeds(int nt) {
  if (static_cast<int>(team_cost_.size()) != nt) team_cost_.assign(static_cast<std::size_t>(nt), 0.0);
  for (int t = 0; t < nt; ++t) {
    const TeamWork& w = team_work_[t];
    if (w.chunks <= 0 || !(w.seconds > 0.0)) continue;
    const double per = w.seconds / static_cast<double>(w.chunks);
    double& c = team_cost_[t];
    c = c > 0.0 ? c + 0.25 * (std::clamp(per, 0.5 * c, 2.0 * c) - c) : per;
  }
}

// Contacts of disk i with its wall candidates (the segment interiors and end points of
// walls.hpp); adds the forces on it to t, the reactions to wfx/wfy per polyline. Out of the
// particle loop: few disks touch walls.
template <ContactLaw L, bool Rolling, bool E>
void Simulation::wall_contacts(std::size_t i, WallTally& t, double* wfx, double* wfy) {
  const std::uint32_t w0 = wc_.start[i], w1 = wc_.start[i + 1];
  const std::size_t nm = mat_.size();
  const bool cache = s_.sleep.enabled;
  const double dt = dt_;
  const double xi = p_.x[i], yi = p_.y[i], ri = p_.radius[i];
  // Contact test of candidate q; also gives the closest point.
  PointProbe probe(w_, xi, yi);
  // Inlined: as a call it cost ~13 of the ~74 instructions a probe took in a Malin run.
  auto touches = [&](std::uint32_t q, double& cx, double& cy) __attribute__((always_inline)) {
    return probe.closest_point(wc_.feature[q], cx, cy) &&
           (cx - xi) * (cx - xi) + (cy - yi) * (cy - yi) < ri * ri;
  };
  // Each candidate's contact test and closest point, found once and kept for the force loop
  // below (up to kMaxLocal candidates). A contact moving to the adjacent feature of the same
  // polyline (segment to vertex to segment) keeps its history: no force jump when rolling
  // over a kink.
  constexpr std::uint32_t kMaxLocal = 64;
  std::array<bool, kMaxLocal> now{};
  std::array<double, kMaxLocal> now_x, now_y;
  const std::uint32_t nw = w1 - w0;
  const bool kept = nw <= kMaxLocal;
  if (kept) {
    for (std::uint32_t a = 0; a < nw; ++a) now[a] = touches(w0 + a, now_x[a], now_y[a]);
    for (std::uint32_t a = 0; a < nw; ++a) {
      const std::uint32_t q = w0 + a;
      if (!now[a] || wc_.touching[q]) continue;
      for (std::uint32_t o = 0; o < nw; ++o) {
        const std::uint32_t qo = w0 + o;
        if (now[o] || !wc_.touching[qo]) continue;
        const std::int32_t fa = wc_.feature[q], fo = wc_.feature[qo];
        if (std::abs(fa - fo) == 1 && w_.polyline[fa >> 1] == w_.polyline[fo >> 1]) {
          wc_.hist_t[q] = wc_.hist_t[qo];
          if constexpr (Rolling) wc_.hist_r[q] = wc_.hist_r[qo];
          break;
        }
      }
    }
  }
  for (std::uint32_t a = 0; a < nw; ++a) {
    const std::uint32_t q = w0 + a;
    double cx = 0.0, cy = 0.0;
    bool in_touch;
    if (kept) {
      in_touch = now[a];
      cx = now_x[a];
      cy = now_y[a];
    } else {
      in_touch = touches(q, cx, cy);
    }
    wc_.touching[q] = in_touch;
    if (!in_touch) {
      wc_.hist_t[q] = 0.0;
      if constexpr (Rolling) wc_.hist_r[q] = 0.0;
      continue;
    }
    const double dx = cx - xi, dy = cy - yi;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d <= 0.0) continue;  // centre on the wall line: no direction defined
    const double nx = dx / d, ny = dy / d;
    const int poly = w_.polyline[wc_.feature[q] >> 1];
    const double uwx = w_.velocity_x[poly], uwy = w_.velocity_y[poly];
    ContactKinematics k;
    k.overlap = ri - d;
    const double ai = lever_arm<L>(ri, k.overlap);
    const double dvx = uwx - p_.vx[i], dvy = uwy - p_.vy[i];
    k.vn = dvx * nx + dvy * ny;
    k.vt = -dvx * ny + dvy * nx - p_.omega[i] * ai;
    k.wrel = p_.omega[i];
    k.meff = p_.inv_mass[i] > 0.0 ? 1.0 / p_.inv_mass[i] : 0.0;
    k.r_min = ri;
    k.r_sum = ri;
    k.r_roll = ri;
    const PairParams& pp = mat_.pairs()[p_.material[i] * nm + w_.material[poly]];
    ContactForce c = law_force<L, E>(pp, k, wc_.hist_t[q], dt);
    if constexpr (Rolling) {
      if (pp.rr_fric > 0.0) {
        const double kr = law_kr<L>(pp, k);
        t.e_roll += rolling::update<E>(kr, pp.rr_fric, k.r_roll, rolling_fn<L>(pp, k, c),
                                       k.wrel, dt, wc_.hist_r[q]);
        c.m_roll = wc_.hist_r[q];
      }
    }
    const double fxi = -c.fn * nx - c.fs * ny;
    const double fyi = -c.fn * ny + c.fs * nx;
    t.fx += fxi;
    t.fy += fyi;
    t.mz += ai * c.fs + c.m_roll;
    wfx[poly] -= fxi;
    wfy[poly] -= fyi;
    if (cache) {
      if (t.my_poly == -1 || t.my_poly == poly) {
        t.my_poly = poly;
        t.my_wfx -= fxi;
        t.my_wfy -= fyi;
      } else {
        t.my_poly = -2;
      }
    }
    if constexpr (E) {
      t.e_dash += c.e_dashpot;
      t.e_fric += c.e_friction;
      t.e_wall += (fxi * uwx + fyi * uwy) * dt;
    }
  }
}

template <ContactLaw L, bool Rolling, bool E, bool Integrate>
void Simulation::particle_pass() {
  particle_pass_begin();
  const std::size_t n = p_.size();
  const std::int64_t nb = static_cast<std::int64_t>(block_count(n));
  range_sums_.resize(static_cast<std::size_t>(nb) * range_stride());  // each range writes its own
  for_each_index(nb, static_cast<std::int64_t>(n) >= s_.parallel_min, [&](std::int64_t b) {
    particle_range<L, Rolling, E, Integrate>(static_cast<std::size_t>(b) * kBlock,
                                             std::min(n, static_cast<std::size_t>(b + 1) * kBlock), b);
  });
  particle_pass_end<E>(nb);
}

void Simulation::particle_pass_begin() {
  if (s_.sleep.enabled) {
    const std::size_t n = p_.size();
    sleep_wfx_.resize(n);
    sleep_wfy_.resize(n);
    sleep_wpoly_.resize(n);
  }
}

// Disks [i0, i1) after their pair forces are summed: bonds, walls, external and pore-water
// forces, local damping, then the second half kick (eq. 3). Energies and wall reactions go
// to range r of range_sums_, summed in range order by particle_pass_end().
template <ContactLaw L, bool Rolling, bool E, bool Integrate>
void Simulation::particle_range(std::size_t i0, std::size_t i1, std::int64_t r) {
  const double dt = dt_, h = 0.5 * dt_;
  const double gx = s_.gravity_x, gy = s_.gravity_y;
  const double alpha = s_.local_damping;
  const bool has_ext = !p_.fx_ext.empty();
  const bool has_pore = pore_;
  const double* __restrict fxp = pore_fx_.data();
  const double* __restrict fyp = pore_fy_.data();
  const int npoly = w_.polyline_count();
  // Raw pointers: the loop stores to the particle arrays, and through member vectors the
  // compiler would have to reload every data pointer after each store.
  double* __restrict pvx = p_.vx.data();
  double* __restrict pvy = p_.vy.data();
  double* __restrict pw = p_.omega.data();
  double* __restrict pfx = p_.fx.data();
  double* __restrict pfy = p_.fy.data();
  double* __restrict pmz = p_.moment.data();
  const double* __restrict pmass = p_.mass.data();
  const double* __restrict pim = p_.inv_mass.data();
  const double* __restrict pii = p_.inv_inertia.data();
  const double* __restrict fxe = p_.fx_ext.data();
  const double* __restrict fye = p_.fy_ext.data();
  const std::uint32_t* __restrict wstart = wc_.start.data();
  // A fixed disk (the rough base; one frozen where it left the domain) against walls that
  // stand still: neither moves, so their contact could only put a constant load on the
  // wall; it is not evaluated. Those contacts took most of the wall-contact time of a Malin
  // run (docs/kernel.md, Walls). A moving wall still meets fixed disks.
  const bool fixed_feel_walls = walls_move();
  const bool has_bonds = !bonds_.start.empty();
  // Sleeping: a quiet disk (asleep, with still partners only, see sleep_flags()) keeps its
  // force and moment, and its wall reaction is taken from the cache written when it was
  // last evaluated (sleep_wfx_, one polyline at most).
  const std::uint8_t* __restrict quiet = skip_valid_ ? quiet_.data() : nullptr;
  const std::uint8_t* __restrict sl = sleeping_ > 0 ? asleep_.data() : nullptr;
  const bool cache = s_.sleep.enabled;
  [[maybe_unused]] double e_dash = 0.0, e_fric = 0.0, e_roll = 0.0, e_damp = 0.0, e_wall = 0.0,
                         e_ext = 0.0;
  // The range's slot: written whole here (its energies with E; particle_pass_end() reads
  // them only then), so nobody zeroes it before. The wall reactions sum in a local array,
  // stored at the end (same order, same bits): summed in place in a slot last written by
  // another core, they cost ~10 us a step on 2 threads at 5k disks (bench/RESULTS.md), each
  // range's first load waiting for the line.
  double* sums = range_sums_.data() + static_cast<std::size_t>(r) * range_stride();
  constexpr int kLocalPolys = 16;
  std::array<double, 2 * kLocalPolys> wloc{};
  const bool local = npoly <= kLocalPolys;
  double* wfx = local ? wloc.data() : sums + kRangeEnergies;
  double* wfy = wfx + npoly;
  if (!local) std::fill(wfx, wfx + 2 * npoly, 0.0);
  for (std::size_t i = i0; i < i1; ++i) {
    if (quiet != nullptr && quiet[i]) {
      if (sleep_wpoly_[i] >= 0) {
        wfx[sleep_wpoly_[i]] += sleep_wfx_[i];
        wfy[sleep_wpoly_[i]] += sleep_wfy_[i];
      }
      continue;
    }
    double fx = pfx[i], fy = pfy[i], mz = pmz[i];  // the pair forces (pair_pass())
    double my_wfx = 0.0, my_wfy = 0.0;  // wall reaction of this disk (cache)
    std::int32_t my_poly = -1;          // its polyline; -2 = more than one
    // Parallel bonds.
    if (has_bonds)
      for (std::uint32_t c = bonds_.start[i]; c < bonds_.start[i + 1]; ++c) {
        const std::uint32_t k = bonds_.index[c];
        if (bonds_.i[k] == i) {
          fx += bonds_.out_fx[k];
          fy += bonds_.out_fy[k];
          mz += bonds_.out_mi[k];
        } else {
          fx -= bonds_.out_fx[k];
          fy -= bonds_.out_fy[k];
          mz += bonds_.out_mj[k];
        }
      }
    // Walls.
    if (wstart[i] != wstart[i + 1] && (pim[i] > 0.0 || fixed_feel_walls)) {
      WallTally t{fx, fy, mz};
      wall_contacts<L, Rolling, E>(i, t, wfx, wfy);
      fx = t.fx;
      fy = t.fy;
      mz = t.mz;
      my_wfx = t.my_wfx;
      my_wfy = t.my_wfy;
      my_poly = t.my_poly;
      if constexpr (E) {
        e_dash += t.e_dash;
        e_fric += t.e_fric;
        e_roll += t.e_roll;
        e_wall += t.e_wall;
      }
    }
    if (has_ext) {
      fx += fxe[i];
      fy += fye[i];
      if constexpr (E) e_ext += (fxe[i] * pvx[i] + fye[i] * pvy[i]) * dt;
    }
    if (has_pore) {  // pore_pass() booked their work
      fx += fxp[i];
      fy += fyp[i];
    }
    const double im = pim[i];
    const bool mobile = im > 0.0;
    // PFC local damping: F_d = -alpha |F| sign(v), per component, F unbalanced (gravity in).
    if (alpha > 0.0 && mobile) {
      const double ux = fx + pmass[i] * gx, uy = fy + pmass[i] * gy;
      const double dfx = -alpha * std::abs(ux) * ((pvx[i] > 0.0) - (pvx[i] < 0.0));
      const double dfy = -alpha * std::abs(uy) * ((pvy[i] > 0.0) - (pvy[i] < 0.0));
      const double dmz = -alpha * std::abs(mz) * ((pw[i] > 0.0) - (pw[i] < 0.0));
      fx += dfx;
      fy += dfy;
      mz += dmz;
      if constexpr (E) e_damp -= (dfx * pvx[i] + dfy * pvy[i] + dmz * pw[i]) * dt;
    }
    pfx[i] = fx;
    pfy[i] = fy;
    pmz[i] = mz;
    if (cache) {
      sleep_wfx_[i] = my_wfx;
      sleep_wfy_[i] = my_wfy;
      sleep_wpoly_[i] = my_poly;
    }
    if constexpr (Integrate) {
      if (mobile && !(sl != nullptr && sl[i])) {
        pvx[i] += h * (fx * im + gx);
        pvy[i] += h * (fy * im + gy);
        pw[i] += h * mz * pii[i];
      }
    }
  }
  if (local) std::copy(wloc.begin(), wloc.begin() + 2 * npoly, sums + kRangeEnergies);
  if constexpr (E) {
    sums[0] = e_dash;
    sums[1] = e_fric;
    sums[2] = e_roll;
    sums[3] = e_damp;
    sums[4] = e_wall;
    sums[5] = e_ext;
  }
}

// Sums the nr ranges of the particle pass in order: wall forces and dissipated energies.
template <bool E>
void Simulation::particle_pass_end(std::int64_t nr, std::int64_t r0, const double* eblk, std::size_t nbs) {
  const int npoly = w_.polyline_count();
  const std::size_t stride = range_stride();
  auto total = [&](std::size_t k) {
    double t = 0.0;
    for (std::int64_t r = r0; r < r0 + nr; ++r) t += range_sums_[static_cast<std::size_t>(r) * stride + k];
    return t;
  };
  for (int k = 0; k < npoly; ++k) {
    wall_fx_[k] = total(kRangeEnergies + k);
    wall_fy_[k] = total(kRangeEnergies + npoly + k);
  }
  if constexpr (E) {
    // The pair pass's sums per pair block, then the particle pass's per range.
    // (From a slice of the skewed steps, eblk: nbs blocks of each; the same sums, the
    // members' zeros past the list's blocks adding nothing.)
    auto slice = [&](std::size_t k) { return sum_in_order(eblk + k * nbs, nbs); };
    dissipated_.dissipated_dashpot += (eblk ? slice(0) : sum_blocks(blk_dashpot_)) + total(0);
    dissipated_.dissipated_friction += (eblk ? slice(1) : sum_blocks(blk_friction_)) + total(1);
    dissipated_.dissipated_rolling += (eblk ? slice(2) : sum_blocks(blk_rolling_)) + total(2);
    dissipated_.dissipated_local_damping += total(3);
    dissipated_.work_walls += total(4);
    dissipated_.work_external += total(5);
  }
}

// ---------------------------------------------------------------------------------------
// Parallel bonds

namespace {
// The bond law's parameters of a pair of disks of radii ri, rj [m] (PFC 'linear pbond').
[[gnu::always_inline]] inline bond::Params pbond_params(const PairParams& pp, double ri, double rj) {
  const double kn = pp.pb_emod / (ri + rj);  // PFC: kn_bar = E_bar / L
  return {kn, kn * pp.pb_inv_kratio, pp.pb_ten, pp.pb_coh, pp.pb_tan_fa};
}
}  // namespace

bond::Params Simulation::bond_params(std::uint32_t i, std::uint32_t j) const {
  return pbond_params(mat_.pair(p_.material[i], p_.material[j]), p_.radius[i], p_.radius[j]);
}

std::size_t Simulation::install_bonds(double gap_m) {
  if (!(gap_m >= 0.0) || !std::isfinite(gap_m))
    throw InputError("bond gap = " + num(gap_m) + " m is invalid; need >= 0");
  if (gap_m > skin_)
    throw InputError("bond gap = " + num(gap_m) + " m exceeds the Verlet skin " + num(skin_) +
                     " m: pairs that far apart are not listed; set Settings::skin >= the gap");
  if (needs_rebuild_) rebuild();
  std::size_t added = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      const std::uint32_t j = pairs_.j[q];
      if (mat_.pair(p_.material[i], p_.material[j]).pb_emod <= 0.0) continue;
      const double d = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]);
      if (d - p_.radius[i] - p_.radius[j] >= gap_m) continue;
      bonds_.i.push_back(static_cast<std::uint32_t>(i));
      bonds_.j.push_back(j);
      ++added;
    }
  const std::size_t nb = bonds_.i.size();
  for (auto* v : {&bonds_.fn, &bonds_.fs, &bonds_.mb, &bonds_.out_fx, &bonds_.out_fy,
                  &bonds_.out_mi, &bonds_.out_mj})
    v->resize(nb, 0.0);
  bonds_.strength.resize(nb, 1.0);
  bonds_.failed.resize(nb, 0);
  build_bond_index();
  forces_ready_ = false;
  wake_all();
  return added;
}

void Simulation::build_bond_index() {
  const std::size_t n = p_.size(), nb = bonds_.size();
  bonds_.start.assign(n + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    ++bonds_.start[bonds_.i[k] + 1];
    ++bonds_.start[bonds_.j[k] + 1];
  }
  for (std::size_t k = 0; k < n; ++k) bonds_.start[k + 1] += bonds_.start[k];
  bonds_.index.resize(2 * nb);
  std::vector<std::uint32_t> fill(bonds_.start.begin(), bonds_.start.end() - 1);
  for (std::size_t k = 0; k < nb; ++k) {
    bonds_.index[fill[bonds_.i[k]]++] = static_cast<std::uint32_t>(k);
    bonds_.index[fill[bonds_.j[k]]++] = static_cast<std::uint32_t>(k);
  }
}

void Simulation::bond_pass() {
  // Like pair_pass: each bond writes its own force and moments; particle_pass sums them.
  // One flat loop per block of kBlock bonds, free of branches (the failure tests are
  // selections), so that the compiler vectorises it, SIMD over bonds with gathers for the
  // disks. The arithmetic per bond is that of the scalar loop it replaced.
  const std::size_t nb = bonds_.size();
  const std::int64_t nblk = static_cast<std::int64_t>(block_count(nb));
  const std::uint8_t* still = skip_valid_ && sleeping_ > 0 ? asleep_.data() : nullptr;
  for_each_index(nblk, static_cast<std::int64_t>(nb) >= s_.parallel_min, [&](std::int64_t b) {
    const std::size_t k0 = static_cast<std::size_t>(b) * kBlock;
    bond_block(k0, std::min(nb, k0 + kBlock), still);
  });
}

// Bonds [k0, k1) (paper eqs. 8-11, contact_bond.hpp): state, failure flag and outputs.
void Simulation::bond_block(std::size_t k0, std::size_t k1, const std::uint8_t* still) {
  // Local restrict pointers: through the member vectors the compiler would reload every
  // data pointer after each store, and the vectoriser would not see that nothing aliases.
  const double* __restrict x = p_.x.data(), * __restrict y = p_.y.data();
  const double* __restrict vx = p_.vx.data(), * __restrict vy = p_.vy.data();
  const double* __restrict w = p_.omega.data(), * __restrict rad = p_.radius.data();
  const std::uint16_t* __restrict mat = p_.material.data();
  const std::uint32_t* __restrict bi = bonds_.i.data(), * __restrict bj = bonds_.j.data();
  const double* __restrict strength = bonds_.strength.data();
  double* __restrict fn = bonds_.fn.data(), * __restrict fs = bonds_.fs.data(), * __restrict mb = bonds_.mb.data();
  double* __restrict ofx = bonds_.out_fx.data(), * __restrict ofy = bonds_.out_fy.data();
  double* __restrict omi = bonds_.out_mi.data(), * __restrict omj = bonds_.out_mj.data();
  const PairParams* __restrict table = mat_.pairs().data();
  const std::size_t nm = mat_.size();
  // Row of the pair table per bond, first in a scalar loop: GCC cannot vectorise gathers of
  // 16-bit material ids, and would leave the whole bond loop scalar.
  std::array<std::uint32_t, kBlock> pair;
  bool all_still = still != nullptr;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = bi[k], j = bj[k];
    pair[k - k0] = static_cast<std::uint32_t>(mat[i] * nm + mat[j]);
    all_still = all_still && still[i] == 2 && still[j] == 2;
  }
  // A bond between two still disks (v = omega = 0, sleep.cpp) would get no increment and
  // give its stored outputs again: a block of such bonds is skipped. Inside a block they are
  // computed with the rest (a selection there made GCC branch around the loop body).
  if (all_still) return;
  const double dt = dt_;
  std::array<double, kBlock> code;  // bond::Failure of each bond (a byte store kept the loop scalar)
#pragma omp simd
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = bi[k], j = bj[k];
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double d = std::sqrt(dx * dx + dy * dy);
    const double ri = rad[i], rj = rad[j];
    const double nx = dx / d, ny = dy / d;
    // Bond point in the middle of the gap (or overlap): lever arms from the two centres.
    const double ai = 0.5 * (d + ri - rj), aj = 0.5 * (d + rj - ri);
    const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
    const double vn = dvx * nx + dvy * ny;
    const double vt = -dvx * ny + dvy * nx - (w[j] * aj + w[i] * ai);
    const double wrel = w[i] - w[j];
    bond::Params bp = pbond_params(table[pair[k - k0]], ri, rj);
    bp.ten *= strength[k];
    bp.coh *= strength[k];
    const bond::Geometry g = bond::geometry(ri, rj);
    bond::State st{fn[k], fs[k], mb[k]};
    const bond::Failure f = bond::update(bp, g, st, vn, vt, wrel, dt);
    fn[k] = st.fn;
    fs[k] = st.fs;
    mb[k] = st.mb;
    code[k - k0] = static_cast<double>(f);
    // A broken bond carries nothing. Force on i: tension pulls i towards j (+n); shear along t.
    const bool live = f == bond::Failure::None;
    const double sn = live ? st.fn : 0.0, ss = live ? st.fs : 0.0, sm = live ? st.mb : 0.0;
    ofx[k] = sn * nx - ss * ny;
    ofy[k] = sn * ny + ss * nx;
    omi[k] = ai * ss + sm;
    omj[k] = aj * ss - sm;
  }
  std::uint8_t* __restrict failed = bonds_.failed.data();
  for (std::size_t k = k0; k < k1; ++k) failed[k] = static_cast<std::uint8_t>(code[k - k0]);
}

void Simulation::set_friction(MaterialTable materials) {
  if (materials.size() != mat_.size())
    throw InputError("set_friction: " + std::to_string(materials.size()) + " materials given, the scene has " +
                     std::to_string(mat_.size()));
  for (std::size_t m = 0; m < mat_.size(); ++m) {
    validate(materials[m], s_.law);
    Material a = mat_[m], b = materials[m];
    a.fric = b.fric = 0.0;
    a.rr_fric = b.rr_fric = 0.0;
    const bool same = a.density == b.density && a.emod == b.emod && a.kratio == b.kratio &&
                      a.dp_nratio == b.dp_nratio && a.dp_sratio == b.dp_sratio && a.kn == b.kn &&
                      a.kt == b.kt && a.gamma_n == b.gamma_n && a.gamma_t == b.gamma_t &&
                      a.kroll == b.kroll && a.pb_emod == b.pb_emod && a.pb_kratio == b.pb_kratio &&
                      a.pb_ten == b.pb_ten && a.pb_coh == b.pb_coh && a.pb_fa_deg == b.pb_fa_deg &&
                      a.arr_f0 == b.arr_f0 && a.arr_d0 == b.arr_d0;
    if (!same)
      throw InputError("set_friction: material " + std::to_string(m) + " ('" + materials[m].name +
                       "') differs in more than fric and rr_fric");
  }
  const double dt_crit = stable_time_step(p_, w_, materials, s_.law);
  if (dt_ > dt_crit)
    throw InputError("set_friction: the time step " + num(dt_) + " s is above the new stable limit " +
                     num(dt_crit) + " s (rolling resistance switched on); build the scene with it");
  const bool rolling = materials.any_rolling();
  if (rolling_ && !rolling) {
    // The rolling springs let go: their stored energy is dissipated (as energy() counts it).
    const Energy before = energy();
    const bool was = rolling_;
    rolling_ = false;
    const Energy after = energy();
    rolling_ = was;
    dissipated_.dissipated_rolling += before.strain - after.strain;
    std::fill(pairs_.hist_r.begin(), pairs_.hist_r.end(), 0.0);
    std::fill(wc_.hist_r.begin(), wc_.hist_r.end(), 0.0);
  } else if (!rolling_ && rolling) {
    pairs_.hist_r.assign(pairs_.hist_t.size(), 0.0);
    wc_.hist_r.assign(wc_.hist_t.size(), 0.0);
  }
  rolling_ = rolling;
  dt_crit_ = dt_crit;
  mat_ = std::move(materials);
  wake_all();
}

void Simulation::scale_bond_strength(double factor) {
  if (!(std::isfinite(factor) && factor >= 0.0))
    throw InputError("bond strength factor = " + num(factor) + " is invalid; need a finite value >= 0");
  for (double& f : bonds_.strength) f *= factor;
  wake_all();
}

void Simulation::remove_failed_bonds() {
  const std::size_t nb = bonds_.size();
  bool any = false;
  for (std::size_t k = 0; k < nb; ++k) {
    if (!bonds_.failed[k]) continue;
    any = true;
    const std::uint32_t i = bonds_.i[k], j = bonds_.j[k];
    dissipated_.released_bond_breakage += bond::strain_energy(
        bond_params(i, j), bond::geometry(p_.radius[i], p_.radius[j]), {bonds_.fn[k], bonds_.fs[k], bonds_.mb[k]});
    BondBreak b;
    b.time_s = time_;
    b.x = 0.5 * (p_.x[i] + p_.x[j]);
    b.y = 0.5 * (p_.y[i] + p_.y[j]);
    b.id_i = p_.id[i];
    b.id_j = p_.id[j];
    b.mode = bonds_.failed[k];
    breaks_.push_back(b);
    wake(i);
    wake(j);
  }
  if (any) drop_bonds(bonds_.failed);
}

void Simulation::drop_bonds(const std::vector<std::uint8_t>& drop) {
  std::size_t kept = 0;
  const std::size_t nb = bonds_.size();
  for (std::size_t k = 0; k < nb; ++k) {
    if (drop[k]) continue;
    if (kept != k) {
      bonds_.i[kept] = bonds_.i[k];
      bonds_.j[kept] = bonds_.j[k];
      bonds_.fn[kept] = bonds_.fn[k];
      bonds_.fs[kept] = bonds_.fs[k];
      bonds_.mb[kept] = bonds_.mb[k];
      bonds_.strength[kept] = bonds_.strength[k];
      // The outputs too: a bond between sleeping disks is not recomputed (core/sleep.cpp).
      bonds_.out_fx[kept] = bonds_.out_fx[k];
      bonds_.out_fy[kept] = bonds_.out_fy[k];
      bonds_.out_mi[kept] = bonds_.out_mi[k];
      bonds_.out_mj[kept] = bonds_.out_mj[k];
    }
    ++kept;
  }
  if (kept == nb) return;
  for (auto* v : {&bonds_.fn, &bonds_.fs, &bonds_.mb, &bonds_.out_fx, &bonds_.out_fy,
                  &bonds_.out_mi, &bonds_.out_mj})
    v->resize(kept);
  bonds_.i.resize(kept);
  bonds_.j.resize(kept);
  bonds_.strength.resize(kept);
  bonds_.failed.assign(kept, 0);
  build_bond_index();
}

// ---------------------------------------------------------------------------------------
// Anchored disks (anchor())

void Simulation::anchor(const std::vector<std::uint32_t>& ids) {
  // Every id must be a disk's: the ids asked for, sorted, each found by a search per disk.
  std::vector<std::uint32_t> wanted = ids;
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  std::vector<std::uint8_t> found(wanted.size(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const auto it = std::lower_bound(wanted.begin(), wanted.end(), p_.id[i]);
    if (it != wanted.end() && *it == p_.id[i]) found[static_cast<std::size_t>(it - wanted.begin())] = 1;
  }
  for (std::size_t k = 0; k < wanted.size(); ++k)
    if (!found[k]) throw InputError("anchor: no disk has id " + std::to_string(wanted[k]));
  // By id, as large as the largest anchored id needs.
  std::vector<std::uint8_t> by_id = anchored_id_;
  if (!wanted.empty() && by_id.size() <= wanted.back()) by_id.resize(static_cast<std::size_t>(wanted.back()) + 1, 0);
  for (const std::uint32_t id : wanted) by_id[id] = 1;
  if (ids.empty() && anchored_id_.empty()) return;
  std::vector<std::uint8_t> previous;
  previous.swap(anchored_id_);
  anchored_id_.swap(by_id);
  try {
    map_anchored();  // checks that each is fixed and at rest
  } catch (...) {
    anchored_id_.swap(previous);
    map_anchored();
    throw;
  }
  // Bonds between two anchored disks go; pairs of two leave the list (its other pairs keep
  // their order, so the forces on every other disk are summed as before).
  std::vector<std::uint8_t> drop(bonds_.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    drop[k] = anchored_[bonds_.i[k]] && anchored_[bonds_.j[k]];
    any = any || drop[k];
  }
  if (any) drop_bonds(drop);
  drop_anchored_pairs();
  drop_anchored_walls();
}

std::size_t Simulation::anchored_count() const {
  return static_cast<std::size_t>(std::count(anchored_id_.begin(), anchored_id_.end(), std::uint8_t{1}));
}

void Simulation::map_anchored() {
  const std::size_t n = p_.size();
  if (anchored_id_.empty()) {
    anchored_.clear();
    return;
  }
  anchored_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t id = p_.id[i];
    if (id >= anchored_id_.size() || !anchored_id_[id]) continue;
    if (p_.inv_mass[i] != 0.0 || p_.inv_inertia[i] != 0.0 || p_.vx[i] != 0.0 || p_.vy[i] != 0.0 ||
        p_.omega[i] != 0.0)
      throw InputError("disk id " + std::to_string(id) + " is anchored but not fixed and at rest (1/m = " +
                       num(p_.inv_mass[i]) + " 1/kg, 1/I = " + num(p_.inv_inertia[i]) + ", v = (" +
                       num(p_.vx[i]) + ", " + num(p_.vy[i]) + ") m/s, omega = " + num(p_.omega[i]) +
                       " rad/s); an anchored disk must keep 1/m = 1/I = 0 and zero velocity");
    anchored_[i] = 1;
  }
}

void Simulation::drop_anchored_pairs() {
  const std::size_t n = p_.size();
  PairList& l = pairs_;
  if (anchored_.size() != n || l.row_start.size() != n + 1) return;
  const std::size_t np = l.size();
  const bool roll = l.hist_r.size() == np;
  const bool outs = l.out_fx.size() == np;
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t q0 = l.row_start[i], q1 = l.row_start[i + 1];
    l.row_start[i] = kept;
    for (std::uint32_t q = q0; q < q1; ++q) {
      if (anchored_[i] && anchored_[l.j[q]]) continue;
      if (kept != q) {
        l.i[kept] = l.i[q];
        l.j[kept] = l.j[q];
        l.hist_t[kept] = l.hist_t[q];
        if (roll) l.hist_r[kept] = l.hist_r[q];
        if (outs) {
          l.out_fx[kept] = l.out_fx[q];
          l.out_fy[kept] = l.out_fy[q];
          l.out_mi[kept] = l.out_mi[q];
          l.out_mj[kept] = l.out_mj[q];
        }
      }
      ++kept;
    }
  }
  l.row_start[n] = kept;
  if (kept == np) return;
  for (auto* v : {&l.i, &l.j}) v->resize(kept);
  l.hist_t.resize(kept);
  if (roll) l.hist_r.resize(kept);
  if (outs)
    for (auto* v : {&l.out_fx, &l.out_fy, &l.out_mi, &l.out_mj}) v->resize(kept);
  choose_pair_chunks();
  skip_valid_ = false;  // other pair blocks
}

void Simulation::drop_anchored_walls() {
  // As rebuild() lists them: no wall candidates for an anchored disk while the walls stand
  // still (a fixed disk feels none then). The other rows keep their order.
  const std::size_t n = p_.size();
  WallList& l = wc_;
  if (anchored_.size() != n || l.start.size() != n + 1 || walls_move()) return;
  const std::size_t nw = l.size();
  const bool roll = l.hist_r.size() == nw;
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t q0 = l.start[i], q1 = l.start[i + 1];
    l.start[i] = kept;
    if (anchored_[i]) continue;
    for (std::uint32_t q = q0; q < q1; ++q, ++kept) {
      if (kept == q) continue;
      l.feature[kept] = l.feature[q];
      l.hist_t[kept] = l.hist_t[q];
      if (roll) l.hist_r[kept] = l.hist_r[q];
      l.touching[kept] = l.touching[q];
    }
  }
  l.start[n] = kept;
  if (kept == nw) return;
  l.feature.resize(kept);
  l.hist_t.resize(kept);
  if (roll) l.hist_r.resize(kept);
  l.touching.resize(kept);
}

// ---------------------------------------------------------------------------------------
// Pore water (pore_water.hpp)

void Simulation::set_pore_water(PoreWater w) {
  validate(w);
  if (w.drag_kg_m3_s > 0.0)
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (p_.inv_mass[i] == 0.0) continue;
      // Explicit drag: c dt / m = drag dt / rho_s must stay below 1.
      const double rho_s = p_.mass[i] / (std::numbers::pi * p_.radius[i] * p_.radius[i]);
      if (w.drag_kg_m3_s * dt_ / rho_s >= 1.0)
        throw InputError("pore water: drag = " + num(w.drag_kg_m3_s) + " kg/(m^3 s) with dt = " +
                         num(dt_) + " s is unstable for particle " + std::to_string(p_.id[i]) +
                         " (density " + num(rho_s) + " kg/m^3); need drag < rho_s/dt = " +
                         num(rho_s / dt_));
    }
  if (w.seepage == PoreWater::Seepage::Fixed) {
    const double len = std::hypot(w.seepage_dir_x, w.seepage_dir_y);
    pw_dir_x_ = w.seepage_dir_x / len;
    pw_dir_y_ = w.seepage_dir_y / len;
  }
  pw_ = std::move(w);
  pw_table_ = pw_.surface_x_m.size() >= 2 ? PhreaticTable(pw_) : PhreaticTable{};
  pore_ = true;
  forces_ready_ = false;
  wake_all();
}

void Simulation::clear_pore_water() {
  pw_ = PoreWater{};
  pw_table_ = PhreaticTable{};
  pore_ = false;
  std::vector<double>().swap(pore_fx_);
  std::vector<double>().swap(pore_fy_);
  forces_ready_ = false;
  wake_all();
}

void Simulation::pore_pass() {
  // Per mobile particle: its segment of the phreatic polyline, then buoyancy, seepage and
  // drag. Forces go to pore_fx_/pore_fy_ (particle_pass adds them); their work at the
  // half-step velocity, as for external forces, is summed per block in a fixed order.
  const std::size_t n = p_.size();
  pore_fx_.resize(n);
  pore_fy_.resize(n);
  const std::int64_t nb = static_cast<std::int64_t>(block_count(n));
  blk_pore_work_.assign(static_cast<std::size_t>(nb), 0.0);
  blk_pore_drag_.assign(static_cast<std::size_t>(nb), 0.0);
  const double gx = s_.gravity_x, gy = s_.gravity_y, gmag = std::hypot(gx, gy);
  const double rho_w = pw_.rho_w_kg_m3, drag = pw_.drag_kg_m3_s;
  const double seep_scale = 1.0 / (1.0 - pw_.porosity);  // V_s / V
  const bool has_surface = pw_.surface_x_m.size() >= 2;
  const PoreWater::Seepage mode = pw_.seepage;
  const bool saturated_all = pw_.saturated_all, below_only = pw_.seepage_below_surface_only;
  const double dt = dt_;
  const bool e = s_.track_energy;
  const std::uint8_t* still = skip_valid_ && sleeping_ > 0 ? asleep_.data() : nullptr;
  // Raw pointers: through the vectors the loop reloaded them after each store.
  const double* __restrict px = p_.x.data();
  const double* __restrict py = p_.y.data();
  const double* __restrict pvx = p_.vx.data();
  const double* __restrict pvy = p_.vy.data();
  const double* __restrict prad = p_.radius.data();
  const double* __restrict pim = p_.inv_mass.data();
  double* __restrict out_fx = pore_fx_.data();
  double* __restrict out_fy = pore_fy_.data();
  for_each_index(nb, static_cast<std::int64_t>(n) >= s_.parallel_min, [&](std::int64_t b) {
    double work = 0.0, dissipated = 0.0;
    std::size_t segment = 0;  // the phreatic segment of the last disk (PhreaticTable::at())
    const std::size_t i_end = std::min(n, static_cast<std::size_t>(b + 1) * kBlock);
    for (std::size_t i = static_cast<std::size_t>(b) * kBlock; i < i_end; ++i) {
      if (still != nullptr && still[i] == 2) continue;  // at rest in place: the same forces, no work
      double fx = 0.0, fy = 0.0;
      double ys = 0.0, tx = 1.0, ty = 0.0;
      const bool mobile = pim[i] > 0.0;  // a fixed disk feels no water
      if (mobile && has_surface) pw_table_.at(px[i], ys, tx, ty, segment);
      const bool wet = mobile && (saturated_all || py[i] < ys);
      if (wet) {
        const double r = prad[i];
        const double v = std::numbers::pi * r * r;  // solid volume per metre [m^2]
        // (a) buoyancy: -rho_w V g
        double bx = -rho_w * v * gx, by = -rho_w * v * gy;
        // (b) seepage
        const bool seeps = !below_only || py[i] < ys;
        if (!seeps) {
        } else if (mode == PoreWater::Seepage::SlopeParallel) {
          // rho_w V_s (t.g) t: downhill along the segment, i = sin(theta) = |t.g|/|g|.
          const double tg = tx * gx + ty * gy;
          bx += rho_w * v * seep_scale * tg * tx;
          by += rho_w * v * seep_scale * tg * ty;
        } else if (mode == PoreWater::Seepage::Fixed) {
          const double f = rho_w * gmag * pw_.seepage_gradient * v * seep_scale;
          bx += f * pw_dir_x_;
          by += f * pw_dir_y_;
        }
        const double vx = pvx[i], vy = pvy[i];
        // (c) drag, relative to still water
        const double c = drag * v;
        fx = bx - c * vx;
        fy = by - c * vy;
        if (e) {
          work += (bx * vx + by * vy) * dt;
          dissipated += c * (vx * vx + vy * vy) * dt;
        }
      }
      out_fx[i] = fx;
      out_fy[i] = fy;
    }
    blk_pore_work_[b] = work;
    blk_pore_drag_[b] = dissipated;
  });
  if (e) {
    dissipated_.work_pore_water += sum_blocks(blk_pore_work_);
    dissipated_.dissipated_pore_drag += sum_blocks(blk_pore_drag_);
  }
}

// ---------------------------------------------------------------------------------------
// Diagnostics

Energy Simulation::energy() const {
  Energy e = dissipated_;
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.inv_mass[i] == 0.0) continue;
    const double m = p_.mass[i];
    e.kinetic_translational += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
    e.kinetic_rotational += 0.5 * disk_inertia(m, p_.radius[i]) * p_.omega[i] * p_.omega[i];
    e.potential -= m * (s_.gravity_x * p_.x[i] + s_.gravity_y * p_.y[i]);
  }
  const std::size_t nm = mat_.size();
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = bonds_.i[k], j = bonds_.j[k];
    const bond::Geometry g = bond::geometry(p_.radius[i], p_.radius[j]);
    e.strain += bond::strain_energy(bond_params(i, j), g, {bonds_.fn[k], bonds_.fs[k], bonds_.mb[k]});
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      const std::uint32_t j = pairs_.j[q];
      const double rsum = p_.radius[i] + p_.radius[j];
      const double d = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]);
      const PairParams& pp = mat_.pairs()[p_.material[i] * nm + p_.material[j]];
      if (attract_ && p_.inv_mass[i] + p_.inv_mass[j] > 0.0)
        e.potential_attraction += attraction::potential(pp.arr_f0, pp.arr_d0, d - rsum);
      // Two fixed disks: no force (pair_pass()), so nothing stored.
      if (d >= rsum || p_.inv_mass[i] + p_.inv_mass[j] == 0.0) continue;
      ContactKinematics k{};
      k.overlap = rsum - d;
      k.r_min = std::min(p_.radius[i], p_.radius[j]);
      k.r_sum = rsum;
      k.r_roll = p_.radius[i] * p_.radius[j] / rsum;
      const double ht = pairs_.hist_t[q];
      e.strain += s_.law == ContactLaw::Linear ? law_strain<ContactLaw::Linear>(pp, k, ht)
                                               : law_strain<ContactLaw::Hooke>(pp, k, ht);
      if (rolling_ && pp.rr_fric > 0.0) {
        const double kr = s_.law == ContactLaw::Linear ? law_kr<ContactLaw::Linear>(pp, k)
                                                       : law_kr<ContactLaw::Hooke>(pp, k);
        e.strain += 0.5 * pairs_.hist_r[q] * pairs_.hist_r[q] / kr;
      }
    }
    for (std::uint32_t q = wc_.start[i]; q < wc_.start[i + 1]; ++q) {
      double cx, cy;
      if (!closest_point(w_, wc_.feature[q], p_.x[i], p_.y[i], cx, cy)) continue;
      const double d = std::hypot(cx - p_.x[i], cy - p_.y[i]);
      if (d >= p_.radius[i]) continue;
      ContactKinematics k{};
      k.overlap = p_.radius[i] - d;
      k.r_min = k.r_sum = k.r_roll = p_.radius[i];
      const int poly = w_.polyline[wc_.feature[q] >> 1];
      const PairParams& pp = mat_.pairs()[p_.material[i] * nm + w_.material[poly]];
      const double ht = wc_.hist_t[q];
      e.strain += s_.law == ContactLaw::Linear ? law_strain<ContactLaw::Linear>(pp, k, ht)
                                               : law_strain<ContactLaw::Hooke>(pp, k, ht);
      if (rolling_ && pp.rr_fric > 0.0) {
        const double kr = s_.law == ContactLaw::Linear ? law_kr<ContactLaw::Linear>(pp, k)
                                                       : law_kr<ContactLaw::Hooke>(pp, k);
        e.strain += 0.5 * wc_.hist_r[q] * wc_.hist_r[q] / kr;
      }
    }
  }
  return e;
}

std::size_t Simulation::contact_count() const {
  std::size_t c = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      const std::uint32_t j = pairs_.j[q];
      const double rsum = p_.radius[i] + p_.radius[j];
      const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
      if (dx * dx + dy * dy < rsum * rsum && p_.inv_mass[i] + p_.inv_mass[j] > 0.0) ++c;  // two fixed: no force
    }
  // Wall contacts; a fixed disk's only while walls move (particle_range() does not evaluate
  // them otherwise, and its flags are stale).
  const bool fixed_feel_walls = walls_move();
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.inv_mass[i] > 0.0 || fixed_feel_walls)
      for (std::uint32_t q = wc_.start[i]; q < wc_.start[i + 1]; ++q) c += wc_.touching[q];
  return c;
}

}  // namespace runout::core
