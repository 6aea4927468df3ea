// Same inputs give the same numbers; the thread count and the spatial re-ordering of
// particles do not change the dynamics (the first bit for bit, the second to round-off).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {
struct Final {
  std::vector<double> x, y;  // by particle id
  double time = 0.0;         // simulated [s]
  std::int64_t chunk_blocks = 0;  // pair blocks per chunk of the pair pass at the end
  std::size_t pair_blocks = 0;    // blocks of Simulation::kBlock pairs
};

// Positions by id and the pair pass's chunking at the end; restores the thread count.
Final final_of(const Simulation& sim) {
  Final f;
  f.chunk_blocks = sim.stats().pair_chunk_blocks;
  f.time = sim.time();
  f.pair_blocks = (sim.pairs().size() + Simulation::kBlock - 1) / Simulation::kBlock;
  f.x.resize(sim.particles().size());
  f.y.resize(sim.particles().size());
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    f.x[sim.particles().id[i]] = sim.particles().x[i];
    f.y[sim.particles().id[i]] = sim.particles().y[i];
  }
  omp_set_num_threads(omp_get_num_procs());
  return f;
}

Final run_collapse(int threads, int reorder_every, ContactLaw law) {
  omp_set_num_threads(threads);
  Material mat = law == ContactLaw::Linear ? linear_material(1e7, 0.4, 0.2)
                                           : hooke_material(2e7, 1e7, 100.0, 50.0, 0.3);
  mat.rr_fric = 0.05;
  mat.kroll = 1e7;
  Particles p;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 30; ++i)
      p.add(0.5 + i + 0.1 * (j % 2), 0.5 + j, 0.35 + 0.1 * ((i * 7 + j * 3) % 5) / 4.0, 1570.0);
  Walls w;
  w.add_polyline({0.0, 0.0, 200.0}, {40.0, 0.0, 0.0});
  Settings s;
  s.law = law;
  s.dt = 2e-4;
  s.reorder_every = reorder_every;
  s.parallel_min = 0;  // use every thread even for this small scene
  Simulation sim(p, w, table_of(mat), s);
  sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
  sim.run(1500);
  return final_of(sim);
}
}  // namespace

TEST(Determinism, RepeatAndThreadCountGiveIdenticalNumbers) {
  for (ContactLaw law : {ContactLaw::Linear, ContactLaw::Hooke}) {
    const Final a = run_collapse(1, 1, law);
    const Final b = run_collapse(1, 1, law);
    const Final c = run_collapse(2, 1, law);
    // More threads than this machine's 2 cores: preempted threads get fewer chunks in the
    // next steps (Simulation::team_share()), and their drift blocks are taken over by the
    // others (core/team_queue.hpp).
    const Final d = run_collapse(4, 1, law);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.x, c.x) << "result depends on the thread count";
    EXPECT_EQ(a.y, c.y);
    EXPECT_EQ(a.x, d.x) << "result depends on who runs which chunk";
    EXPECT_EQ(a.y, d.y);
  }
}

// A dense block of 2400 touching disks (rows 0.99 diameters apart: 1 % overlap) slumping
// under tilted gravity, 300 steps. In cell order, the pair pass runs chunks of pairs in
// parallel (a share of them per thread, the disks at the share boundaries handed from one
// thread to the other, the drift in the same region); with the particles stored in a
// scrambled order and never re-ordered, the partners of a row spread over the whole block,
// and only chunks as large as half the list keep the parities apart (two chunks: one
// thread). Either way the thread count changes nothing, bit for bit.
// One step at a time (one_by_one), or all in one run(): run() keeps the team's region
// open from one list rebuild to the next (Simulation::pair_pass<.., Drift>).
// The block's nx x ny (60 x 40) disks of radius 0.5 m, stored in row order or scrambled.
static Particles dense_block(bool scrambled, int nx = 60, int ny = 40) {
  std::vector<int> order(nx * ny);
  for (int k = 0; k < nx * ny; ++k) order[k] = scrambled ? (k * 1031) % (nx * ny) : k;  // 1031 prime
  Particles p;
  for (int k : order) {
    const int i = k % nx, j = k / nx;
    p.add(0.5 + 0.99 * i + 0.495 * (j % 2), 0.5 + 0.99 * 0.866 * j, 0.5, 1570.0);
  }
  return p;
}

// Its floor.
static Walls dense_floor() {
  Walls w;
  w.add_polyline({0.0, 0.0, 300.0}, {60.0, 0.0, 0.0});
  return w;
}

static Final run_dense(int threads, bool scrambled, bool one_by_one = false) {
  omp_set_num_threads(threads);
  const Material mat = hooke_material(2e7, 1e7, 100.0, 50.0, 0.3);
  const Particles p = dense_block(scrambled);
  const Walls w = dense_floor();
  Settings s;
  s.dt = 2e-4;
  s.law = ContactLaw::Hooke;
  s.reorder_every = scrambled ? 0 : 1;
  s.parallel_min = 0;
  s.max_initial_overlap = 0.05;
  Simulation sim(p, w, table_of(mat), s);
  sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
  if (one_by_one)
    for (int k = 0; k < 300; ++k) sim.step();
  else
    sim.run(300);
  // Every step counted once: 300 sums of dt, each off by at most half an ulp of 0.06 s
  // (2^-58 s), 1.04e-15 s in all.
  EXPECT_NEAR(sim.time(), 300 * 2e-4, 1.05e-15);
  EXPECT_EQ(sim.stats().steps, 300u);
  return final_of(sim);
}

TEST(Determinism, PairChunksGiveTheSameNumbersOnAnyThreadCount) {
  for (const bool scrambled : {false, true}) {
    const Final a = run_dense(1, scrambled);
    const Final c = run_dense(2, scrambled);
    const Final d = run_dense(3, scrambled);  // oversubscribed: chunks change threads
    EXPECT_EQ(a.x, d.x) << "3 threads (scrambled " << scrambled << ")";
    EXPECT_EQ(a.y, d.y);
    if (scrambled) {
      // No parallel chunks: none found, or one chunk per parity.
      EXPECT_TRUE(c.chunk_blocks == 0 || c.pair_blocks <= 2 * static_cast<std::size_t>(c.chunk_blocks))
          << c.chunk_blocks << " blocks per chunk of " << c.pair_blocks;
    } else {
      EXPECT_GT(c.chunk_blocks, 0);  // parallel, with at least two chunks of one parity
      EXPECT_GE(c.pair_blocks, 3 * static_cast<std::size_t>(c.chunk_blocks));
    }
    EXPECT_EQ(a.x, c.x) << "result depends on the thread count (scrambled " << scrambled << ")";
    EXPECT_EQ(a.y, c.y);
    const Final e = run_dense(2, scrambled, true);
    EXPECT_EQ(c.x, e.x) << "run(300) and 300 step()s differ (scrambled " << scrambled << ")";
    EXPECT_EQ(c.y, e.y);
    EXPECT_EQ(c.time, e.time) << "run(300) books another time than 300 step()s";
    std::printf("[ measured ] scrambled %d: %zu pair blocks, %lld blocks per chunk\n", scrambled,
                c.pair_blocks, static_cast<long long>(c.chunk_blocks));
  }
}

// Re-ordering changes the order of force summation only. 1500 steps of a collapsing pile
// amplify round-off chaotically, so the bound is on the bulk: the mean displacement of the
// pile must agree to 1e-6 m, while individual disks may differ more.
TEST(Determinism, ReorderingChangesOnlyRoundOff) {
  const Final a = run_collapse(2, 1, ContactLaw::Linear);
  const Final b = run_collapse(2, 0, ContactLaw::Linear);
  double mean_a = 0.0, mean_b = 0.0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    mean_a += a.x[i];
    mean_b += b.x[i];
  }
  mean_a /= static_cast<double>(a.x.size());
  mean_b /= static_cast<double>(b.x.size());
  EXPECT_NEAR(mean_a, mean_b, 1e-6);
}

// The attraction pass and the pore-water pass keep that property: per-pair and
// per-particle writes, energy summed per fixed block. Bit for bit for 1 and 2 threads.
TEST(Determinism, AttractionAndPoreWaterDoNotDependOnThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Material mat = linear_material(1e7, 0.4, 0.2, 2650.0);
    mat.arr_f0 = 500.0;
    mat.arr_d0 = 0.05;
    Particles p;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 30; ++i)
        p.add(0.5 + i + 0.1 * (j % 2), 0.5 + j, 0.35 + 0.1 * ((i * 7 + j * 3) % 5) / 4.0, 2650.0);
    Walls w;
    w.add_polyline({0.0, 0.0, 200.0}, {40.0, 0.0, 0.0});
    Settings s;
    s.dt = 2e-4;
    s.parallel_min = 0;
    Simulation sim(p, w, table_of(mat), s);
    PoreWater water;
    water.surface_x_m = {0.0, 30.0};
    water.surface_y_m = {15.0, 5.0};
    water.drag_kg_m3_s = 20.0;
    sim.set_pore_water(water);
    sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
    sim.run(1500);
    std::vector<double> out(2 * sim.particles().size() + 2);
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      out[2 * sim.particles().id[i]] = sim.particles().x[i];
      out[2 * sim.particles().id[i] + 1] = sim.particles().y[i];
    }
    out[out.size() - 2] = sim.energy().work_pore_water;
    out[out.size() - 1] = sim.energy().balance();
    omp_set_num_threads(omp_get_num_procs());
    return out;
  };
  const std::vector<double> a = run(1), b = run(2);
  EXPECT_NE(a[a.size() - 2], 0.0);
  EXPECT_EQ(a, b) << "result depends on the thread count";
}

// Without energy bookkeeping and with walls at rest, the team's steps run skewed: no
// barrier per step, the rebuild test taken by each thread from the others' posted speeds,
// and a step run before its test was known undone when the test asks for a rebuild
// (Simulation::pair_pass<.., Drift>). The dense block of run_dense(), with rolling
// resistance (pair and wall rolling history to undo) and disks against the floor (wall
// history), over many rebuilds: positions and velocities bit for bit those of one thread.
namespace {

struct SkewedOut {
  std::vector<double> s;  // x, y, vx, vy, omega by id; with energy, then the energies
  double dashpot_j = 0.0, friction_j = 0.0;  // with energy: dissipated by dashpots and friction [J]
  std::uint64_t rebuilds = 0, undone = 0;
};

// Settings of the skewed steps' scenes: every pass on the team.
Settings team_settings() {
  Settings s;
  s.dt = 2e-4;
  s.law = ContactLaw::Hooke;
  s.parallel_min = 0;
  s.max_initial_overlap = 0.05;
  return s;
}

// The skewed steps' scene: a dense block with rolling resistance on a floor, gravity tilted
// 30 degrees, 1500 steps on `threads` threads, every pass on the team.
SkewedOut run_skewed(int threads, bool energy) {
  omp_set_num_threads(threads);
  Material mat = hooke_material(2e7, 1e7, 100.0, 50.0, 0.3);
  mat.rr_fric = 0.05;
  mat.kroll = 1e7;
  Settings s = team_settings();
  s.track_energy = energy;
  if (energy) s.local_damping = 0.05;  // a range energy too
  Simulation sim(dense_block(false), dense_floor(), table_of(mat), s);
  sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
  sim.run(1500);
  SkewedOut o;
  o.s = state_by_id(sim.particles());
  if (energy) {
    const Energy e = sim.energy();
    for (double v : {e.dissipated_dashpot, e.dissipated_friction, e.dissipated_rolling,
                     e.dissipated_local_damping, e.work_walls, e.kinetic(), e.strain, e.balance()})
      o.s.push_back(v);
    o.dashpot_j = e.dissipated_dashpot;
    o.friction_j = e.dissipated_friction;
  }
  o.rebuilds = sim.stats().rebuilds;
  o.undone = sim.stats().team_steps_undone;
  omp_set_num_threads(omp_get_num_procs());
  return o;
}

// 1, 3 and 4 threads, then 2 until a step is undone: the same bits. 3 and 4 threads on this
// project's 2-core machines: preempted threads fall behind, and the others wait for them,
// or run ahead, at every share boundary (and, with energy, thread 0 waits to add a step
// until every thread has finished it).
void check_skewed_steps(bool energy) {
  const SkewedOut a = run_skewed(1, energy), c = run_skewed(3, energy), d = run_skewed(4, energy);
  EXPECT_GE(a.rebuilds, 10u);  // undoing happens at rebuilds: enough of them
  EXPECT_EQ(a.undone, 0u);     // one thread never runs ahead
  if (energy) {
    EXPECT_GT(a.dashpot_j, 0.0);  // the dashpots dissipated something
    EXPECT_GT(a.friction_j, 0.0);  // and friction
  }
  EXPECT_EQ(a.rebuilds, c.rebuilds);
  EXPECT_EQ(a.s, c.s) << "3 threads differ from 1";
  EXPECT_EQ(a.rebuilds, d.rebuilds);
  EXPECT_EQ(a.s, d.s) << "4 threads differ from 1";
  // Whether a step is undone depends on the timing: a thread runs ahead when the next one
  // is slower. On 2 threads that happened at 15 and 17 of the 26 rebuilds in two runs, and
  // at none in three runs under ASan on a loaded machine (CI of b920074, where 3 and 4
  // threads undid 6 and 9). So up to 3 runs on 2 threads, and some run of 2, 3 or 4 threads
  // must have undone a step, so that the undoing is tested (the same code on any count). A
  // step undone exists only in the skewed steps: seeing one also shows they ran.
  SkewedOut b;
  for (int attempt = 0; attempt < 3 && b.undone == 0; ++attempt) {
    b = run_skewed(2, energy);
    EXPECT_EQ(a.rebuilds, b.rebuilds);
    EXPECT_EQ(a.s, b.s) << "2 threads differ from 1";
  }
  EXPECT_GT(b.undone + c.undone + d.undone, 0u)
      << "no step was undone on 2, 3 or 4 threads: the test did not test the undoing";
  std::printf("[ measured ] energy %d: %llu rebuilds; steps undone: %llu on 2 threads, %llu on 3, %llu on 4\n",
              energy ? 1 : 0, static_cast<unsigned long long>(a.rebuilds),
              static_cast<unsigned long long>(b.undone), static_cast<unsigned long long>(c.undone),
              static_cast<unsigned long long>(d.undone));
}

}  // namespace

TEST(Determinism, SkewedTeamStepsGiveTheSameNumbersOnAnyThreadCount) { check_skewed_steps(false); }

// A thread whose whole share fits in its room for copies (Simulation::StepUndo: 1024 pairs,
// 512 disks) can run its last chunk of a step, which adds forces to the next thread's first
// range, before it knows that step's rebuild test. If the test asks for a rebuild, those
// forces are zeroed after the region (pair_pass(): they may be added after the next thread
// zeroed its own disks). On 2 threads it never happens (thread 0's last chunk waits for thread 1's
// drift, and then thread 0 knows the test), nor in the scene above (28 chunks: shares of 7-10,
// more than the room). It needs 3 or more threads and shares of at most 4 one-block chunks:
// here 1000 disks, ~2800 pairs, 12 chunks. With that zeroing removed, 3 or 4 threads differed
// from 1 in each of 10 runs of this test; with it, in none of 6. Bit for bit against 1 thread,
// 3 runs on each count (whether a step is undone depends on the timing).
TEST(Determinism, SkewedTeamStepsWithSharesInsideTheRoomForCopies) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Material mat = hooke_material(2e7, 1e7, 100.0, 50.0, 0.3);
    mat.rr_fric = 0.05;
    mat.kroll = 1e7;
    Simulation sim(dense_block(false, 40, 25), dense_floor(), table_of(mat), team_settings());
    sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
    sim.run(1500);
    SkewedOut o;
    o.s = state_by_id(sim.particles());
    o.rebuilds = sim.stats().rebuilds;
    o.undone = sim.stats().team_steps_undone;
    const Final f = final_of(sim);  // restores the thread count
    // One block a chunk, 12 at most: 4 a thread on 3 threads, within the room.
    EXPECT_EQ(f.chunk_blocks, 1);
    EXPECT_GE(f.pair_blocks, 8u);   // a team of 4 needs 2 chunks a thread
    EXPECT_LE(f.pair_blocks, 12u);
    return o;
  };
  const SkewedOut a = run(1);
  EXPECT_GE(a.rebuilds, 10u);
  std::uint64_t undone = 0;
  for (int threads : {3, 4})
    for (int attempt = 0; attempt < 3; ++attempt) {
      const SkewedOut b = run(threads);
      EXPECT_EQ(a.rebuilds, b.rebuilds);
      EXPECT_EQ(a.s, b.s) << threads << " threads differ from 1 (run " << attempt + 1 << ")";
      undone += b.undone;
      std::printf("[ measured ] %d threads: %llu of %llu rebuilds with a step undone\n", threads,
                  static_cast<unsigned long long>(b.undone), static_cast<unsigned long long>(b.rebuilds));
    }
  EXPECT_GT(undone, 0u) << "no step was undone on 3 or 4 threads: the test did not test the undoing";
}

// With the energy bookkeeping on, each step's sums (the pair blocks' and the ranges'
// dissipation, the wall work) are kept by step modulo 3 and added in step order: the
// energies, like the motion, must be those of one thread bit for bit, steps undone or not.
TEST(Determinism, SkewedTeamStepsWithEnergiesGiveTheSameNumbersOnAnyThreadCount) { check_skewed_steps(true); }

// The step clock (Settings::time_steps) marks the start of every step, on the thread that
// leads it, and every list build; a step left by a team's region for a rebuild is marked
// once. On 1 and 2 threads, with the walls at rest (the skewed team steps) and moving (the
// team's lock step), and through run() and step(): one mark per step, two per build, in
// time order, and the same bits as without the clock.
TEST(Determinism, StepClockMarksEveryStepAndBuildAndChangesNoBit) {
  struct Out {
    std::vector<double> s;  // state_by_id()
    StepClock clock;
    std::uint64_t steps = 0, rebuilds = 0;
  };
  auto run = [](int threads, bool walls_move, bool clock) {
    omp_set_num_threads(threads);
    Settings s = team_settings();
    s.track_energy = false;
    s.time_steps = clock;
    Simulation sim(dense_block(false), dense_floor(), table_of(hooke_material(2e7, 1e7, 100.0, 50.0, 0.3)), s);
    sim.set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));
    if (walls_move) sim.set_wall_velocity(0, 0.0, -1e-3);  // 0.3 mm down in the 0.3 s run
    sim.run(700);
    sim.step();
    sim.run(799);
    Out o{state_by_id(sim.particles()), sim.step_clock(), sim.stats().steps, sim.stats().rebuilds};
    omp_set_num_threads(omp_get_num_procs());
    return o;
  };
  for (bool walls_move : {false, true}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, walls " << (walls_move ? "moving" : "at rest"));
      const Out off = run(threads, walls_move, false), on = run(threads, walls_move, true);
      EXPECT_EQ(on.s, off.s) << "the clock changed the motion";
      EXPECT_TRUE(off.clock.step_start_s.empty() && off.clock.build_start_s.empty());  // off: nothing kept
      const StepClock& c = on.clock;
      ASSERT_EQ(on.steps, 1500u);
      ASSERT_EQ(c.step_start_s.size(), on.steps);  // (then back() below exists)
      EXPECT_GE(on.rebuilds, 10u);  // enough builds inside steps to place
      ASSERT_EQ(c.build_start_s.size(), on.rebuilds);
      ASSERT_EQ(c.build_end_s.size(), on.rebuilds);
      EXPECT_TRUE(std::is_sorted(c.step_start_s.begin(), c.step_start_s.end()));
      EXPECT_GE(c.end_s, c.step_start_s.back());
      // Builds in order, each within the run of steps after the construction's build (the
      // first one, before step 0).
      EXPECT_LT(c.build_end_s.front(), c.step_start_s.front());
      for (std::size_t b = 0; b < c.build_start_s.size(); ++b) {
        EXPECT_LE(c.build_start_s[b], c.build_end_s[b]);
        if (b > 0) {
          EXPECT_GE(c.build_start_s[b], c.build_end_s[b - 1]);
          EXPECT_GT(c.build_start_s[b], c.step_start_s.front());
          EXPECT_LT(c.build_end_s[b], c.end_s);
        }
      }
    }
  }
}

// The list build scans in place: each thread into its part of the new list, with room for
// its rows' count in the previous list and a little more. A lattice that contracts towards
// its centre multiplies its pairs from build to build, so the parts outgrow that room and
// are joined another way (SearchStats::list_parts_outgrown); the lists and the dynamics
// must be those of one thread, bit for bit.
TEST(Determinism, ListPartsThatOutgrowTheirRoomGiveTheSameNumbers) {
  struct Out {
    std::vector<double> s;  // state_by_id()
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // by id, sorted
    std::uint64_t outgrown = 0, rebuilds = 0;
    std::size_t pairs_start = 0;  // listed at the first build
  };
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Particles p;
    const int side = 40;
    const double gap = 1.2, c = 0.5 * gap * (side - 1);  // spacing and centre [m]
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double x = gap * i + 0.05 * ((i * 5 + j * 3) % 7) / 6.0, y = gap * j;
        const auto k = p.add(x, y, 0.25 + 0.05 * ((i * 3 + j * 7) % 5) / 4.0, 2000.0);
        // Towards the centre at 0.5 (x - c) per second: spacing 1.2 m, falling to the
        // disks' ~0.6 m diameter in ~1 s, so the pairs within the cut-off multiply.
        p.vx[k] = -0.5 * (x - c);
        p.vy[k] = -0.5 * (y - c);
      }
    Settings s;
    s.law = ContactLaw::Hooke;
    s.dt = 2e-4;
    s.parallel_min = 0;  // every thread, even for this small scene
    Simulation sim(p, Walls{}, table_of(hooke_material(2e7, 1e7, 100.0, 50.0, 0.3)), s);
    sim.set_gravity(0.0, 0.0);
    sim.prepare();
    Out o;
    o.pairs_start = sim.pairs().size();
    sim.run(5000);
    const Particles& q = sim.particles();
    o.s = state_by_id(q);
    const PairList& l = sim.pairs();
    for (std::size_t a = 0; a < q.size(); ++a)
      for (std::uint32_t k = l.row_start[a]; k < l.row_start[a + 1]; ++k)
        o.pairs.emplace_back(std::min(q.id[a], q.id[l.j[k]]), std::max(q.id[a], q.id[l.j[k]]));
    std::sort(o.pairs.begin(), o.pairs.end());
    o.outgrown = sim.stats().list_parts_outgrown;
    o.rebuilds = sim.stats().rebuilds;
    omp_set_num_threads(omp_get_num_procs());
    return o;
  };
  const Out a = run(1), b = run(2), c = run(3);
  // Spacing 1.2 m against a cut-off of at most 0.6 m + skin: no pair at the start; at the
  // end more than one per disk (a closed square lattice has two).
  EXPECT_EQ(a.pairs_start, 0u);
  EXPECT_GT(a.pairs.size(), 1600u) << "the lattice did not close up";
  EXPECT_GT(b.outgrown, 0u) << "no part outgrew its room: the test did not test the joining";
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.pairs, b.pairs) << "2 threads list other pairs";
  EXPECT_EQ(a.s, b.s) << "2 threads differ from 1";
  EXPECT_EQ(a.pairs, c.pairs) << "3 threads list other pairs";
  EXPECT_EQ(a.s, c.s) << "3 threads differ from 1";
  std::printf("[ measured ] %llu rebuilds, %zu pairs at the end; builds with a part outgrown: "
              "%llu on 1 thread, %llu on 2, %llu on 3\n",
              static_cast<unsigned long long>(a.rebuilds), a.pairs.size(),
              static_cast<unsigned long long>(a.outgrown), static_cast<unsigned long long>(b.outgrown),
              static_cast<unsigned long long>(c.outgrown));
}
