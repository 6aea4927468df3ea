// [ensemble] members (app/ensemble/members.hpp): the grid of given values, and the Latin
// hypercube sample: its stratification, its reproducibility, and its input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "app/ensemble/members.hpp"
#include "core/error.hpp"
#include "scenario_fixture.hpp"

namespace runout::ensemble {
namespace {

using scenario::testing::base_sections;
using scenario::testing::join;
using scenario::testing::work_folder;

// The base scenario with an [ensemble] section, written to a file (members_of reads it).
// The file is named after the test: ctest runs these tests as parallel processes in one work
// folder, and a shared name let one test read another's file (seen once under ASan: "reads
// differently after a TOML round trip").
scenario::Scenario with_ensemble(const std::string& section, const std::string& name = "") {
  const std::string own = std::string(::testing::UnitTest::GetInstance()->current_test_info()->name());
  const auto file = work_folder() / (name.empty() ? own + ".toml" : own + "-" + name);
  std::ofstream(file) << join(base_sections()) << section;
  return scenario::load_scenario(file);
}

std::string error_of(const std::string& section) {
  try {
    members_of(with_ensemble(section, "bad.toml"));
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << section;
  return {};
}

TEST(EnsembleMembers, GridTakesEveryCombinationFirstEntrySlowest) {
  const auto sc = with_ensemble(
      "[ensemble]\nvary = [\"materials.soil.fric=0.2,0.4\", \"slope.soil_thickness_m=1,2,3\"]\n");
  const auto m = members_of(sc);
  ASSERT_EQ(m.size(), 6u);
  EXPECT_EQ(m[0].label, "fric=0.2 soil_thickness_m=1");
  EXPECT_EQ(m[2].folder, "fric-0.2_soil_thickness_m-3");
  EXPECT_EQ(m[5].label, "fric=0.4 soil_thickness_m=3");
  EXPECT_EQ(m[4].scenario->materials[0].fric, 0.4);
  EXPECT_EQ(m[4].scenario->slope->soil_thickness_m, 2.0);
  EXPECT_EQ(m[4].number, 5);
}

TEST(EnsembleMembers, LatinHypercubePutsOneMemberInEachStratumOfEachRange) {
  // N = 10 members over two ranges: each range's 10 equal strata hold exactly one value
  // (the defining property of a Latin hypercube), every value lies inside its range, and the
  // values reach the scenarios as TOML numbers (9 significant digits: within 1e-8 relative).
  const auto sc = with_ensemble(
      "[ensemble]\nsamples = 10\nseed = 7\nvary = [\"materials.soil.fric=0.2..0.6\", "
      "\"slope.soil_thickness_m=1..3\"]\n");
  const auto m = members_of(sc);
  ASSERT_EQ(m.size(), 10u);
  std::vector<int> fric_strata(10, 0), depth_strata(10, 0);
  for (const auto& mb : m) {
    ASSERT_EQ(mb.settings.size(), 2u);
    const double f = std::strtod(mb.settings[0].value.c_str(), nullptr);
    const double d = std::strtod(mb.settings[1].value.c_str(), nullptr);
    ASSERT_GE(f, 0.2);
    ASSERT_LT(f, 0.6);
    ASSERT_GE(d, 1.0);
    ASSERT_LT(d, 3.0);
    ++fric_strata[static_cast<int>((f - 0.2) / 0.04)];
    ++depth_strata[static_cast<int>((d - 1.0) / 0.2)];
    EXPECT_NEAR(mb.scenario->materials[0].fric, f, 1e-8 * f);
    EXPECT_NEAR(mb.scenario->slope->soil_thickness_m, d, 1e-8 * d);
  }
  EXPECT_EQ(fric_strata, std::vector<int>(10, 1));
  EXPECT_EQ(depth_strata, std::vector<int>(10, 1));
  EXPECT_EQ(m[0].folder, "sample-01");
  EXPECT_EQ(m[9].folder, "sample-10");
}

TEST(EnsembleMembers, SameSeedSameSampleOtherSeedOther) {
  const std::string vary = "vary = [\"materials.soil.fric=0.2..0.6\"]\n";
  auto values = [&](int seed) {
    std::vector<std::string> v;
    for (const auto& mb : members_of(with_ensemble(
             "[ensemble]\nsamples = 5\nseed = " + std::to_string(seed) + "\n" + vary)))
      v.push_back(mb.settings[0].value);
    return v;
  };
  EXPECT_EQ(values(3), values(3));
  EXPECT_NE(values(3), values(4));
}

TEST(EnsembleMembers, BadEntriesAreNamed) {
  EXPECT_NE(error_of("[ensemble]\nsamples = 4\nvary = [\"materials.soil.fric=0.6..0.2\"]\n")
                .find("ensemble.vary[0] = \"materials.soil.fric=0.6..0.2\": with ensemble.samples "
                      "= 4 each entry is one key and a range"),
            std::string::npos);
  EXPECT_NE(error_of("[ensemble]\nsamples = 4\nzip = true\nvary = [\"materials.soil.fric=0.2..0.6\"]\n")
                .find("zip = true with samples = 4"),
            std::string::npos);
  EXPECT_NE(error_of("[ensemble]\nvary = [\"map.cell_size_m=1,2\"]\n").find("cannot be varied"),
            std::string::npos);
  // A value the scenario refuses: named with the entry and the value.
  const std::string e = error_of("[ensemble]\nvary = [\"materials.soil.dmin_m=0.15,0.5\"]\n");
  EXPECT_NE(e.find("ensemble.vary[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("(value 0.5)"), std::string::npos) << e;
}

}  // namespace
}  // namespace runout::ensemble
