// Anchored disks (Simulation::anchor()): fixed disks that never move, whose contacts and
// bonds with each other the kernel leaves out. Neither disk of such a pair can move, so
// leaving it out must change nothing that moves: the same bits for every free disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

constexpr int kBed = 80;  // anchored disks

Material bonded(double rr_fric) {
  Material m = linear_material(1e8, 0.5, 0.2);
  m.rr_fric = rr_fric;
  m.pb_emod = 1e8;
  m.pb_kratio = 2.0;
  m.pb_ten = 2e4;
  m.pb_coh = 2e4;
  m.pb_fa_deg = 30.0;
  return m;
}

// A bed of kBed disks in a row, each overlapping the next by 1 mm (so that they press on
// each other), fixed, on a floor; above it nx x ny disks of random radii, falling. Ids
// 0 .. kBed - 1 are the bed.
Particles bed_and_block(int nx, int ny, const Material& m) {
  Particles p;
  const double r = 0.5;
  for (int k = 0; k < kBed; ++k) {
    p.add(r + k * (2.0 * r - 1e-3), r, r, m.density);
    p.fix(p.size() - 1);
  }
  SplitMix64 u{7};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      p.add(1.0 + 1.0 * i, 1.6 + 1.0 * j, 0.3 + 0.15 * u(), m.density);
      p.vx.back() = 0.2 * (u() - 0.5);
    }
  return p;
}

Walls box(double width) {
  Walls w;
  w.add_polyline({0.0, 0.0, width, width}, {60.0, 0.0, 0.0, 60.0});
  return w;
}

std::vector<std::uint32_t> bed_ids() {
  std::vector<std::uint32_t> ids;
  for (int k = 0; k < kBed; ++k) ids.push_back(static_cast<std::uint32_t>(k));
  return ids;
}

// The free disks' state, in id order.
std::vector<double> free_state(const Simulation& sim) {
  const Particles& p = sim.particles();
  std::vector<double> s(5 * p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] < static_cast<std::uint32_t>(kBed)) continue;
    const std::size_t k = 5 * p.id[i];
    s[k] = p.x[i];
    s[k + 1] = p.y[i];
    s[k + 2] = p.vx[i];
    s[k + 3] = p.vy[i];
    s[k + 4] = p.omega[i];
  }
  return s;
}

// The largest difference between two free states [m, m/s, rad/s].
double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

}  // namespace

// With the bed anchored, the free disks move as with the bed merely fixed. The pairs and
// bonds left out join two disks that cannot move, and the pair pass gives such a pair no
// force anyway; the pairs left in keep their order, so each free disk's forces are the same
// sums in the same order. Bit for bit, but for one thing: the free disks first differed by
// one ulp in the force of a disk whose two pairs sat at other places in the list, and built
// with -ffp-contract=off this scene's free disks came out identical to the last bit in both
// stages (measured). So the compiled pair loop fuses multiply-adds differently at different
// places in the list (its vector and scalar paths, likely; not traced further). So the
// bounds are on round-off, which the flow amplifies chaotically: after the settling stage
// (3000 steps, 0.9 s) the largest difference (m, m/s or rad/s) was 3.6e-15 without and
// 2.6e-11 with rolling resistance, bound 1e-9; after 500 steps of the breaking stage
// 1.3e-10 and 3.3e-11, bound 1e-6. A force left out that should not be, say a free disk's
// contact with the bed, would leave that disk's weight unbalanced: g t^2 / 2 is metres in
// 0.9 s. Same bond breaks; the bed's own pairs and bonds are the difference in the lists,
// not in the contact count (which leaves out pairs of two fixed disks either way).
TEST(Anchor, FreeDisksMoveAsWithTheBedMerelyFixed) {
  for (const double rr : {0.0, 0.1}) {
    Settings s;
    s.local_damping = 0.3;
    const Material m = bonded(rr);
    Simulation a(bed_and_block(40, 8, m), box(kBed * 1.0), table_of(m), s);
    Simulation b = a;
    a.anchor(bed_ids());
    ASSERT_EQ(a.anchored_count(), static_cast<std::size_t>(kBed));
    ASSERT_EQ(b.anchored_count(), 0u);
    EXPECT_EQ(b.pairs().size() - a.pairs().size(), static_cast<std::size_t>(kBed - 1));
    for (Simulation* x : {&a, &b}) x->run(3000);
    const double settled = max_difference(free_state(a), free_state(b));
    EXPECT_LT(settled, 1e-9) << "rr_fric " << rr;
    EXPECT_EQ(a.contact_count(), b.contact_count());
    EXPECT_EQ(b.pairs().size() - a.pairs().size(), static_cast<std::size_t>(kBed - 1));
    EXPECT_EQ(a.stats().pair_chunk_blocks, b.stats().pair_chunk_blocks);
    for (Simulation* x : {&a, &b}) {
      x->install_bonds(0.05);
      x->set_local_damping(0.0);
      x->set_gravity(3.0, -9.81);  // tilted: the block shears over the bed
      x->scale_bond_strength(0.2);
    }
    EXPECT_EQ(b.bonds().size() - a.bonds().size(), static_cast<std::size_t>(kBed - 1));
    for (Simulation* x : {&a, &b}) x->run(500);
    EXPECT_GT(a.bond_breaks().size(), 10u) << "the scene is meant to break bonds";
    EXPECT_EQ(a.bond_breaks().size(), b.bond_breaks().size());
    const double broken = max_difference(free_state(a), free_state(b));
    EXPECT_LT(broken, 1e-6) << "rr_fric " << rr;
    std::printf("[ measured ] rr_fric %g: largest difference %.2g after settling, %.2g after breaking (%zu breaks, %.3g s)\n",
                rr, settled, broken, a.bond_breaks().size(), 500 * a.dt());
  }
}

// anchor() on a scene already bonded removes the bonds between two anchored disks and
// filters the list in place; a checkpoint keeps the anchored set.
TEST(Anchor, LaterAnchoringDropsTheBedsOwnBondsAndPairs) {
  Settings s;
  s.local_damping = 0.3;
  const Material m = bonded(0.0);
  Simulation sim(bed_and_block(10, 2, m), box(kBed * 1.0), table_of(m), s);
  sim.run(500);
  sim.install_bonds(0.05);
  const std::size_t bonds = sim.bonds().size(), pairs = sim.pairs().size();
  sim.anchor(bed_ids());
  EXPECT_EQ(bonds - sim.bonds().size(), static_cast<std::size_t>(kBed - 1));
  EXPECT_EQ(pairs - sim.pairs().size(), static_cast<std::size_t>(kBed - 1));
  sim.run(500);  // the next builds keep them out
  std::size_t bed_pairs = 0;
  const PairList& l = sim.pairs();
  const Particles& p = sim.particles();
  for (std::size_t q = 0; q < l.size(); ++q)
    bed_pairs += p.id[l.i[q]] < static_cast<std::uint32_t>(kBed) && p.id[l.j[q]] < static_cast<std::uint32_t>(kBed);
  EXPECT_EQ(bed_pairs, 0u);
  EXPECT_GE(sim.stats().rebuilds, 2u);
}

// While the walls stand still, a fixed disk feels none (particle_range() skips it), so an
// anchored one gets no wall candidates at all; once a wall moves, the next list gives them
// back, and the wall feels the bed as it does merely fixed. The bed alone, each disk 1 mm
// into the floor, the floor then sliding at 0.2 m/s: the floor's force is the same to the
// last bit (the bed's pairs, left out when anchored, carry no force between two fixed disks
// either way), and not zero.
TEST(Anchor, AnchoredDisksFeelTheWallsOnceTheyMove) {
  const Material m = bonded(0.0);
  Particles bed;
  for (int k = 0; k < kBed; ++k) {
    bed.add(0.5 + k * 1.0, 0.5 - 1e-3, 0.5, m.density);
    bed.fix(bed.size() - 1);
  }
  Settings s;
  s.dt = 1e-4;
  Simulation a(bed, box(kBed * 1.0), table_of(m), s);
  Simulation b = a;
  a.anchor(bed_ids());
  for (Simulation* x : {&a, &b}) x->run(10);
  EXPECT_EQ(a.wall_contacts().size(), 0u) << "anchored: no wall candidates while the walls stand still";
  EXPECT_GE(b.wall_contacts().size(), static_cast<std::size_t>(kBed));
  for (Simulation* x : {&a, &b}) {
    x->set_wall_velocity(0, 0.2, 0.0);
    x->run(10);
  }
  EXPECT_GE(a.wall_contacts().size(), static_cast<std::size_t>(kBed));
  double afx = 0.0, afy = 0.0, bfx = 0.0, bfy = 0.0;
  a.wall_force(0, afx, afy);
  b.wall_force(0, bfx, bfy);
  EXPECT_LT(afy, 0.0) << "the bed presses on the floor";
  EXPECT_EQ(afx, bfx);
  EXPECT_EQ(afy, bfy);
  EXPECT_EQ(a.contact_count(), b.contact_count());
}

// Bad input: an unknown id, a free disk, a fixed disk that moves; and a bed disk set moving
// after it was anchored is refused at the next list build. Each message names the disk.
TEST(Anchor, RefusesDisksThatAreNotFixedAndAtRest) {
  Settings s;
  const Material m = bonded(0.0);
  Simulation sim(bed_and_block(4, 1, m), box(kBed * 1.0), table_of(m), s);
  auto message = [&](const std::vector<std::uint32_t>& ids) -> std::string {
    try {
      sim.anchor(ids);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({100000}).find("no disk has id 100000"), std::string::npos);
  const std::string free = message({static_cast<std::uint32_t>(kBed)});  // the first free disk
  EXPECT_NE(free.find("disk id " + std::to_string(kBed) + " is anchored but not fixed"), std::string::npos) << free;
  EXPECT_EQ(sim.anchored_count(), 0u) << "a refused call anchors nothing";
  sim.anchor(bed_ids());
  EXPECT_EQ(sim.anchored_count(), static_cast<std::size_t>(kBed));
  Particles& p = sim.particles_mutable();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == 3) p.vx[i] = 0.1;
  sim.invalidate();
  try {
    sim.step();
    ADD_FAILURE() << "a moving anchored disk was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disk id 3 is anchored but not fixed and at rest"), std::string::npos)
        << e.what();
  }
}
