// Particles::reorder (core/particles.cpp): every per-particle array follows the permutation,
// through the paths it takes (arrays two at a time, an odd one out with the material ids,
// forces left alone when zero) on one thread and on a team; and Particles::pad_arrays.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "core/particles.hpp"

using runout::core::Particles;

namespace {

// n particles whose every array holds a value that names the particle and the array.
Particles tagged(std::size_t n, bool external) {
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = static_cast<double>(i);
    p.add(1.0 + v, 2.0 + v, 0.1 + 1e-6 * v, 1000.0, static_cast<std::uint16_t>(i % 7));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double v = static_cast<double>(i);
    p.vx[i] = v + 0.1;
    p.vy[i] = v + 0.2;
    p.omega[i] = v + 0.3;
    p.fx[i] = v + 0.4;
    p.fy[i] = v + 0.5;
    p.moment[i] = v + 0.6;
  }
  if (external) {
    p.fx_ext.resize(n);
    p.fy_ext.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      p.fx_ext[i] = static_cast<double>(i) + 0.7;
      p.fy_ext[i] = static_cast<double>(i) + 0.8;
    }
  }
  return p;
}

// A permutation as the list build makes one: mostly near the identity, with runs shifted.
std::vector<std::uint32_t> shuffled(std::size_t n) {
  std::vector<std::uint32_t> o(n);
  std::iota(o.begin(), o.end(), 0u);
  std::mt19937 rng(7);
  for (std::size_t k = 0; k + 8 < n; k += 8) std::shuffle(o.begin() + k, o.begin() + k + 8, rng);
  std::rotate(o.begin(), o.begin() + n / 3, o.end());
  return o;
}

void expect_permuted(const Particles& before, const Particles& after, const std::vector<std::uint32_t>& o,
                     bool forces_kept) {
  for (std::size_t k = 0; k < o.size(); ++k) {
    const std::size_t i = o[k];
    ASSERT_EQ(after.x[k], before.x[i]) << k;
    ASSERT_EQ(after.y[k], before.y[i]) << k;
    ASSERT_EQ(after.vx[k], before.vx[i]) << k;
    ASSERT_EQ(after.vy[k], before.vy[i]) << k;
    ASSERT_EQ(after.omega[k], before.omega[i]) << k;
    ASSERT_EQ(after.radius[k], before.radius[i]) << k;
    ASSERT_EQ(after.mass[k], before.mass[i]) << k;
    ASSERT_EQ(after.inv_mass[k], before.inv_mass[i]) << k;
    ASSERT_EQ(after.inv_inertia[k], before.inv_inertia[i]) << k;
    ASSERT_EQ(after.material[k], before.material[i]) << k;
    ASSERT_EQ(after.id[k], before.id[i]) << k;
    if (forces_kept) {
      ASSERT_EQ(after.fx[k], before.fx[i]) << k;
      ASSERT_EQ(after.fy[k], before.fy[i]) << k;
      ASSERT_EQ(after.moment[k], before.moment[i]) << k;
    } else {  // left as they were
      ASSERT_EQ(after.fx[k], before.fx[k]) << k;
      ASSERT_EQ(after.fy[k], before.fy[k]) << k;
      ASSERT_EQ(after.moment[k], before.moment[k]) << k;
    }
    if (!before.fx_ext.empty()) {
      ASSERT_EQ(after.fx_ext[k], before.fx_ext[i]) << k;
      ASSERT_EQ(after.fy_ext[k], before.fy_ext[i]) << k;
    }
  }
}

}  // namespace

// Exact copies, so equality is the test. 5000 particles take the team path (from 4096),
// 100 the single-thread one; with and without external forces and forces, the arrays
// come in odd and even numbers (9, 11, 12, 14).
TEST(Particles, ReorderMovesEveryArrayWithItsParticle) {
  const int max_threads = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (const std::size_t n : {std::size_t{100}, std::size_t{5000}}) {
      for (const bool external : {false, true}) {
        for (const bool forces_zero : {false, true}) {
          SCOPED_TRACE(testing::Message() << "threads " << threads << ", n " << n << ", external "
                                          << external << ", forces_zero " << forces_zero);
          const Particles before = tagged(n, external);
          Particles after = before;
          const auto o = shuffled(n);
          std::vector<double> scratch(3);  // too short: it grows
          std::vector<std::uint32_t> scratch32;
          after.reorder(o, scratch, scratch32, forces_zero);
          expect_permuted(before, after, o, !forces_zero);
        }
      }
    }
  }
  omp_set_num_threads(max_threads);
}

// The one-argument form, as profiles/ uses it, moves the forces too.
TEST(Particles, ReorderWithoutScratchMovesTheForces) {
  const Particles before = tagged(300, true);
  Particles after = before;
  const auto o = shuffled(300);
  after.reorder(o);
  expect_permuted(before, after, o, true);
}

// Particles::pad_arrays: the values stay, and no memory page holds data of two arrays (each
// array has a page of spare room past its end, so whatever the allocator's order, a page
// with data of one array holds at most spare room of another). Then a re-ordering keeps the
// spare room (the arrays keep their capacity).
TEST(Particles, PaddedArraysShareNoPageAndKeepTheirValues) {
  const Particles before = tagged(5000, true);
  Particles p = before;
  p.pad_arrays();
  std::vector<std::uint32_t> same(before.size());
  std::iota(same.begin(), same.end(), 0u);
  expect_permuted(before, p, same, true);  // every array, values and material and id
  struct Span {
    std::uintptr_t first_page, last_page;
  };
  auto pages = [](const auto& v) {
    const auto a = reinterpret_cast<std::uintptr_t>(v.data());
    const auto e = a + v.size() * sizeof(v[0]) - 1;
    return Span{a / 4096, e / 4096};
  };
  const std::vector<Span> spans = {
      pages(p.x),      pages(p.y),      pages(p.vx),     pages(p.vy),          pages(p.omega),
      pages(p.fx),     pages(p.fy),     pages(p.moment), pages(p.radius),      pages(p.mass),
      pages(p.inv_mass), pages(p.inv_inertia), pages(p.fx_ext), pages(p.fy_ext), pages(p.material),
      pages(p.id)};
  for (std::size_t a = 0; a < spans.size(); ++a)
    for (std::size_t b = a + 1; b < spans.size(); ++b)
      EXPECT_TRUE(spans[a].last_page < spans[b].first_page || spans[b].last_page < spans[a].first_page)
          << "arrays " << a << " and " << b << " share a page";
  const std::size_t cap = p.x.capacity();
  EXPECT_GE(cap, p.x.size() + Particles::kPadBytes / sizeof(double));
  p.reorder(shuffled(5000));
  EXPECT_EQ(p.x.capacity(), cap);
  const double* at = p.x.data();
  p.pad_arrays();  // the room is there: nothing moves
  EXPECT_EQ(p.x.data(), at);
}

// reserve() leaves the room of pad_arrays(), so that a scene read with it is not copied.
TEST(Particles, ReservedArraysNeedNoPadding) {
  Particles p;
  p.reserve(1000);
  for (int i = 0; i < 1000; ++i) p.add(0.5 * i, 0.0, 0.1, 2000.0);
  const double* at = p.vx.data();
  const std::uint32_t* id_at = p.id.data();
  p.pad_arrays();
  EXPECT_EQ(p.vx.data(), at);
  EXPECT_EQ(p.id.data(), id_at);
}
