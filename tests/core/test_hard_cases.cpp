// Hard cases for the kernel (issue 7): scenes where an explicit DEM solver is most likely to
// blow up, leak particles through walls, creep or fail to stop. Each test asserts the
// invariants that apply: no NaN/inf, energy never grows without work (the ledger of
// core/energy.hpp closes), no particle outside the domain or under the terrain, overlap
// bounded. Overlaps and wall sides are computed here by brute force over all pairs and all
// wall segments, independently of the kernel's neighbour and wall lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/contact_bond.hpp"
#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

constexpr double kG = 9.81;

// The field-scale soil of the Malin scenarios (paper Table 3: density 1570 kg/m^3,
// fric 0.3, dp_nratio 0.2, emod 20 MPa), the scale at which the tool runs.
Material field_material(double dp_sratio = 0.0) {
  Material m = linear_material(20e6, 0.3, 0.0, 1570.0);
  m.dp_nratio = 0.2;
  m.dp_sratio = dp_sratio;
  return m;
}

using Uniform = SplitMix64;

bool state_finite(const Simulation& sim) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.vx[i]) &&
          std::isfinite(p.vy[i]) && std::isfinite(p.omega[i])))
      return false;
  return true;
}

// Largest particle-particle overlap divided by the smaller radius [-], over all pairs.
double max_pair_overlap_ratio(const Particles& p) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double ov = p.radius[i] + p.radius[j] - std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      worst = std::max(worst, ov / std::min(p.radius[i], p.radius[j]));
    }
  return worst;
}

// Distance from (x, y) to the segment that starts at vertex k [m].
double segment_distance(const Walls& w, std::int32_t k, double x, double y) {
  const double ax = w.vx[k], ay = w.vy[k], ex = w.vx[k + 1] - ax, ey = w.vy[k + 1] - ay;
  const double t = std::clamp(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
  return std::hypot(ax + t * ex - x, ay + t * ey - y);
}

// Largest particle-wall overlap divided by the particle's radius [-], over all segments
// (their end points included).
double max_wall_overlap_ratio(const Particles& p, const Walls& w) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::int32_t k = 0; k + 1 < static_cast<std::int32_t>(w.vertex_count()); ++k) {
      if (!w.has_segment(k)) continue;
      worst = std::max(worst, 1.0 - segment_distance(w, k, p.x[i], p.y[i]) / p.radius[i]);
    }
  return worst;
}

// Signed distance of (x, y) from the line through the segment that starts at vertex k,
// positive on its left (looking from vertex k to k+1) [m]; t is the projection parameter.
double side_of(const Walls& w, std::int32_t k, double x, double y, double* t = nullptr) {
  const double ax = w.vx[k], ay = w.vy[k], ex = w.vx[k + 1] - ax, ey = w.vy[k + 1] - ay;
  const double len = std::hypot(ex, ey);
  if (t) *t = ((x - ax) * ex + (y - ay) * ey) / (len * len);
  return (ex * (y - ay) - ey * (x - ax)) / len;
}

// Kinetic + potential + strain + attraction: what the ledger does not count as lost [J].
double mechanical(const Energy& e) {
  return e.kinetic() + e.potential + e.strain + e.potential_attraction;
}

// Current index of the particle with this id (the kernel re-orders particles).
std::size_t index_of(const Simulation& sim, std::uint32_t id) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

// Tolerance of the energy ledger in a damped scene [J]. The dashpots act with the half-step
// velocity (docs/kernel.md, time integration) and book a first-order excess of z w dt of the
// energy they dissipate (measured in HardCases.FastParticleNeverPassesThroughAThinWall);
// bounded here with the fastest contact, w = sqrt(2 emod/m) of the lightest disk against a
// wall (kn = 2 emod, the same w as two such disks, kn = emod and m_eff = m/2), times 1.5.
// Plus 1 % of the other dissipation (friction, rolling, local damping), the tolerance of
// Energy.BalanceClosesInDampedCollapse.
double ledger_tolerance(const Simulation& sim, const Energy& e, double emod_max, double zeta) {
  double m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().inv_mass[i] > 0.0) m_min = std::min(m_min, sim.particles().mass[i]);
  const double w = std::sqrt(2.0 * emod_max / m_min);
  return 1.5 * zeta * w * sim.dt() * e.dissipated_dashpot + 0.01 * (e.dissipated() - e.dissipated_dashpot);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Time step at 0.9x the stable limit, and one above it.

// A bonded block (pb_emod = 10 emod: the bonds, not the contacts, set the limit) resting on
// a floor of the same material, with loose disks dropping onto it, run at 0.9x the stated
// limit without any damping, with and without rolling resistance.
// The stated limit must hold whatever the walls are made of, so the floor is of the bonding
// material: stable_time_step() used to bound such a material by its wall contact alone,
// dropping the bond, and stated a limit 3 x too large; without rolling resistance this
// scene then blew up (the ledger's total reached 2e21 x its scale).
// - No NaN, and the bonds hold (their strength is far above any stress here).
// - Energy does not grow: the total of the ledger oscillates (velocity Verlet's energy error
//   is bounded, not secular) but its peak over the second half of the run must not exceed
//   the peak over the first half by more than 1 % of the initial kinetic + released
//   potential energy; an instability grows exponentially and fails this at once.
// - Overlap bounded by the impact of the worst fall: a loose disk of radius r (0.5-0.6 m, no
//   smaller than the block's, so that the bonded disks set the limit) dropping from y0 hits
//   at most at v = sqrt(2 g (y0 - r)); against a block disk of radius R the contact has
//   kn = 2 emod r_min/(r + R) and m_eff <= m = rho pi r^2, so 0.5 kn d^2 <= 0.5 m v^2 gives
//   d <= v sqrt(m (r + R)/(2 emod r_min)) (a floor contact, kn = 2 emod, is stiffer).
//   +5 % for the velocity Verlet overshoot of the discrete oscillator at this step.
TEST(HardCases, BondedLatticeStableAtNineTenthsWithWall) {
  for (const double rr_fric : {0.0, 0.1}) {
  SCOPED_TRACE("rr_fric = " + std::to_string(rr_fric));
  Material m = field_material();
  m.dp_nratio = 0.0;  // no dissipation but friction and rolling slip
  m.rr_fric = rr_fric;
  m.pb_emod = 10.0 * m.emod;
  m.pb_ten = 1e12;
  m.pb_coh = 1e12;
  const double R = 0.5, gap = 1e-3;
  Particles p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 6; ++i) p.add(i * (2 * R + gap), R + 1e-4 + j * (2 * R + gap), R, m.density);
  Uniform u{7};
  double overlap_bound = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double r = 0.5 + 0.1 * u(), y0 = 3 * (2 * R + gap) + r + 1.0 + 0.3 * u();
    p.add(0.3 + i * 1.2, y0, r, m.density);
    p.omega.back() = 2.0 * (u() - 0.5);
    const double v = std::sqrt(2.0 * kG * (y0 - r)), r_min = std::min(r, R);
    overlap_bound = std::max(overlap_bound, 1.05 * v * std::sqrt(m.density * kPi * r * r * (r + R) / (2.0 * m.emod * r_min)) / r_min);
  }
  Walls w;
  w.add_polyline({-3.0, -3.0, 9.0, 9.0}, {6.0, 0.0, 0.0, 6.0});  // floor and side walls, material 0
  Settings probe;
  probe.skin = 0.05;
  const MaterialTable mats = table_of(m);
  const double limit = Simulation(p, w, mats, probe).stable_dt();
  // The limit a wall adds to cannot be above the one without it (more contacts, stiffer).
  EXPECT_LE(limit, stable_time_step(p, Walls{}, mats, ContactLaw::Linear));
  Settings s = probe;
  s.dt = 0.9 * limit;
  Simulation sim(p, w, mats, s);
  ASSERT_EQ(sim.install_bonds(0.01), 27u);  // 3 x 5 horizontal + 2 x 6 vertical
  const Energy e0 = sim.energy();
  const double scale = e0.kinetic() + 5 * disk_mass(m.density, 0.5) * kG * 2.0;
  double peak_first = -1e300, peak_second = -1e300, worst_overlap = 0.0;
  const int chunks = 60;
  for (int c = 0; c < chunks; ++c) {
    sim.run(100);
    ASSERT_TRUE(state_finite(sim)) << "step " << sim.stats().steps;
    const double b = sim.energy().balance() - e0.balance();
    (c < chunks / 2 ? peak_first : peak_second) = std::max(c < chunks / 2 ? peak_first : peak_second, b);
    worst_overlap = std::max({worst_overlap, max_pair_overlap_ratio(sim.particles()),
                              max_wall_overlap_ratio(sim.particles(), sim.walls())});
  }
  EXPECT_EQ(sim.bond_breaks().size(), 0u);
  EXPECT_LT(peak_second - peak_first, 0.01 * scale);
  EXPECT_LT(std::abs(peak_second), 0.05 * scale) << "ledger: Verlet oscillation only";
  EXPECT_LT(worst_overlap, overlap_bound);
  std::printf("[ measured ] rr_fric %.1f: limit %.4g s, ledger peaks %.3g / %.3g of scale, overlap %.4f r (bound %.4f)\n",
              rr_fric, limit, peak_first / scale, peak_second / scale, worst_overlap, overlap_bound);
  }
}

// A user time step just above the limit (1 % above) is refused, and the message states the
// limit as the kernel computes it (%.6g) and what to use instead.
TEST(HardCases, TimeStepAboveTheLimitIsRefusedWithTheLimit) {
  Material m = field_material();
  m.pb_emod = 10.0 * m.emod;
  Particles p;
  p.add(0.0, 0.6, 0.5, m.density);
  p.add(1.001, 0.6, 0.5, m.density);
  Walls w;
  w.add_segment(-5.0, 0.0, 5.0, 0.0);
  const MaterialTable mats = table_of(m);
  const double limit = stable_time_step(p, w, mats, ContactLaw::Linear);
  char stated[32];
  std::snprintf(stated, sizeof stated, "%.6g", limit);
  Settings s;
  s.dt = 1.01 * limit;
  try {
    Simulation sim(p, w, mats, s);
    FAIL() << "dt = 1.01 x the limit was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("above the stable limit " + std::string(stated) + " s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("use dt <= " + std::string(stated) + " s"), std::string::npos) << msg;
  }
  s.dt = limit;  // the limit itself is allowed
  EXPECT_NO_THROW(Simulation(p, w, mats, s));
}

// ---------------------------------------------------------------------------------------
// 10:1 particle size ratio.

// Three rows of small disks (r = 0.045-0.05 m) on the floor of a 3 m box, three large disks
// (R = 0.45-0.5 m) released 1 cm above them, and a row of small disks poured from 1 m above
// those, which percolates into the gaps between the large ones. The small disks set the time
// step (100 x lighter); the large ones set the cell size, so each small disk has many listed
// neighbours.
// - No NaN; every disk inside the box (centre more than 0.85 radii from each wall).
// - Overlap bounded relative to the small radius, 25 %. Estimates (linear law, kn = 2 emod
//   r/(r + R) = 3.6 MN/m for a small-large pair, m = 1.1-1.2 t for a large disk):
//   static, one large disk on one small one: m g/kn = 6 % of r; a large disk landing at
//   v = sqrt(2 g 0.01 m) = 0.44 m/s on a small disk lying on others, the two contacts of the
//   small disk in series (kn/2): each takes v sqrt(2 m/kn)/2 = 11 % of r; a poured small disk
//   hitting a large one at sqrt(2 g 1.5 m) = 5.4 m/s: v sqrt(rho pi (r + R)/(2 emod r)) = 18 %.
//   A small disk pushed through a large one (what this guards against) shows 100 %.
// - Comes to rest (kinetic energy below 1e-6 of the potential energy released) within 10 s.
// - The ledger closes within ledger_tolerance() (4.3 % of the dissipated energy here) at the
//   default step (0.5 x the limit), and its gap halves (ratio 1.6-2.4) at 0.25 x the limit:
//   it is the dashpots' first-order error (measured 1.2 % and 0.6 %; 0.3 % at 0.125 x), not
//   a leak.
// Not bounded by r: a large disk that strikes a small one lying on another large disk at
// v squeezes it by v sqrt(2 m/kn)/2 per contact, a whole small radius from v = 4 m/s at this
// stiffness (seen when this scene dropped large disks 1.4 m onto small ones: 98 % of r).
// That is the linear law with kn proportional to the smaller radius, as in PFC, not a fault
// of the integrator: the step stayed stable and the ledger closed.
namespace {
struct SettleResult {
  bool finite = true;
  int escaped = 0;           // checks (every 200 steps) finding a centre within 0.85 r of a wall
  double t_rest = std::numeric_limits<double>::infinity();  // [s]
  double worst_small = 0.0;  // largest overlap of a pair with a small disk / small radius
  double worst_wall = 0.0;   // largest wall overlap / radius
  double ledger = 0.0;       // (balance - initial balance) / dissipated [-]
  double tolerance = 0.0;    // ledger_tolerance() / dissipated [-]
  std::uint64_t steps = 0;
};

SettleResult settle_size_ratio(double dt_safety) {
  Material m = field_material(0.2);
  Particles p;
  Uniform u{11};
  const double W = 3.0;
  for (int j = 0; j < 3; ++j)  // hexagonal rows, 0.1 m apart, 0.0875 m between rows
    for (int i = 0; i < 30 - j % 2; ++i)
      p.add(0.05 + 0.1 * i + 0.05 * (j % 2), 0.051 + 0.0875 * j, 0.045 + 0.005 * u(), m.density);
  const double top_small = 0.051 + 0.0875 * 2 + 0.05;
  for (int i = 0; i < 3; ++i) {
    const double R = 0.45 + 0.05 * u();
    p.add(0.5 + 1.0 * i, top_small + 0.01 + R, R, m.density);
  }
  for (int i = 0; i < 30; ++i)
    p.add(0.05 + 0.1 * i, top_small + 2.05, 0.045 + 0.005 * u(), m.density);
  Walls w;
  w.add_polyline({0.0, 0.0, W, W}, {12.0, 0.0, 0.0, 12.0});
  Settings s;
  s.dt_safety = dt_safety;
  Simulation sim(p, w, table_of(m), s);
  const Energy e0 = sim.energy();
  SettleResult res;
  while (sim.time() < 10.0) {
    sim.run(200);
    if (!(res.finite = state_finite(sim))) return res;
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      for (std::size_t j = i + 1; j < q.size(); ++j) {
        const double rmin = std::min(q.radius[i], q.radius[j]);
        if (rmin > 0.1) continue;  // pairs with a small disk
        const double ov = q.radius[i] + q.radius[j] - std::hypot(q.x[j] - q.x[i], q.y[j] - q.y[i]);
        res.worst_small = std::max(res.worst_small, ov / rmin);
      }
      const double r = q.radius[i];
      res.escaped += q.x[i] < 0.85 * r || q.x[i] > W - 0.85 * r || q.y[i] < 0.85 * r;
    }
    res.worst_wall = std::max(res.worst_wall, max_wall_overlap_ratio(q, sim.walls()));
    const double released = e0.potential - sim.energy().potential;
    if (sim.time() > 1.0 && sim.energy().kinetic() < 1e-6 * released) {
      res.t_rest = sim.time();
      break;
    }
  }
  const Energy e = sim.energy();
  res.ledger = (e.balance() - e0.balance()) / e.dissipated();
  res.tolerance = ledger_tolerance(sim, e, m.emod, m.dp_nratio) / e.dissipated();
  res.steps = sim.stats().steps;
  return res;
}
}  // namespace

TEST(HardCases, TenToOneSizeRatioSettles) {
  const SettleResult a = settle_size_ratio(0.5);  // the default step
  ASSERT_TRUE(a.finite);
  EXPECT_EQ(a.escaped, 0);
  EXPECT_LT(a.t_rest, 10.0);
  EXPECT_LT(a.worst_small, 0.25);
  EXPECT_LT(a.worst_wall, 0.25);
  EXPECT_LT(std::abs(a.ledger), a.tolerance);
  // The ledger's gap is the first-order error of the dashpots evaluated at the half-step
  // velocity (docs/kernel.md, time integration): it must halve with the step.
  const SettleResult b = settle_size_ratio(0.25);
  ASSERT_TRUE(b.finite);
  EXPECT_EQ(b.escaped, 0);
  EXPECT_LT(b.worst_small, 0.25);
  EXPECT_GT(a.ledger / b.ledger, 1.6);
  EXPECT_LT(a.ledger / b.ledger, 2.4);
  std::printf("[ measured ] rest at %.2f s (%llu steps), overlap small %.4f r, wall %.4f r, "
              "ledger %.2e / %.2e of dissipated at 0.5 / 0.25 of the limit (tolerance %.2e)\n",
              a.t_rest, static_cast<unsigned long long>(a.steps), a.worst_small, a.worst_wall,
              a.ledger, b.ledger, a.tolerance);
}

// ---------------------------------------------------------------------------------------
// Very stiff against very soft materials (emod 1e9 Pa against 1e6 Pa).

namespace {
Material with_emod(double emod, double fric) {
  Material m = field_material(0.2);
  m.emod = emod;
  m.fric = fric;
  return m;
}
}  // namespace

// A column of 8 equal disks, soft and stiff in turn (soft at the bottom), in a frictionless
// channel 2 mm wider than a diameter, settled under gravity with local damping. Every
// contact is then a soft-stiff pair: the series springs of the material table give
// E* = 2 E1 E2/(E1 + E2) = 2.0 MPa and kn = E* (equal radii), against a floor of 1e9 Pa
// kn = 2 E* (L = R). Each overlap must equal the weight above it over kn: within 1e-3
// relative (the residual motion after settling, and the channel's 1 mm play, which tilts a
// contact normal by at most 2e-3 rad: 2e-6 in cos). The stiff pairs set the time step, a
// thousand times stiffer than the contacts that carry the load; stable, no NaN.
TEST(HardCases, StiffOnSoftColumnCarriesItsWeight) {
  MaterialTable mats;
  const std::uint16_t stiff = mats.add(with_emod(1e9, 0.3));
  const std::uint16_t soft = mats.add(with_emod(1e6, 0.3));
  const std::uint16_t wall = mats.add(with_emod(1e9, 0.0));
  const double r = 0.5, rho = 1570.0, play = 1e-3;
  const int n = 8;
  Particles p;
  for (int k = 0; k < n; ++k) p.add(0.0, r + k * (2.0 * r + 1e-3), r, rho, k % 2 ? stiff : soft);
  Walls w;
  w.add_polyline({-r - play, -r - play, r + play, r + play}, {20.0, 0.0, 0.0, 20.0}, wall);
  Settings s;
  s.local_damping = 0.7;
  Simulation sim(p, w, mats, s);
  const double e_pair = mats.pair(stiff, soft).emod;
  ASSERT_NEAR(e_pair, 2.0 * 1e9 * 1e6 / (1e9 + 1e6), 1e-6 * e_pair);
  // The limit is the stiff disks' against the stiff floor: sqrt(m / (6 x 2 x 1e9 Pa)).
  EXPECT_NEAR(sim.stable_dt(), std::sqrt(disk_mass(rho, r) / (12.0 * 1e9)), 1e-9);
  sim.run(60000);  // the column's slowest mode has a period of ~0.6 s; 60000 steps = 9.7 s
  ASSERT_TRUE(state_finite(sim));
  std::vector<double> y(n);
  for (int k = 0; k < n; ++k) y[k] = sim.particles().y[index_of(sim, static_cast<std::uint32_t>(k))];
  const double weight = disk_mass(rho, r) * kG;
  const double floor_kn = 2.0 * mats.pair(soft, wall).emod;
  const double floor_expected = n * weight / floor_kn;
  EXPECT_NEAR(r - y[0], floor_expected, 1e-3 * floor_expected);
  double worst = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const double overlap = 2.0 * r - (y[k + 1] - y[k]);
    const double expected = (n - 1 - k) * weight / e_pair;  // kn = E* for equal radii
    EXPECT_NEAR(overlap, expected, 1e-3 * expected) << "contact " << k;
    worst = std::max(worst, std::abs(overlap / expected - 1.0));
  }
  EXPECT_LT(sim.energy().kinetic(), 1e-9 * weight * r);
  std::printf("[ measured ] bottom pair overlap %.4f r, worst relative error %.2e\n",
              (2.0 * r - (y[1] - y[0])) / r, worst);
}

// Stiff disks (1e9 Pa) released 0.2 m above a bed of soft ones (1e6 Pa) in a box, both
// polydisperse (r = 0.4-0.5 m), settle with friction and dashpots.
// - No NaN, nobody outside the box or under its floor.
// - Overlap bounded: 25 % of the smaller radius. Estimates: a stiff disk landing at
//   v = sqrt(2 g 0.2 m) = 2 m/s on a soft disk that rests on another soft one: the two
//   contacts in series (2 MN/m and 1 MN/m, 0.67 MN/m) take v sqrt(m/k) = 8.5 cm together,
//   17 % of r; at rest a soft-soft contact under three disks' weight: 3 x 12 kN / 1 MN/m =
//   7 % of r.
// - Comes to rest within 20 s; the ledger closes within ledger_tolerance(), with the stiff
//   material's w (a conservative bound: the soft contacts are 30 x slower).
TEST(HardCases, StiffDisksSettleIntoSoftBed) {
  MaterialTable mats;
  const std::uint16_t stiff = mats.add(with_emod(1e9, 0.3));
  const std::uint16_t soft = mats.add(with_emod(1e6, 0.3));
  Particles p;
  Uniform u{5};
  const double W = 4.0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4 - j; ++i) p.add(0.5 + i + 0.5 * j, 0.501 + 0.9 * j, 0.4 + 0.1 * u(), 1570.0, soft);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4 - j; ++i)
      p.add(0.5 + i + 0.5 * j, 0.501 + 1.8 + 0.2 + 1.0 * j, 0.4 + 0.1 * u(), 1570.0, stiff);
  Walls w;
  w.add_polyline({0.0, 0.0, W, W}, {10.0, 0.0, 0.0, 10.0}, stiff);
  Simulation sim(p, w, mats, Settings{});
  const Energy e0 = sim.energy();
  double worst = 0.0;
  int outside = 0;
  double t_rest = std::numeric_limits<double>::infinity();
  while (sim.time() < 20.0) {
    sim.run(500);
    ASSERT_TRUE(state_finite(sim)) << "t = " << sim.time();
    const Particles& q = sim.particles();
    worst = std::max({worst, max_pair_overlap_ratio(q), max_wall_overlap_ratio(q, sim.walls())});
    for (std::size_t i = 0; i < q.size(); ++i)
      outside += q.x[i] < 0.75 * q.radius[i] || q.x[i] > W - 0.75 * q.radius[i] || q.y[i] < 0.75 * q.radius[i];
    if (sim.time() > 1.0 && sim.energy().kinetic() < 1e-6 * (e0.potential - sim.energy().potential)) {
      t_rest = sim.time();
      break;
    }
  }
  const Energy e = sim.energy();
  EXPECT_EQ(outside, 0);
  EXPECT_LT(worst, 0.25);
  EXPECT_LT(t_rest, 20.0);
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(std::abs(e.balance() - e0.balance()), ledger_tolerance(sim, e, 1e9, 0.2));
  std::printf("[ measured ] rest at %.2f s (%llu steps), overlap %.4f r, ledger %.2e of dissipated\n",
              t_rest, static_cast<unsigned long long>(sim.stats().steps), worst,
              (e.balance() - e0.balance()) / e.dissipated());
}

// ---------------------------------------------------------------------------------------
// A fast particle against a thin wall.

namespace {
struct StrikeResult {
  bool finite = true;
  bool crossed = false;     // the centre reached the other side of the segment
  double worst_overlap = 0.0;  // [m]
  double vx = 0.0, vy = 0.0;   // velocity after the strike [m/s]
  double side_after = 0.0;     // signed distance from the segment's line at the end [m]
  double ke0 = 0.0, ke_end = 0.0;  // kinetic energy at the start and the end [J]
  double gap = 0.0;            // ledger: balance - initial balance [J]
  double dissipated = 0.0;     // [J]
  double dt = 0.0;             // [s]
};

// A disk of radius r (field material) starts at (x0, y0) with velocity (vx, vy), without
// gravity, and meets the single segment (ax, ay)-(bx, by). Runs for `duration` [s] and
// checks every step that, while the centre projects onto the segment (0 <= t <= 1), it stays
// on its starting side of the line.
StrikeResult strike(double x0, double y0, double vx, double vy, double ax, double ay, double bx,
                    double by, double dt_fraction, double duration) {
  const double r = 0.5;
  Material m = field_material();
  Particles p;
  p.add(x0, y0, r, m.density);
  p.vx[0] = vx;
  p.vy[0] = vy;
  Walls w;
  w.add_segment(ax, ay, bx, by);
  Settings s;
  s.gravity_y = 0.0;
  s.dt_safety = dt_fraction;
  Simulation sim(p, w, table_of(m), s);
  const double e0 = sim.energy().balance(), ke0 = sim.energy().kinetic();
  const double side0 = side_of(w, 0, x0, y0);
  StrikeResult res;
  while (sim.time() < duration) {
    sim.step();
    const Particles& q = sim.particles();
    if (!(res.finite = state_finite(sim))) return res;
    double t = 0.0;
    const double side = side_of(sim.walls(), 0, q.x[0], q.y[0], &t);
    if (t >= 0.0 && t <= 1.0 && side * side0 <= 0.0) res.crossed = true;
    res.worst_overlap = std::max(res.worst_overlap, r - segment_distance(sim.walls(), 0, q.x[0], q.y[0]));
  }
  const Particles& q = sim.particles();
  res.vx = q.vx[0];
  res.vy = q.vy[0];
  res.side_after = side_of(sim.walls(), 0, q.x[0], q.y[0]) * (side0 > 0.0 ? 1.0 : -1.0);
  const Energy e = sim.energy();
  res.ke0 = ke0;
  res.ke_end = e.kinetic();
  res.gap = e.balance() - e0;
  res.dissipated = e.dissipated();
  res.dt = sim.dt();
  return res;
}
}  // namespace

// A disk of the field material (r = 0.5 m) at 50 m/s strikes a wall segment, a line of
// zero thickness, head on and at 5 and 10 degrees, from either side, at 0.5 and 0.9 of the
// stable step (up to 0.11 r travelled per step); and head on against a fin shorter than the
// disk, across its middle and at its tip.
// - Never passes through: while its centre projects onto the segment it stays on its
//   starting side, and it ends on that side, moving away.
// - Overlap bounded by the normal impact: 0.5 kn d^2 = 0.5 m vn^2 with kn = 2 emod (a wall,
//   L = R), so d <= vn sqrt(m/kn): 0.55 r head on, 0.048 r at 5 deg. +3 % for the step:
//   velocity Verlet overshoots a linear spring by 1/sqrt(1 - (w dt/2)^2) - 1 = 1.7 % at 0.9
//   of the limit (w dt = 0.37). And at least 85 % of the damped oscillator's peak
//   exp(-z atan(sqrt(1 - z^2)/z)/sqrt(1 - z^2)) vn/w = 0.76 vn/w (z = 0.2): the spring
//   stopped it (measured 0.74 vn/w at 0.5 and 0.70 vn/w at 0.9 of the limit, the discrete
//   dashpot acting earlier at the larger step).
//   This is the penalty method's guarantee: the centre stays out while vn < r sqrt(kn/m),
//   90 m/s for this material (independent of r). Beyond that the disk would pass.
// - Energy does not grow: the kinetic energy at the end is below the start. The ledger
//   closes within 1.5 z w dt of the dissipated energy: the dashpot evaluated at the
//   half-step velocity books a first-order excess of z w dt (measured 4.1 % of the dissipated
//   energy at 0.5 and 7.5 % at 0.9 of the limit, head on, with z w dt = 4.1 % and 7.3 %).
TEST(HardCases, FastParticleNeverPassesThroughAThinWall) {
  const double r = 0.5, v = 50.0;
  const Material m = field_material();
  const double mass = disk_mass(m.density, r), kn = 2.0 * m.emod, z = m.dp_nratio;
  const double d_unit = std::sqrt(mass / kn);  // peak overlap per unit normal speed, undamped
  const double damped = std::exp(-z * std::atan(std::sqrt(1 - z * z) / z) / std::sqrt(1 - z * z));
  const double omega = std::sqrt(kn / mass);
  auto energy_ok = [&](const StrikeResult& s) {
    EXPECT_LT(s.ke_end, s.ke0);
    EXPECT_LT(std::abs(s.gap), 1.5 * z * omega * s.dt * s.dissipated)
        << "gap " << s.gap / s.dissipated << " of the dissipated energy";
  };
  for (double frac : {0.5, 0.9}) {
    for (double side : {1.0, -1.0}) {
      // Head on against a 10 m vertical segment at x = 0, from the left (side 1) or right.
      {
        const StrikeResult h = strike(-side * 2.0, 0.3, side * v, 0.0, 0.0, -5.0, 0.0, 5.0, frac, 0.1);
        ASSERT_TRUE(h.finite);
        EXPECT_FALSE(h.crossed) << "head on, dt " << frac << ", side " << side;
        EXPECT_GT(h.side_after, r);
        EXPECT_LT(h.vx * side, 0.0) << "bounces back";
        EXPECT_LT(h.worst_overlap, 1.03 * v * d_unit);
        EXPECT_GT(h.worst_overlap, 0.85 * damped * v * d_unit);
        energy_ok(h);
        if (side > 0)
          std::printf("[ measured ] head on dt %.1f: overlap %.4f r (%.3f vn/w), ledger %.2e of dissipated\n",
                      frac, h.worst_overlap / r, h.worst_overlap / (v * d_unit), h.gap / h.dissipated);
      }
      // Head on against a fin 0.2 m long (shorter than the disk) across its middle, where the
      // segment carries the contact (bounces back), and 0.35 m off it, where its end vertex
      // does (deflected over the tip). Never through the fin.
      for (double y0 : {0.0, 0.35}) {
        const StrikeResult f = strike(-side * 2.0, y0, side * v, 0.0, 0.0, -0.1, 0.0, 0.1, frac, 0.1);
        ASSERT_TRUE(f.finite);
        EXPECT_FALSE(f.crossed) << "fin, y0 " << y0 << ", dt " << frac << ", side " << side;
        if (y0 == 0.0) {
          EXPECT_LT(f.vx * side, 0.0) << "fin, middle: bounced back";
        } else {
          EXPECT_GT(f.vy, 0.0) << "fin, tip: deflected over it";
        }
        EXPECT_LT(f.worst_overlap, 1.03 * v * d_unit);
        energy_ok(f);
      }
      for (double deg : {5.0, 10.0}) {
        // Glancing onto a 100 m horizontal segment at y = 0, from above (side 1) or below.
        const double a = deg * kPi / 180.0;
        const double y0 = side * (r + 1.0);
        const double x0 = -1.0 / std::tan(a) - 5.0;
        const StrikeResult g = strike(x0, y0, v * std::cos(a), -side * v * std::sin(a), -20.0, 0.0,
                                      80.0, 0.0, frac, 0.6);
        ASSERT_TRUE(g.finite);
        EXPECT_FALSE(g.crossed) << deg << " deg, dt " << frac << ", side " << side;
        EXPECT_GT(g.side_after, r);
        EXPECT_GT(g.vy * side, 0.0) << "moving away";
        const double vn = v * std::sin(a);
        EXPECT_LT(g.worst_overlap, 1.03 * vn * d_unit);
        EXPECT_GT(g.worst_overlap, 0.85 * damped * vn * d_unit);
        energy_ok(g);
        if (side > 0)
          std::printf("[ measured ] %4.1f deg dt %.1f: overlap %.4f r (%.3f vn/w), ledger %.2e of dissipated\n",
                      deg, frac, g.worst_overlap / r, g.worst_overlap / (vn * d_unit), g.gap / g.dissipated);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Acute concave corner and sharp convex crest.

// Six disks (r = 0.3-0.5 m) dropped into a V of two segments meeting at 20 degrees. The
// lowest one wedges between the two walls (normal forces m g/(2 sin 10 deg) = 2.9 m g on it
// alone, more with the others' weight), the others stack on it.
// - No NaN; no escape: every centre stays inside the V, at least (1 - 0.15) r from both
//   lines (the overlap bound below).
// - Overlap bounded, 15 % of r. Estimates: at rest the lowest disk carries the ~50 kN of the
//   stack; frictionless, each wall would push with 50 kN/(2 sin 10 deg) = 140 kN, over
//   kn = 2 emod = 40 MN/m: 3.6 mm, 0.7-1.2 % of r (friction can lock in more as the disk is
//   driven in: measured 1.8 %). A disk falling 1.2 m (4.9 m/s) on another:
//   v sqrt(rho pi (r1 + r2)/(2 emod r_min)) <= 12 % of r.
// - Comes to rest (kinetic energy below 1e-6 of the potential energy released) within 10 s,
//   and the lowest disk then sits on the V's axis at (r - d)/sin 10 deg above the apex, with
//   d its overlap with the walls: within 1 mm (a 1 mm offset from the axis, 1e-3 of the
//   channel's width there, would be an asymmetric wedge).
// - The ledger closes within ledger_tolerance().
TEST(HardCases, DisksWedgedInAnAcuteCorner) {
  const double half = 10.0 * kPi / 180.0, L = 9.0;
  Walls w;
  w.add_polyline({-L * std::sin(half), 0.0, L * std::sin(half)},
                 {L * std::cos(half), 0.0, L * std::cos(half)});
  Material m = field_material(0.2);
  Particles p;
  Uniform u{3};
  double y = 0.0;
  std::vector<double> radii;
  for (int k = 0; k < 6; ++k) {
    const double r = 0.3 + 0.2 * u();
    y = std::max(y + 1.2 * r, r / std::sin(half) + 0.3);  // clear of the walls, 0.3 m above its seat
    p.add(0.02 * (u() - 0.5), y, r, m.density);
    radii.push_back(r);
    y += r;
  }
  Simulation sim(p, w, table_of(m), Settings{});
  const Energy e0 = sim.energy();
  double worst = 0.0, closest = 1e9;
  double t_rest = std::numeric_limits<double>::infinity();
  while (sim.time() < 10.0) {
    sim.run(200);
    ASSERT_TRUE(state_finite(sim)) << "t = " << sim.time();
    const Particles& q = sim.particles();
    worst = std::max({worst, max_pair_overlap_ratio(q), max_wall_overlap_ratio(q, sim.walls())});
    for (std::size_t i = 0; i < q.size(); ++i) {
      // Inside the V: on the left of the left segment (drawn downwards to the apex) and of
      // the right one (drawn upwards from it).
      const double left = side_of(sim.walls(), 0, q.x[i], q.y[i]);
      const double right = side_of(sim.walls(), 1, q.x[i], q.y[i]);
      closest = std::min(closest, std::min(left, right) / q.radius[i]);
    }
    if (sim.time() > 1.0 && sim.energy().kinetic() < 1e-6 * (e0.potential - sim.energy().potential)) {
      t_rest = sim.time();
      break;
    }
  }
  EXPECT_LT(t_rest, 10.0);
  EXPECT_LT(worst, 0.15);
  EXPECT_GT(closest, 0.85);
  // The lowest disk: the one with the smallest y.
  const Particles& q = sim.particles();
  std::size_t low = 0;
  for (std::size_t i = 1; i < q.size(); ++i)
    if (q.y[i] < q.y[low]) low = i;
  const double r = q.radius[low];
  const double d = r - segment_distance(sim.walls(), 0, q.x[low], q.y[low]);
  EXPECT_GT(d, 0.0) << "touches the walls";
  EXPECT_NEAR(q.y[low], (r - d) / std::sin(half), 1e-3);
  EXPECT_NEAR(q.x[low], 0.0, 1e-3);
  const Energy e = sim.energy();
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(std::abs(e.balance() - e0.balance()), ledger_tolerance(sim, e, m.emod, m.dp_nratio));
  std::printf("[ measured ] rest at %.2f s, overlap %.4f r, closest %.4f r, lowest wall overlap %.2e r, "
              "ledger %.2e of dissipated\n", t_rest, worst, closest, d / r,
              (e.balance() - e0.balance()) / e.dissipated());
}

namespace {
// Height of the terrain polyline (vx, vy) of wall polyline 0 at x, over its interior part
// (first and last points are the box's tops) [m].
double terrain_height(const Walls& w, double x) {
  for (std::size_t k = 1; k + 2 < w.vertex_count(); ++k)
    if (x >= w.vx[k] && x <= w.vx[k + 1])
      return w.vy[k] + (x - w.vx[k]) * (w.vy[k + 1] - w.vy[k]) / (w.vx[k + 1] - w.vx[k]);
  return std::numeric_limits<double>::infinity();
}
}  // namespace

// Two knife-edge crests (apex angle 40 degrees) in a box. A disk with rolling resistance
// (mu_r = 0.1) rests on each apex, the contact a single vertex, with its centre offset by e
// from the apex. The moment balance about the centre asks a rolling moment m g e, and the
// rolling limit is mu_r r N = mu_r r m g cos(phi) (sin(phi) = e/r): the disk holds for
// e < mu_r r cos(phi) and rolls off beyond. Factor 2.5 either side: e = 0.4 mu_r r holds, e =
// 2 mu_r r rolls off. Shear dashpots (0.2) damp the elastic rocking, which would otherwise
// ring on the undamped rolling spring.
// - The first disk stays: after 5 s its centre has moved less than 1e-3 r (the elastic
//   deflection, m g sin(phi)/ks and the rolling spring's turn, is ~1e-4 r), and is at rest.
// - The second rolls off the 70 degree flank and comes to rest on the floor within 10 s.
// - No NaN; neither is ever under the terrain (centre more than 0.9 r above it) or outside
//   the box; overlap bounded, 5 % of r (the second falls ~5 m along the flank: its normal
//   impact on the floor at v sin 20 deg ~ 3.4 m/s gives v sqrt(m/(2 emod)) = 3.8 %).
TEST(HardCases, RestsOnOrRollsOffASharpCrest) {
  const double mu_r = 0.1, r = 0.5, t20 = std::tan(20.0 * kPi / 180.0), H = 5.5;
  Walls w;
  // Floor at y = 0, crests of height H at x = -4 and x = 4.
  w.add_polyline({-8.0, -8.0, -4.0 - H * t20, -4.0, -4.0 + H * t20, 4.0 - H * t20, 4.0,
                  4.0 + H * t20, 8.0, 8.0},
                 {10.0, 0.0, 0.0, H, 0.0, 0.0, H, 0.0, 0.0, 10.0});
  Material m = field_material(0.2);
  m.rr_fric = mu_r;
  const double mass = disk_mass(m.density, r);
  const double d_static = mass * kG / (2.0 * m.emod);  // kn = 2 emod on a wall
  Particles p;
  for (const auto& [xc, e] : {std::pair{-4.0, 0.4 * mu_r * r}, std::pair{4.0, 2.0 * mu_r * r}}) {
    const double phi = std::asin(e / (r - d_static));
    p.add(xc + e, H + (r - d_static) * std::cos(phi), r, m.density);
  }
  Simulation sim(p, w, table_of(m), Settings{});
  const double x_hold0 = p.x[0], y_hold0 = p.y[0];
  double worst = 0.0, lowest = 1e9;
  for (int k = 0; k < 100 && sim.time() < 10.0; ++k) {
    sim.run(static_cast<std::uint64_t>(0.1 / sim.dt()));
    ASSERT_TRUE(state_finite(sim)) << "t = " << sim.time();
    const Particles& q = sim.particles();
    worst = std::max(worst, max_wall_overlap_ratio(q, sim.walls()));
    for (std::size_t i = 0; i < q.size(); ++i) {
      ASSERT_GT(q.x[i], -8.0 + 0.9 * r);
      ASSERT_LT(q.x[i], 8.0 - 0.9 * r);
      lowest = std::min(lowest, (q.y[i] - terrain_height(sim.walls(), q.x[i])) / r);
    }
    if (std::abs(sim.time() - 5.0) < 0.05) {
      const std::size_t a = index_of(sim, 0);
      EXPECT_LT(std::hypot(q.x[a] - x_hold0, q.y[a] - y_hold0), 1e-3 * r) << "the held disk crept";
    }
  }
  const Particles& q = sim.particles();
  const std::size_t a = index_of(sim, 0), b = index_of(sim, 1);
  EXPECT_LT(std::hypot(q.x[a] - x_hold0, q.y[a] - y_hold0), 1e-3 * r) << "the held disk moved";
  EXPECT_GT(q.x[b], 4.0 + H * t20 - 0.1) << "rolled off onto the floor";
  EXPECT_NEAR(q.y[b], r - d_static, 1e-3 * r) << "resting on the floor";
  EXPECT_LT(sim.energy().kinetic(), 1e-6 * mass * kG * H);
  EXPECT_GT(lowest, 0.9);
  EXPECT_LT(worst, 0.05);
  std::printf("[ measured ] held disk moved %.2e r, rolled disk at x = %.2f m, overlap %.4f r\n",
              std::hypot(q.x[a] - x_hold0, q.y[a] - y_hold0) / r, q.x[b], worst);
}

// ---------------------------------------------------------------------------------------
// A packed column at rest for 1e6 steps.

// 24 disks (r = 0.4-0.5 m, field material), 4 wide and 6 high, settled in a 4 m box with
// local damping, which
// is then switched off (as a run does after settling). Settling leaves the column still to
// round-off, so a vibration is added, as a flow coming to rest leaves one: random
// velocities of up to 1 mm/s. Then 1e6 steps (900 s). The contact history must be carried
// across neighbour-list rebuilds and particle re-orderings; to exercise that at rest a
// rebuild is forced every 1e5 steps (invalidate()).
// - No creep: no disk moves more than 1e-4 r = 50 um from where it was. The vibration's
//   amplitude is v/w ~ 1 mm/s / 140 rad/s = 7 um, 1.5e-5 r. A lost or reset shear history at
//   a rebuild lets a frictional contact slip by fs/ks, up to mu fn/ks ~ 0.6 x the normal
//   overlap (~0.3 % of r here); a numerical creep of 1 nm per step would add up to 1 mm.
// - Energy does not grow: kinetic + potential + strain never exceed their value at the
//   start of the quiet phase by more than 5 % of the added kinetic energy (velocity
//   Verlet's energy error is an oscillation of relative size (w dt)^2/4 ~ 1 %, not a drift;
//   the dashpots and friction can only take energy away; no work is done), and the ledger
//   closes within ledger_tolerance().
TEST(HardCases, PackedColumnDoesNotCreepOverAMillionSteps) {
  const Material m = field_material();
  Particles p;
  Uniform u{21};
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 4; ++i) p.add(0.5 + 1.0 * i + 0.05 * (j % 2), 0.51 + 1.0 * j, 0.4 + 0.1 * u(), m.density);
  Walls w;
  w.add_polyline({0.0, 0.0, 4.0, 4.0}, {10.0, 0.0, 0.0, 10.0});
  Settings s;
  s.local_damping = 0.7;
  Simulation sim(p, w, table_of(m), s);
  sim.run(20000);
  sim.set_local_damping(0.0);
  sim.run(5000);
  ASSERT_TRUE(state_finite(sim));
  for (std::size_t i = 0; i < p.size(); ++i) {
    sim.particles_mutable().vx[i] = 1e-3 * (2.0 * u() - 1.0) / std::sqrt(2.0);
    sim.particles_mutable().vy[i] = 1e-3 * (2.0 * u() - 1.0) / std::sqrt(2.0);
  }
  std::vector<double> x0(p.size()), y0(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    x0[sim.particles().id[i]] = sim.particles().x[i];
    y0[sim.particles().id[i]] = sim.particles().y[i];
  }
  const Energy e0 = sim.energy();
  const std::uint64_t rebuilds0 = sim.stats().rebuilds;
  double creep = 0.0, growth = -1e300;
  auto measure = [&] {
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      creep = std::max(creep, std::hypot(q.x[i] - x0[q.id[i]], q.y[i] - y0[q.id[i]]) / q.radius[i]);
    growth = std::max(growth, mechanical(sim.energy()) - mechanical(e0));
  };
  for (int k = 0; k < 100; ++k) {  // the vibration decays within the first 1e5 steps
    sim.run(1000);
    measure();
  }
  for (int k = 0; k < 9; ++k) {
    sim.invalidate();
    sim.run(100000);
    ASSERT_TRUE(state_finite(sim));
    measure();
  }
  const Energy e = sim.energy();
  EXPECT_EQ(sim.stats().steps, 25000u + 1000000u);
  EXPECT_GE(sim.stats().rebuilds - rebuilds0, 9u);
  EXPECT_LT(creep, 1e-4);
  EXPECT_LT(growth, 0.05 * e0.kinetic());
  EXPECT_LT(std::abs(e.balance() - e0.balance()), ledger_tolerance(sim, e, m.emod, m.dp_nratio));
  std::printf("[ measured ] creep %.2e r, energy growth %.2e of the added kinetic energy, ledger %.2e "
              "of dissipated (tolerance %.2e), kinetic at the end %.2e of the added; %llu rebuilds\n",
              creep, growth / e0.kinetic(), (e.balance() - e0.balance()) / e.dissipated(),
              ledger_tolerance(sim, e, m.emod, m.dp_nratio) / e.dissipated(), e.kinetic() / e0.kinetic(),
              static_cast<unsigned long long>(sim.stats().rebuilds - rebuilds0));
}

// ---------------------------------------------------------------------------------------
// A cascade of bond failures.

namespace {
struct DropResult {
  bool finite = true, outside = false;
  std::vector<BondBreak> breaks;
  std::size_t bonds = 0, intact = 0;
  double gap = 0.0, tolerance = 0.0;  // ledger [J]
  double released = 0.0;              // [J]
  double dashpot = 0.0;               // [J]
};

// A bonded block of 6 x 8 disks (square lattice of pitch 1.001 m, r = 0.495-0.5 m: the
// spread breaks the lattice's symmetry, which would otherwise break whole rows of identical
// bonds in one step; field material with bonds of pb_emod = emod, pb_ten = 0.5 MPa,
// pb_coh = 0.25 MPa, pb_fa = 10 deg) dropped from `drop` m onto a floor, in a box 8 m wider
// on each side; 5 s in all.
DropResult drop_bonded_block(double drop, double dt_safety) {
  Material m = field_material();
  m.pb_emod = m.emod;
  m.pb_ten = 0.5e6;
  m.pb_coh = 0.25e6;
  m.pb_fa_deg = 10.0;
  const double R = 0.5, pitch = 2.0 * R + 1e-3, margin = 8.0;
  const int nx = 8, ny = 6;
  Particles p;
  Uniform u{99};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) p.add(margin + R + i * pitch, drop + R + j * pitch, R - 0.005 * u(), m.density);
  const double W = nx * pitch + 2.0 * margin;
  Walls w;
  w.add_polyline({0.0, 0.0, W, W}, {20.0, 0.0, 0.0, 20.0});
  Settings s;
  s.dt_safety = dt_safety;
  Simulation sim(p, w, table_of(m), s);
  DropResult res;
  res.bonds = sim.install_bonds(0.02);  // gaps are 0.001-0.011 m
  const Energy e0 = sim.energy();
  while (sim.time() < 5.0) {
    sim.run(100);
    if (!(res.finite = state_finite(sim))) return res;
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      res.outside |= q.y[i] < 0.8 * R || q.x[i] < 0.8 * R || q.x[i] > W - 0.8 * R;
  }
  const Energy e = sim.energy();
  res.breaks = sim.bond_breaks();
  res.intact = sim.bonds().size();
  res.gap = e.balance() - e0.balance();
  res.released = e.released_bond_breakage;
  res.dashpot = e.dissipated_dashpot;
  res.tolerance = ledger_tolerance(sim, e, m.emod, m.dp_nratio) + 0.01 * e.released_bond_breakage;
  return res;
}
}  // namespace

// A bonded block (6 x 8 disks, 6 m high) falls 5 m onto a rigid floor and shatters; the
// same block dropped 0.5 m is the reference.
// - Bonds break in sequence: at least 10, at no fewer than 5 distinct times; bond_breaks()
//   holds exactly the bonds that are gone, in time order; none breaks from 0.5 m (a tenth of
//   the impact energy).
// - The first break is in the lower half of the block, where it meets the floor: the impact
//   stress rho c v = 1570 kg/m^3 x 113 m/s x 9.9 m/s = 1.8 MPa starts there and exceeds the
//   bonds' strength (0.5 MPa).
// - No NaN; no disk under the floor or beyond the box.
// - The ledger closes within ledger_tolerance() plus 1 % of the energy the bonds released,
//   and its gap halves with the step (ratio 1.5-3: first order, not a leak; looser than the
//   1.6-2.4 of HardCases.TenToOneSizeRatioSettles because the shattering is chaotic and the
//   two runs break different bonds, 32 and 24). Measured: 3.3 % of the dashpots' dissipation
//   at the default step. Breaking a bond also costs first-order energy: the force of its
//   last state is never applied (without dashpots the gap was 20 % of the energy released).
TEST(HardCases, CascadeOfBondFailuresKeepsTheLedger) {
  const DropResult high = drop_bonded_block(5.0, 0.5), fine = drop_bonded_block(5.0, 0.25),
                   low = drop_bonded_block(0.5, 0.5);
  for (const DropResult* r : {&high, &fine, &low}) {
    ASSERT_TRUE(r->finite);
    EXPECT_FALSE(r->outside);
    EXPECT_EQ(r->bonds, 7u * 6u + 8u * 5u);
    EXPECT_EQ(r->breaks.size() + r->intact, r->bonds);
    EXPECT_LT(std::abs(r->gap), r->tolerance);
  }
  EXPECT_GT(high.gap / fine.gap, 1.5);
  EXPECT_LT(high.gap / fine.gap, 3.0);
  const auto& breaks = high.breaks;
  EXPECT_GE(breaks.size(), 10u);
  EXPECT_EQ(low.breaks.size(), 0u);
  int distinct = 0, tension = 0;
  for (std::size_t k = 0; k < breaks.size(); ++k) {
    if (k > 0) {
      EXPECT_GE(breaks[k].time_s, breaks[k - 1].time_s);
    }
    distinct += k == 0 || breaks[k].time_s > breaks[k - 1].time_s;
    tension += breaks[k].mode == static_cast<std::uint8_t>(bond::Failure::Tension);
  }
  EXPECT_GE(distinct, 5);
  ASSERT_FALSE(breaks.empty());
  EXPECT_LT(breaks[0].y, 3.0);
  std::printf("[ measured ] from 5 m: %zu of %zu bonds broke (%d in tension) at %d distinct times "
              "(%.3f-%.3f s), first at y = %.2f m; from 0.5 m: %zu; ledger gap %.3g J (tolerance %.3g J, "
              "released %.3g J, dashpots %.3g J), %.3g J at half the step\n",
              breaks.size(), high.bonds, tension, distinct, breaks.front().time_s, breaks.back().time_s,
              breaks[0].y, low.breaks.size(), high.gap, high.tolerance, high.released, high.dashpot, fine.gap);
}

// ---------------------------------------------------------------------------------------
// Debris against a vertical cliff.

// A block of 24 loose disks (r = 0.4-0.5 m, field material with rolling resistance 0.05)
// runs along a floor at 15 m/s into a vertical cliff 12 m high and piles up against it.
// - Never through the cliff, under the floor or out of the box: every centre stays at
//   least 0.7 r inside.
// - Overlap bounded, 30 % of r. A single disk stopped by the cliff: v sqrt(m/kn) =
//   15 m/s x sqrt(rho pi/(2 emod)) r = 17 % of r (undamped; the dashpot lowers it to
//   0.76 x that, see HardCases.FastParticleNeverPassesThroughAThinWall). The disks behind
//   arrive as the first contact unloads, each row stopped by the one before, so the
//   force chain carries little more than one disk's impact at a time (measured 18.5 %), not
//   the block's (all 24 at once would give sqrt(24) x 17 % = 83 %).
// - Comes to rest (kinetic energy below 1e-6 of its initial value) within 15 s; the ledger
//   closes within ledger_tolerance().
TEST(HardCases, DebrisAgainstAVerticalCliff) {
  Material m = field_material(0.2);
  m.rr_fric = 0.05;
  Walls w;
  const double cliff = 20.0, H = 12.0;
  w.add_polyline({-12.0, -12.0, cliff, cliff}, {10.0, 0.0, 0.0, H});
  Particles p;
  Uniform u{17};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 6; ++i) {
      const double r = 0.4 + 0.1 * u();
      p.add(-9.0 + 1.0 * i + 0.05 * (j % 2), 0.5 + 1.0 * j + (r < 0.5 && j == 0 ? r - 0.5 : 0.0) + 1e-3, r,
            m.density);
      p.vx.back() = 15.0;
    }
  Simulation sim(p, w, table_of(m), Settings{});
  const Energy e0 = sim.energy();
  double worst = 0.0, closest = 1e9;
  double t_rest = std::numeric_limits<double>::infinity();
  while (sim.time() < 15.0) {
    sim.run(50);
    ASSERT_TRUE(state_finite(sim)) << "t = " << sim.time();
    const Particles& q = sim.particles();
    worst = std::max({worst, max_pair_overlap_ratio(q), max_wall_overlap_ratio(q, sim.walls())});
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double r = q.radius[i];
      closest = std::min({closest, (cliff - q.x[i]) / r, q.y[i] / r, (q.x[i] + 12.0) / r});
    }
    if (sim.energy().kinetic() < 1e-6 * e0.kinetic()) {
      t_rest = sim.time();
      break;
    }
  }
  const Energy e = sim.energy();
  EXPECT_GT(closest, 0.7);
  EXPECT_LT(worst, 0.30);
  EXPECT_LT(t_rest, 15.0);
  ASSERT_GT(e.dissipated(), 0.0);
  EXPECT_LT(std::abs(e.balance() - e0.balance()), ledger_tolerance(sim, e, m.emod, m.dp_nratio));
  double x_front = -1e9;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) x_front = std::max(x_front, sim.particles().x[i]);
  std::printf("[ measured ] rest at %.2f s, overlap %.4f r, closest %.3f r, front at %.2f m, "
              "ledger %.2e of dissipated\n", t_rest, worst, closest, x_front,
              (e.balance() - e0.balance()) / e.dissipated());
}

// ---------------------------------------------------------------------------------------
// A nearly flat runout zone where the flow must stop.

namespace {
constexpr double kRunoutSlopeDeg = 2.0;

// A 2 degree plane (downhill to +x) 200 m long with end walls; a disk of radius r there,
// centre x along the slope and resting on it with its static overlap.
Walls runout_plane() {
  const double s = std::tan(kRunoutSlopeDeg * kPi / 180.0);
  Walls w;
  w.add_polyline({0.0, 0.0, 200.0, 200.0}, {20.0, 0.0, -200.0 * s, 20.0});
  return w;
}
double plane_height(double x) { return -x * std::tan(kRunoutSlopeDeg * kPi / 180.0); }
}  // namespace

// A single disk rolling down the 2 degree plane at 5 m/s. Rolling resistance (eqs. 6-7) with
// mu_r = 0.1 > tan 2 deg = 0.035 must stop it: rolling without slip,
//   a = -g (mu_r cos(theta) - sin(theta)) / (1 + I/(m r^2)) = -0.425 m/s^2 (disk: I = m r^2/2),
// so it stops after v0^2/(2|a|) = 29.4 m and v0/|a| = 11.8 s, within 0.5 % (the moment
// saturates within a few steps; the lever arm is r less half the overlap, 3e-4 r). Friction
// (0.3) holds the contact in rolling: it needs |F_t| = m(|a|/2 + mu_r g cos) = 0.19 m g.
// Once stopped it stays: mu_r > tan(theta), moved less than 1 mm over the next 10 s.
// Without rolling resistance the same disk never stops: it accelerates at
// (2/3) g sin(theta) = 0.228 m/s^2, within 1 %.
TEST(HardCases, NearlyFlatRunoutStopsARollingDisk) {
  const double r = 0.5, v0 = 5.0, th = kRunoutSlopeDeg * kPi / 180.0, mu_r = 0.1;
  auto make = [&](double rr) {
    Material m = field_material(0.2);
    m.rr_fric = rr;
    const double d = disk_mass(m.density, r) * kG * std::cos(th) / (2.0 * m.emod);
    Particles p;
    const double x0 = 10.0;
    p.add(x0 + (r - d) * std::sin(th), plane_height(x0) + (r - d) * std::cos(th), r, m.density);
    p.vx[0] = v0 * std::cos(th);
    p.vy[0] = -v0 * std::sin(th);
    p.omega[0] = -v0 / r;
    return Simulation(p, runout_plane(), table_of(m), Settings{});
  };
  Simulation sim = make(mu_r);
  const double a = kG * (mu_r * std::cos(th) - std::sin(th)) / 1.5;
  const double x0 = sim.particles().x[0], y0 = sim.particles().y[0];
  // Stopped: the speed along the slope changes sign (or reaches 0).
  double t_stop = -1.0;
  while (sim.time() < 30.0) {
    sim.step();
    const Particles& q = sim.particles();
    if (q.vx[0] * std::cos(th) - q.vy[0] * std::sin(th) <= 0.0) {
      t_stop = sim.time();
      break;
    }
  }
  ASSERT_TRUE(state_finite(sim));
  const double dist = std::hypot(sim.particles().x[0] - x0, sim.particles().y[0] - y0);
  EXPECT_NEAR(t_stop, v0 / a, 0.005 * v0 / a);
  EXPECT_NEAR(dist, v0 * v0 / (2.0 * a), 0.005 * v0 * v0 / (2.0 * a));
  const double xs = sim.particles().x[0], ys = sim.particles().y[0];
  sim.run(static_cast<std::uint64_t>(10.0 / sim.dt()));
  EXPECT_LT(std::hypot(sim.particles().x[0] - xs, sim.particles().y[0] - ys), 1e-3) << "stays stopped";
  EXPECT_GT(sim.particles().y[0] - plane_height(sim.particles().x[0]), 0.99 * r / std::cos(th));

  Simulation free_roll = make(0.0);
  free_roll.run(static_cast<std::uint64_t>(5.0 / free_roll.dt()));
  const Particles& q = free_roll.particles();
  const double v = q.vx[0] * std::cos(th) - q.vy[0] * std::sin(th);
  const double a_free = 2.0 / 3.0 * kG * std::sin(th);
  EXPECT_NEAR(v, v0 + a_free * free_roll.time(), 0.01 * a_free * free_roll.time());
  std::printf("[ measured ] stopped after %.3f s and %.3f m (theory %.3f s, %.3f m); "
              "without rolling resistance %.4f m/s after %.2f s (theory %.4f)\n",
              t_stop, dist, v0 / a, v0 * v0 / (2.0 * a), v, free_roll.time(), v0 + a_free * free_roll.time());
}

// A group of 24 disks (3 layers, r = 0.4-0.5 m) sliding down the 2 degree plane at 5 m/s
// without spin: friction turns sliding into rolling, and rolling resistance (mu_r = 0.1
// against the wall, the smaller moment arm r1 r2/(r1 + r2) between disks) must bring it to
// rest in finite time.
// - At rest (kinetic energy below 1e-6 of the initial) within 3 x the single disk's stopping
//   time (35 s): the group dissipates more (sliding before rolling, collisions, dashpots).
// - The front has run no farther than 2 x the single disk's 29 m (a disk pushed by those
//   behind can run farther than alone, but the group's energy is the same per mass and it
//   loses it faster).
// - No NaN; nobody under the plane (centre more than 0.9 r above it) or out of the domain;
//   overlap below 10 % of r (the static load of the two layers above, ~20 kN, over
//   kn = emod = 20 MN/m is 0.2 % of r; the layers start 7-30 cm apart and settle onto each
//   other at under 2.5 m/s: v sqrt(rho pi (r1 + r2)/(2 emod r)) < 4.5 %). The ledger closes
//   within ledger_tolerance().
TEST(HardCases, NearlyFlatRunoutStopsAGroup) {
  const double th = kRunoutSlopeDeg * kPi / 180.0, v0 = 5.0;
  Material m = field_material(0.2);
  m.rr_fric = 0.1;
  Particles p;
  Uniform u{23};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 8; ++i) {
      const double r = 0.4 + 0.1 * u();
      const double x = 10.0 + 1.01 * i + 0.5 * (j % 2);
      p.add(x, plane_height(x) + 0.501 + 0.95 * j, r, m.density);
      p.vx.back() = v0 * std::cos(th);
      p.vy.back() = -v0 * std::sin(th);
    }
  const Walls w = runout_plane();
  Simulation sim(p, w, table_of(m), Settings{});
  const Energy e0 = sim.energy();
  const double a_single = kG * (m.rr_fric * std::cos(th) - std::sin(th)) / 1.5;
  const double t_single = v0 / a_single, s_single = v0 * v0 / (2.0 * a_single);
  double worst = 0.0, lowest = 1e9, x_front0 = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i) x_front0 = std::max(x_front0, p.x[i]);
  double t_rest = std::numeric_limits<double>::infinity();
  while (sim.time() < 3.0 * t_single) {
    sim.run(200);
    ASSERT_TRUE(state_finite(sim)) << "t = " << sim.time();
    const Particles& q = sim.particles();
    worst = std::max({worst, max_pair_overlap_ratio(q), max_wall_overlap_ratio(q, sim.walls())});
    for (std::size_t i = 0; i < q.size(); ++i) {
      lowest = std::min(lowest, (q.y[i] - plane_height(q.x[i])) * std::cos(th) / q.radius[i]);
      ASSERT_GT(q.x[i], 0.0);
      ASSERT_LT(q.x[i], 200.0);
    }
    if (sim.energy().kinetic() < 1e-6 * e0.kinetic()) {
      t_rest = sim.time();
      break;
    }
  }
  double x_front = -1e9;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) x_front = std::max(x_front, sim.particles().x[i]);
  const Energy e = sim.energy();
  EXPECT_LT(t_rest, 3.0 * t_single);
  EXPECT_LT((x_front - x_front0) / std::cos(th), 2.0 * s_single);
  EXPECT_GT(lowest, 0.9);
  EXPECT_LT(worst, 0.10);
  EXPECT_LT(std::abs(e.balance() - e0.balance()), ledger_tolerance(sim, e, m.emod, m.dp_nratio));
  std::printf("[ measured ] group at rest after %.2f s (single disk %.2f s), front ran %.2f m "
              "(single %.2f m), overlap %.4f r, lowest %.3f r, ledger %.2e of dissipated\n",
              t_rest, t_single, (x_front - x_front0) / std::cos(th), s_single, worst, lowest,
              (e.balance() - e0.balance()) / e.dissipated());
}
