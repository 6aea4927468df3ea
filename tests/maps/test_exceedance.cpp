// maps::ExceedanceCounter: per-cell fractions of ensemble members at or above each class.
#include <gtest/gtest.h>

#include "maps/error.hpp"
#include "maps/exceedance.hpp"
#include "maps/rasterise.hpp"

namespace rm = runout::maps;

namespace {

rm::IntensityRules two_classes() {
  rm::IntensityRules r;
  r.name = "test";
  r.classes.resize(2);
  r.classes[0].code = 2;
  r.classes[0].name = "medium";
  r.classes[1].code = 3;
  r.classes[1].name = "strong";
  return r;
}

}  // namespace

TEST(Exceedance, FractionOfAssessingMembersAtOrAboveEachClass) {
  // Four cells, four members. Cell 0: none, medium, strong, strong -> P(>=2) = 3/4,
  // P(>=3) = 2/4. Cell 1: not assessed by two members -> over the two that do (medium,
  // none): 1/2 and 0. Cell 2: not assessed by any -> nodata. Cell 3: strong in all -> 1, 1.
  // Counts over whole members: exact fractions (compared exactly).
  const std::uint8_t N = rm::kClassNodata;
  rm::ExceedanceCounter c(two_classes(), 4);
  c.add({0, 2, N, 3});
  c.add({2, N, N, 3});
  c.add({3, 0, N, 3});
  c.add({3, N, N, 3});
  EXPECT_EQ(c.members(), 4u);
  ASSERT_EQ(c.codes(), (std::vector<std::uint8_t>{2, 3}));
  const auto p2 = c.probability(0), p3 = c.probability(1);
  EXPECT_EQ(p2[0], 0.75);
  EXPECT_EQ(p3[0], 0.5);
  EXPECT_EQ(p2[1], 0.5);
  EXPECT_EQ(p3[1], 0.0);
  EXPECT_EQ(p2[2], rm::kNodata);
  EXPECT_EQ(p3[2], rm::kNodata);
  EXPECT_EQ(p2[3], 1.0);
  EXPECT_EQ(p3[3], 1.0);
  EXPECT_EQ(c.assessing(), (std::vector<std::uint32_t>{4, 2, 0, 4}));
}

TEST(Exceedance, ProbabilitiesDecreaseWithSeverity) {
  // P(class >= a more severe class) can never exceed P(class >= a milder one).
  rm::ExceedanceCounter c(two_classes(), 3);
  c.add({0, 2, 3});
  c.add({3, 2, 0});
  c.add({2, 3, 3});
  const auto p2 = c.probability(0), p3 = c.probability(1);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LE(p3[i], p2[i]) << i;
}

TEST(Exceedance, WrongSizeOrUnknownCodeIsRefused) {
  rm::ExceedanceCounter c(two_classes(), 3);
  EXPECT_THROW(c.add({0, 2}), rm::MapError);
  try {
    c.add({0, 1, 2});  // 1 is not a code of the rules
    FAIL();
  } catch (const rm::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("class code 1 at cell 1"), std::string::npos) << e.what();
  }
}
