// The static stop (run::StaticWatch, app/run/static_watch.hpp, `run.stop_static_s`): a run
// may end only after a whole window in which no bond broke, no disk flowed and no disk
// moved by its radius or more; anything else restarts the window. Exact facts of the rule
// (step counts, a displacement just under and just over one radius), so no tolerance but
// the rule's own. tests/cli/run_static.sh checks a run that stops by it against the full
// run, and the resume.
#include <gtest/gtest.h>

#include <vector>

#include "app/run/static_watch.hpp"
#include "core/particles.hpp"
#include "core/state_visitor.hpp"

namespace {

using runout::core::Particles;
using runout::run::StaticWatch;

constexpr double kDt = 1e-3;        // [s]
constexpr double kWindow = 2.0;     // [s]
constexpr std::uint64_t kSteps = 2000;  // the window in steps

// Three disks of radius 0.5 m, the last one fixed (the rough base).
Particles three_disks() {
  Particles p;
  for (int i = 0; i < 3; ++i) p.add(2.0 * i, 0.0, 0.5, 2000.0);
  p.fix(2);
  return p;
}

TEST(StaticWatch, StopsAfterAWholeQuietWindowAndNotBefore) {
  Particles p = three_disks();
  StaticWatch w(kWindow);
  EXPECT_FALSE(w.is_static(1000, kDt, true, 0, 10, p));  // opens the window
  EXPECT_FALSE(w.is_static(1000 + kSteps - 1, kDt, true, 0, 10, p));
  EXPECT_TRUE(w.is_static(1000 + kSteps, kDt, true, 0, 10, p));
  EXPECT_DOUBLE_EQ(w.last_window_radii(), 0.0);
}

TEST(StaticWatch, NeverStopsWhenOff) {
  Particles p = three_disks();
  StaticWatch w(0.0);
  for (std::uint64_t s = 0; s <= 10 * kSteps; s += 100) EXPECT_FALSE(w.is_static(s, kDt, true, 0, 10, p));
}

TEST(StaticWatch, AFlowingDiskABrokenBondOrTheRampRestartTheWindow) {
  Particles p = three_disks();
  StaticWatch w(kWindow);
  ASSERT_FALSE(w.is_static(0, kDt, true, 0, 10, p));
  EXPECT_FALSE(w.is_static(1500, kDt, true, 1, 10, p));  // one disk flowing: restart at 1500
  EXPECT_FALSE(w.is_static(kSteps, kDt, true, 0, 10, p));
  EXPECT_FALSE(w.is_static(1500 + kSteps - 1, kDt, true, 0, 10, p));
  EXPECT_TRUE(w.is_static(1500 + kSteps, kDt, true, 0, 10, p));

  StaticWatch b(kWindow);
  ASSERT_FALSE(b.is_static(0, kDt, true, 0, 10, p));
  EXPECT_FALSE(b.is_static(1500, kDt, true, 0, 9, p));  // a bond broke: restart at 1500
  EXPECT_FALSE(b.is_static(kSteps, kDt, true, 0, 9, p));
  EXPECT_TRUE(b.is_static(1500 + kSteps, kDt, true, 0, 9, p));

  StaticWatch r(kWindow);
  ASSERT_FALSE(r.is_static(0, kDt, true, 0, 10, p));
  EXPECT_FALSE(r.is_static(1500, kDt, false, 0, 10, p));  // the trigger ramps again: closed
  EXPECT_FALSE(r.is_static(1600, kDt, true, 0, 10, p));   // reopens here
  EXPECT_FALSE(r.is_static(1600 + kSteps - 1, kDt, true, 0, 10, p));
  EXPECT_TRUE(r.is_static(1600 + kSteps, kDt, true, 0, 10, p));
}

TEST(StaticWatch, ADiskThatMovedItsRadiusRestartsTheWindow) {
  Particles p = three_disks();
  StaticWatch w(kWindow);
  ASSERT_FALSE(w.is_static(0, kDt, true, 0, 10, p));
  p.x[1] += 0.5;  // exactly its radius: not static
  EXPECT_FALSE(w.is_static(kSteps, kDt, true, 0, 10, p));
  EXPECT_DOUBLE_EQ(w.last_window_radii(), 1.0);
  p.x[1] += 0.499;  // under its radius from the restart
  EXPECT_TRUE(w.is_static(2 * kSteps, kDt, true, 0, 10, p));
  EXPECT_NEAR(w.last_window_radii(), 0.998, 1e-12);
}

TEST(StaticWatch, FixedDisksAndReorderingDoNotCount) {
  Particles p = three_disks();
  StaticWatch w(kWindow);
  ASSERT_FALSE(w.is_static(0, kDt, true, 0, 10, p));
  p.x[2] += 5.0;  // the fixed disk (as one frozen where it left the domain): not counted
  p.reorder({2, 0, 1});  // the kernel re-orders disks; positions are kept by id
  EXPECT_TRUE(w.is_static(kSteps, kDt, true, 0, 10, p));
}

// A checkpoint's visitor in memory: save, then load into another watch.
class MemoryVisitor : public runout::core::StateVisitor {
 public:
  bool load = false;
  std::vector<std::vector<double>> d;
  std::vector<std::vector<std::uint64_t>> u;
  std::size_t di = 0, ui = 0;
  [[nodiscard]] bool loading() const override { return load; }
  void item(const char*, std::vector<double>& v) override {
    if (load) v = d.at(di++); else d.push_back(v);
  }
  void item(const char*, std::vector<std::uint64_t>& v) override {
    if (load) v = u.at(ui++); else u.push_back(v);
  }
  void item(const char*, std::vector<std::uint32_t>&) override { FAIL(); }
  void item(const char*, std::vector<std::int32_t>&) override { FAIL(); }
  void item(const char*, std::vector<std::uint16_t>&) override { FAIL(); }
  void item(const char*, std::vector<std::uint8_t>&) override { FAIL(); }
};

TEST(StaticWatch, ARestoredWatchStopsAtTheSameStep) {
  Particles p = three_disks();
  StaticWatch a(kWindow);
  ASSERT_FALSE(a.is_static(700, kDt, true, 0, 10, p));
  p.x[0] += 0.3;  // under its radius
  MemoryVisitor v;
  a.visit_state(v);
  v.load = true;
  StaticWatch b(kWindow);
  b.visit_state(v);
  for (StaticWatch* w : {&a, &b}) {
    EXPECT_FALSE(w->is_static(700 + kSteps - 1, kDt, true, 0, 10, p));
    EXPECT_TRUE(w->is_static(700 + kSteps, kDt, true, 0, 10, p));
  }
}

}  // namespace
