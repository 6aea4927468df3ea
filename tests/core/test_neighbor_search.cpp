// The neighbour list (core/neighbor_search.cpp) against brute force: every pair of disks
// closer than R_i + R_j + skin is listed, once, and no other pair, whatever the grid. A
// long thin slope's box is too sparse for cells of the cut-off (a grid of them would have
// far more cells than disks): then each line of cells numbers only its occupied span
// (the compact grid), with the cut-off's side, unless even the spans are too many cells.
// The list's test is exact (the same arithmetic on the same doubles: dx, dy and the cut-off
// in the kernel's order), so the comparison has no tolerance.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>

#include "tests/core/scene.hpp"

using namespace runout::test;

namespace {

constexpr double kSkin = 0.12;  // [m]

// A band of disks down a 30 degree slope: `layers` deep, `along` long on a 1.25 m lattice
// (radii 0.4-0.6 m, so neighbours are 0.05-0.45 m apart: some within the skin, none
// overlapping), and `outliers` lone disks 300 m below it, 10 m apart along x.
Particles band(int along, int layers, int outliers) {
  Particles p;
  SplitMix64 u{11};
  const double c = std::cos(kPi / 6.0), s = std::sin(kPi / 6.0), a = 1.25;
  for (int k = 0; k < along; ++k)
    for (int l = 0; l < layers; ++l) {
      const double t = a * k, n = a * l + 0.02 * (u() - 0.5);  // along and across the band [m]
      p.add(t * c + n * s, -t * s + n * c, 0.4 + 0.2 * u(), 2000.0);
    }
  for (int k = 0; k < outliers; ++k) p.add(10.0 * k, -300.0 - 0.5 * k, 0.5, 2000.0);
  return p;
}

// A dense block of nx x ny disks on a 1.25 m lattice.
Particles block(int nx, int ny) {
  Particles p;
  SplitMix64 u{5};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) p.add(1.25 * i, 1.25 * j + 0.02 * (u() - 0.5), 0.4 + 0.2 * u(), 2000.0);
  return p;
}

using IdPairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// The listed pairs, by id (lower id first), sorted; duplicates kept, so a pair listed twice
// shows.
IdPairs listed(const Simulation& sim) {
  const Particles& p = sim.particles();
  const PairList& l = sim.pairs();
  IdPairs out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t q = l.row_start[i]; q < l.row_start[i + 1]; ++q) {
      const std::uint32_t a = p.id[i], b = p.id[l.j[q]];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

// Every pair within the cut-off, by brute force over all pairs.
IdPairs brute_force(const Particles& p) {
  IdPairs out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], cut = p.radius[i] + p.radius[j] + kSkin;
      if (dx * dx + dy * dy < cut * cut) {
        const std::uint32_t a = p.id[i], b = p.id[j];
        out.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

struct Built {
  IdPairs pairs, expected;
  SearchStats stats;
  double cut_max = 0.0;  // 2 r_max + skin [m]
};

Built build(const Particles& p, int reorder_every, int threads) {
  omp_set_num_threads(threads);
  Settings st;
  st.dt = 1e-4;
  st.gravity_y = 0.0;
  st.skin = kSkin;
  st.reorder_every = reorder_every;
  st.parallel_min = 64;  // the build's parallel parts on two threads, too
  Simulation sim(p, Walls{}, table_of(linear_material(1e7, 0.5)), st);
  sim.prepare();
  omp_set_num_threads(omp_get_num_procs());
  Built b;
  b.pairs = listed(sim);
  b.expected = brute_force(sim.particles());
  b.stats = sim.stats();
  b.cut_max = 2.0 * *std::max_element(p.radius.begin(), p.radius.end()) + kSkin;
  return b;
}

void expect_exact_list(const Particles& p, const char* scene) {
  for (const int reorder_every : {1, 0})  // in cell order (half stencil), and not
    for (const int threads : {1, 2}) {
      const Built b = build(p, reorder_every, threads);
      ASSERT_FALSE(b.expected.empty()) << scene;
      EXPECT_EQ(b.pairs, b.expected) << scene << ", reorder_every " << reorder_every << ", "
                                     << threads << " threads: listed " << b.pairs.size()
                                     << " pairs, " << b.expected.size() << " within the cut-off";
    }
}

TEST(NeighborSearch, DenseBlockListsExactlyThePairsWithinTheCutOff) {
  const Particles p = block(60, 40);
  expect_exact_list(p, "dense block");
  const Built b = build(p, 1, 1);
  EXPECT_FALSE(b.stats.grid_compact) << "a dense box numbers every cell";
  EXPECT_EQ(b.stats.cell_size_m, b.cut_max);
}

TEST(NeighborSearch, SlopeBandKeepsCellsOfTheCutOff) {
  // 1200 disks along a 375 m band that drops 187 m: cells of the cut-off (1.32 m) over its
  // box would be ~250 x 145 = 36,000, where a grid that numbers every cell stops at 2 n =
  // 2400 (it widened its cells to 5.3 m before the compact grid). The compact one has
  // about 4-5 cells a line, within its cap of 4 n.
  const Particles p = band(300, 4, 0);
  expect_exact_list(p, "slope band");
  const Built b = build(p, 1, 1);
  EXPECT_TRUE(b.stats.grid_compact);
  EXPECT_EQ(b.stats.cell_size_m, b.cut_max) << "the cells kept the cut-off's side";
  EXPECT_LE(b.stats.grid_cells, 4 * p.size());
  std::printf("[ measured ] %zu disks: %llu cells of %.4f m\n", p.size(),
              static_cast<unsigned long long>(b.stats.grid_cells), b.stats.cell_size_m);
}

TEST(NeighborSearch, FarOutliersWidenTheCompactCellsAndTheListStaysExact) {
  // 40 lone disks 300 m below the band, 10 m apart: the lines above the first 33 of them
  // each span from the disk up to the band, 96-230 cells of 1.32 m, over the cap of 4 n =
  // 4960 in all, so the cells widen. With 2 of them the spans fit, and the cells keep the
  // cut-off's side.
  const Particles many = band(300, 4, 40), few = band(300, 4, 2);
  expect_exact_list(many, "band with 40 outliers");
  expect_exact_list(few, "band with 2 outliers");
  const Built b = build(many, 1, 1), c = build(few, 1, 1);
  EXPECT_TRUE(b.stats.grid_compact);
  EXPECT_GT(b.stats.cell_size_m, b.cut_max);
  EXPECT_LE(b.stats.grid_cells, 4 * many.size());
  EXPECT_TRUE(c.stats.grid_compact);
  EXPECT_EQ(c.stats.cell_size_m, c.cut_max);
  std::printf("[ measured ] 40 outliers: %llu cells of %.4f m; 2 outliers: %llu cells of %.4f m\n",
              static_cast<unsigned long long>(b.stats.grid_cells), b.stats.cell_size_m,
              static_cast<unsigned long long>(c.stats.grid_cells), c.stats.cell_size_m);
}

// The band on a slope wall, its disks thrown at up to 2 m/s (they collide, the lists are
// rebuilt), the outliers falling, for 1000 steps of 1 ms: the state by id (x, y, vx, vy,
// omega) and the search's statistics.
std::pair<std::vector<double>, SearchStats> thrown_band(int threads, double skin) {
  omp_set_num_threads(threads);
  Particles p = band(300, 4, 2);
  SplitMix64 u{3};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = 4.0 * (u() - 0.5);
    p.vy[i] = 4.0 * (u() - 0.5);
  }
  const double c = std::cos(kPi / 6.0), s = std::sin(kPi / 6.0), n = -0.61;  // below the first layer
  Walls w;
  w.add_polyline({-2.0 * c + n * s, 380.0 * c + n * s}, {2.0 * s + n * c, -380.0 * s + n * c});
  Settings st;
  st.dt = 1e-3;
  st.skin = skin;
  st.parallel_min = 0;
  Simulation sim(p, w, table_of(linear_material(1e7, 0.5, 0.2)), st);
  sim.run(1000);
  omp_set_num_threads(omp_get_num_procs());
  return {state_by_id(sim.particles()), sim.stats()};
}

// The skin sets which pairs are listed beyond contact and in what order, so it changes the
// sums' order only: round-off. A skin 4x larger rebuilds far less often, and the band's
// mean position after 1000 steps agrees to 1e-9 m (measured: ~3e-14; collisions amplify
// round-off in single disks, ~1e-11 m here). A contact missed for a step or counted twice
// would move its two disks by about an overlap, ~1e-3 m, and the mean of 1200 by ~1e-6 m.
TEST(NeighborSearch, SkinChangesOnlyRoundOff) {
  const auto [a, sa] = thrown_band(1, kSkin);
  const auto [b, sb] = thrown_band(1, 4.0 * kSkin);
  EXPECT_LT(sb.rebuilds * 2, sa.rebuilds) << "a 4x skin should need fewer than half the builds";
  double mean_a[2] = {0.0, 0.0}, mean_b[2] = {0.0, 0.0}, worst = 0.0;
  const std::size_t n = a.size() / 5;
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 2; ++c) {
      mean_a[c] += a[5 * k + c] / static_cast<double>(n);
      mean_b[c] += b[5 * k + c] / static_cast<double>(n);
      worst = std::max(worst, std::abs(a[5 * k + c] - b[5 * k + c]));
    }
  EXPECT_NEAR(mean_a[0], mean_b[0], 1e-9);
  EXPECT_NEAR(mean_a[1], mean_b[1], 1e-9);
  std::printf("[ measured ] builds %llu and %llu; mean x, y differ by %.3g, %.3g m; one disk by up to %.3g m\n",
              static_cast<unsigned long long>(sa.rebuilds), static_cast<unsigned long long>(sb.rebuilds),
              std::abs(mean_a[0] - mean_b[0]), std::abs(mean_a[1] - mean_b[1]), worst);
}

// The compact grid in motion. The lines' spans are merged from each thread's disks: the
// thread count must change no bit. (A Determinism test: run alone, on two threads;
// tests/core/CMakeLists.txt.)
TEST(Determinism, CompactGridGivesTheSameNumbersOnAnyThreadCount) {
  const auto [a, sa] = thrown_band(1, kSkin);
  const auto [b, sb] = thrown_band(2, kSkin);
  const auto [c, sc] = thrown_band(3, kSkin);  // oversubscribed
  EXPECT_GT(sa.rebuilds, 10u) << "the lists were rebuilt as the disks moved";
  EXPECT_TRUE(sa.grid_compact);
  EXPECT_EQ(a, b) << "result depends on the thread count";
  EXPECT_EQ(a, c);
  std::printf("[ measured ] %llu list builds in 1000 steps\n", static_cast<unsigned long long>(sa.rebuilds));
}

}  // namespace
