// A simulation's state visited out and back in continues bit for bit: the basis of exact
// checkpoints and `runout run --resume` (app/run/checkpoint.*).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "core/state_visitor.hpp"
#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

// Keeps every item in memory, by name.
class MemoryState final : public StateVisitor {
 public:
  bool load = false;
  [[nodiscard]] bool loading() const override { return load; }
  void item(const char* n, std::vector<double>& v) override { io(d_, n, v); }
  void item(const char* n, std::vector<std::uint64_t>& v) override { io(u64_, n, v); }
  void item(const char* n, std::vector<std::uint32_t>& v) override { io(u32_, n, v); }
  void item(const char* n, std::vector<std::int32_t>& v) override { io(i32_, n, v); }
  void item(const char* n, std::vector<std::uint16_t>& v) override { io(u16_, n, v); }
  void item(const char* n, std::vector<std::uint8_t>& v) override { io(u8_, n, v); }
  [[nodiscard]] std::size_t count() const {
    return d_.size() + u64_.size() + u32_.size() + i32_.size() + u16_.size() + u8_.size();
  }

 private:
  template <class T>
  void io(std::map<std::string, std::vector<T>>& m, const char* n, std::vector<T>& v) {
    if (load) v = m.at(n);
    else m[n] = v;
  }
  std::map<std::string, std::vector<double>> d_;
  std::map<std::string, std::vector<std::uint64_t>> u64_;
  std::map<std::string, std::vector<std::uint32_t>> u32_;
  std::map<std::string, std::vector<std::int32_t>> i32_;
  std::map<std::string, std::vector<std::uint16_t>> u16_;
  std::map<std::string, std::vector<std::uint8_t>> u8_;
};

// A bonded, rolling-resistant pile collapsing down a slope with a moving wall: every part
// of the state (pair and wall history, bonds and breaks, moving walls, pore water,
// re-ordering) is live.
// With anchored_row, the bottom row is fixed and anchored (Simulation::anchor()).
Simulation collapse_scene(bool anchored_row = false) {
  Material mat = linear_material(1e7, 0.4, 0.2, 1570.0);
  mat.rr_fric = 0.05;
  mat.pb_emod = 1e7;
  mat.pb_ten = 2e4;
  mat.pb_coh = 1e4;
  mat.pb_fa_deg = 10.0;
  Particles p;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 20; ++i)
      p.add(0.5 + i + 0.1 * (j % 2), 0.5 + j, 0.4 + 0.1 * ((i * 7 + j * 3) % 5) / 4.0, 1570.0);
  std::vector<std::uint32_t> row;
  if (anchored_row)
    for (int i = 0; i < 20; ++i) {
      p.fix(static_cast<std::size_t>(i));
      row.push_back(static_cast<std::uint32_t>(i));
    }
  Walls w;
  w.add_polyline({0.0, 0.0, 100.0}, {30.0, 0.0, 0.0});
  w.add_segment(21.0, 0.0, 21.0, 3.0);  // a gate that is pulled away
  Settings s;
  s.dt = 2e-4;
  s.skin = 0.2;
  Simulation sim(p, w, table_of(mat), s);
  sim.anchor(row);
  sim.install_bonds(0.15);
  sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
  sim.set_wall_velocity(1, 0.0, 2.0);
  PoreWater water;  // a water table through the pile, with slope-parallel seepage and drag
  water.surface_x_m = {0.0, 40.0};
  water.surface_y_m = {6.0, 4.0};
  water.drag_kg_m3_s = 50.0;
  sim.set_pore_water(water);
  return sim;
}

}  // namespace

TEST(State, RestoredSimulationContinuesBitForBit) {
  Simulation a = collapse_scene();
  a.run(1200);
  ASSERT_FALSE(a.bond_breaks().empty()) << "the scene should break bonds before the checkpoint";
  MemoryState saved;
  a.visit_state(saved);
  EXPECT_GT(saved.count(), 60u);
  a.run(800);

  Simulation b = collapse_scene();  // the same scene, then the saved state
  saved.load = true;
  b.visit_state(saved);
  b.run(800);

  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.particles().id, b.particles().id);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().y, b.particles().y);
  EXPECT_EQ(a.particles().omega, b.particles().omega);
  EXPECT_EQ(a.bonds().size(), b.bonds().size());
  EXPECT_EQ(a.bond_breaks().size(), b.bond_breaks().size());
  EXPECT_EQ(a.stats().rebuilds, b.stats().rebuilds);
  const Energy ea = a.energy(), eb = b.energy();
  EXPECT_EQ(ea.balance(), eb.balance());
  EXPECT_EQ(ea.dissipated(), eb.dissipated());
}

// The anchored set is part of the state: restored into a scene built without it, the run
// continues bit for bit, and the list builds keep leaving the anchored pairs out.
TEST(State, RestoredAnchoredSimulationContinuesBitForBit) {
  Simulation a = collapse_scene(true);
  ASSERT_EQ(a.anchored_count(), 20u);
  a.run(1200);
  MemoryState saved;
  a.visit_state(saved);
  a.run(800);

  Simulation b = collapse_scene(false);
  saved.load = true;
  b.visit_state(saved);
  EXPECT_EQ(b.anchored_count(), 20u);
  b.run(800);
  EXPECT_GT(a.stats().rebuilds, 1u);
  EXPECT_EQ(a.stats().rebuilds, b.stats().rebuilds);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().y, b.particles().y);
  EXPECT_EQ(a.pairs().size(), b.pairs().size());
  EXPECT_EQ(a.bonds().size(), b.bonds().size());
}

// Sleeping (core/sleep.cpp): a pile that settles and partly sleeps, saved while disks sleep,
// then struck by a falling disk that wakes it. The restored run continues bit for bit (the
// sleep states, rest counters, skip flags and wall-reaction cache are part of the state).
TEST(State, RestoredSleepingSimulationContinuesBitForBit) {
  auto scene = [] {
    Material mat = linear_material(2e7, 0.3, 0.2, 1570.0);
    Particles p;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) p.add(0.55 + i + 0.05 * (j % 2), 0.51 + j, 0.4 + 0.02 * ((i * 7 + j * 3) % 5), 1570.0);
    p.add(2.3, 200.0, 0.45, 1570.0);  // falls 195 m: strikes after about 6.3 s
    Walls w;
    w.add_polyline({0.0, 0.0, 6.2, 6.2}, {210.0, 0.0, 0.0, 210.0});
    Settings s;
    s.local_damping = 0.5;  // the stacked columns collapse and settle within about 5.5 s
    s.sleep.enabled = true;
    s.sleep.speed_m_s = 0.05;  // loose, so that disks sleep soon after
    s.sleep.steps = 50;
    return Simulation(p, w, table_of(mat), s);
  };
  Simulation a = scene();
  a.run(6500);
  ASSERT_GT(a.sleeping_count(), 0u) << "disks should sleep before the checkpoint";
  MemoryState saved;
  a.visit_state(saved);
  a.run(3000);
  EXPECT_GT(a.stats().woke, 0u);

  Simulation b = scene();
  saved.load = true;
  b.visit_state(saved);
  b.run(3000);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().y, b.particles().y);
  EXPECT_EQ(a.particles().vx, b.particles().vx);
  EXPECT_EQ(a.sleeping_count(), b.sleeping_count());
  EXPECT_EQ(a.stats().woke, b.stats().woke);
  EXPECT_EQ(a.energy().balance(), b.energy().balance());
}
