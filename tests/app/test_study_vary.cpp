// `runout study --vary` (app/study/vary.hpp): an option set in the scenario text is read back
// with the scenario's own checks; unknown names are refused with the scenario's near-miss
// suggestion; the deposit-profile error of app/study/study.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "app/study/study.hpp"
#include "app/study/vary.hpp"
#include "core/error.hpp"
#include "scenario_fixture.hpp"

namespace runout::study {
namespace {

using scenario::testing::base_sections;
using scenario::testing::join;
using scenario::testing::scenario_path;
using scenario::testing::source_dir;

// The InputError message of load_with, "" (and a failure) when it loads.
std::string error_of(const std::vector<Setting>& settings) {
  try {
    load_with(join(base_sections()), scenario_path(), settings, "--vary 'X'");
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error";
  return {};
}

TEST(StudyVary, SetsANestedKeyOfANamedTable) {
  const auto sc = load_with(join(base_sections()), scenario_path(),
                            {{"materials.soil.dmin_m", "0.05"}}, "--vary 'X'");
  ASSERT_EQ(sc.materials.size(), 1u);
  EXPECT_EQ(sc.materials[0].dmin_m, 0.05);  // the TOML literal read back exactly
  EXPECT_EQ(sc.materials[0].dmax_m, 0.2);   // its neighbour untouched
}

TEST(StudyVary, CreatesAMissingSectionAndTakesAnUnquotedString) {
  // The base scenario has no [trigger]; kind is an enum given without quotes.
  const auto sc = load_with(join(base_sections()), scenario_path(),
                            {{"trigger.ramp_s", "2"}, {"trigger.kind", "phreatic_rise"}}, "w");
  EXPECT_EQ(sc.trigger.ramp_s, 2.0);
  EXPECT_EQ(sc.trigger.kind, scenario::Trigger::Kind::PhreaticRise);
}

TEST(StudyVary, SetsEveryTableOfAnArrayOrOne) {
  auto s = base_sections();
  s["2transects"] += "[[transects]]\nid = \"b\"\ncsv = \"p.csv\"\n";
  const auto sc = load_with(join(s), scenario_path(), {{"transects[1].id", "\"c\""}}, "w");
  ASSERT_EQ(sc.transects.size(), 2u);
  EXPECT_EQ(sc.transects[0].id, "a");
  EXPECT_EQ(sc.transects[1].id, "c");
  EXPECT_THROW(load_with(join(s), scenario_path(), {{"transects[2].id", "\"c\""}}, "w"),
               core::InputError);
}

TEST(StudyVary, UnknownKeyGetsTheScenarioSuggestionAndNamesTheArgument) {
  const std::string msg = error_of({{"run.dt_safty", "0.5"}});
  EXPECT_EQ(msg.rfind("--vary 'X'", 0), 0u) << msg;
  EXPECT_NE(msg.find("unknown key 'run.dt_safty'; did you mean 'run.dt_safety'?"), std::string::npos)
      << msg;
}

TEST(StudyVary, UnknownMaterialGetsTheNearestName) {
  const std::string msg = error_of({{"materials.sol.dmin_m", "0.1"}});
  EXPECT_NE(msg.find("no [materials.sol]; defined: soil; did you mean 'materials.soil.dmin_m'?"),
            std::string::npos)
      << msg;
}

TEST(StudyVary, ValuesAreCheckedAsInAScenarioFile) {
  // dmin_m must stay below dmax_m (0.2 in the base scenario): the scenario's cross check.
  EXPECT_NE(error_of({{"materials.soil.dmin_m", "0.3"}}).find("must be < dmax_m = 0.2"),
            std::string::npos);
  EXPECT_NE(error_of({{"slope.soil_thickness_m", "-1"}}).find("out of range; valid: > 0 m"),
            std::string::npos);
  EXPECT_NE(error_of({{"run.dt_safety", "abc"}}).find("expected a number"), std::string::npos);
}

TEST(StudyVary, ParsesKeysVariedTogether) {
  const Vary v = parse_vary("materials.m.dmin_m,materials.m.dmax_m=0.6:1.0, 1.0:1.5");
  ASSERT_EQ(v.keys.size(), 2u);
  ASSERT_EQ(v.values.size(), 2u);
  EXPECT_EQ(v.values[1], (std::vector<std::string>{"1.0", "1.5"}));
  // Commas inside a TOML array do not split values.
  const Vary a = parse_vary("slope.zone_breaks_deg=[10, 20],[15, 25, 35]");
  ASSERT_EQ(a.values.size(), 2u);
  EXPECT_EQ(a.values[0][0], "[10, 20]");
  EXPECT_THROW(parse_vary("a.b,a.c=1:2,3"), core::InputError);  // 3 has one part, not two
  EXPECT_THROW(parse_vary("a.b=1,1"), core::InputError);        // the same variant twice
  EXPECT_THROW(parse_vary("a.b"), core::InputError);            // no values
}

TEST(StudyVary, ShippedScenariosSurviveTheTomlRoundTrip) {
  // The study writes every variant through toml++'s serialiser: with no setting each shipped
  // scenario must read back with every resolved value unchanged (exact equality: a number
  // that did not round-trip would change a run's digest).
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "scenarios")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(load_with(text.str(), e.path(), {}, "w").resolved,
              scenario::load_scenario(e.path()).resolved);
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(StudyProfile, RmseOfAUniformOffsetOnACoarserGrid) {
  // Reference: 1 m deep on stations 0..10 every 1 m; variant: 1.2 m every 2 m over the same
  // stretch. Linear interpolation of a constant is exact, so the RMSE is the offset, 0.2 m,
  // and the reference's RMS depth 1 m (to rounding of the sums, 1e-12 m).
  std::vector<double> rs, rd, vs, vd;
  for (int i = 0; i <= 10; ++i) rs.push_back(i), rd.push_back(1.0);
  for (int i = 0; i <= 10; i += 2) vs.push_back(i), vd.push_back(1.2);
  double ref_rms = 0.0;
  EXPECT_NEAR(profile_rmse_m(rs, rd, vs, vd, &ref_rms), 0.2, 1e-12);
  EXPECT_NEAR(ref_rms, 1.0, 1e-12);
  // A profile against itself: exactly 0.
  EXPECT_EQ(profile_rmse_m(rs, rd, rs, rd), 0.0);
  // Stations where neither has a deposit do not count: padding both with zeros changes nothing.
  rs.push_back(11), rd.push_back(0.0), rs.push_back(12), rd.push_back(0.0);
  EXPECT_NEAR(profile_rmse_m(rs, rd, vs, vd), 0.2, 1e-12);
}

}  // namespace
}  // namespace runout::study
