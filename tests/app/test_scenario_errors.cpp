// Each kind of bad scenario input gives a message naming the file, line:column, key, value
// and what would be valid; all problems are reported together.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "app/scenario/scenario.hpp"
#include "scenario_fixture.hpp"

namespace runout::scenario {
namespace {

using ::testing::HasSubstr;
using testing::base_sections;
using testing::error_of;
using testing::join;
using testing::load_text;
using testing::place;

std::string with(const std::string& key, const std::string& section) {
  auto s = base_sections();
  s[key] = section;
  return join(s);
}

TEST(ScenarioErrors, UnknownKeySuggestsTheNearMiss) {
  const std::string text = with("5run", "[run]\ndurration_s = 5.0\n");
  const std::string e = error_of(text);
  EXPECT_THAT(e, HasSubstr(place(text, "durration_s") +
                           " unknown key 'run.durration_s'; did you mean 'run.duration_s'?"));
}

TEST(ScenarioErrors, UnknownKeyInANamedTable) {
  const std::string text =
      with("3materials", "[materials.soil]\ndmin_m = 0.1\ndmax_m = 0.2\nfirc = 0.3\n");
  EXPECT_THAT(error_of(text), HasSubstr("unknown key 'materials.soil.firc'; did you mean "
                                        "'materials.soil.fric'?"));
}

TEST(ScenarioErrors, KeyInTheWrongSection) {
  const std::string text = with("5run", "[run]\nsnapshot_times_s = [1.0]\n");
  EXPECT_THAT(error_of(text), HasSubstr("unknown key 'run.snapshot_times_s'; did you mean "
                                        "'output.snapshot_times_s'?"));
}

TEST(ScenarioErrors, UnknownKeyFarFromAnyListsTheValidOnes) {
  const std::string text = with("5trigger", "[trigger]\nwhatever = 1\n");
  EXPECT_THAT(error_of(text), HasSubstr("unknown key 'trigger.whatever'; [trigger] takes: kind, "
                                        "phreatic_depth_m, bond_strength_factor, seepage_in_debris, ramp_s"));
}

TEST(ScenarioErrors, UnknownSection) {
  const std::string text = with("6output", "[ouput]\nfields = [\"depth\"]\n");
  const std::string e = error_of(text);
  EXPECT_THAT(e, HasSubstr(place(text, "[ouput]", 2) +
                           " unknown section 'ouput'; did you mean '[output]'?"));
}

TEST(ScenarioErrors, OutOfRangeNamesPlaceValueAndRange) {
  const std::string text = with("5run", "[run]\nduration_s = -5.0\n");
  EXPECT_THAT(error_of(text), HasSubstr(place(text, "duration_s", 14) +
                                        " run.duration_s = -5: out of range; valid: > 0 s"));
  const std::string damping = with("5run", "[run]\nlocal_damping = 1.0\n");
  EXPECT_THAT(error_of(damping),
              HasSubstr("run.local_damping = 1: out of range; valid: [0, 1)"));
  const std::string conv = with("4slope",
                                "[slope]\nmaterial = \"soil\"\nsource_from_m = 0.0\n"
                                "source_to_m = 10.0\nsoil_thickness_m = 1.0\n"
                                "erodible_bed_m = 0.0\nlateral_convergence = 0.5\n");
  EXPECT_THAT(error_of(conv),
              HasSubstr("slope.lateral_convergence = 0.5: out of range; valid: >= 1"));
}

TEST(ScenarioErrors, ArrayItemOutOfRangeAndItemCount) {
  const std::string text =
      with("5slope_extra", "[output]\nsnapshot_times_s = [1.0, -2.0]\n");
  EXPECT_THAT(error_of(text), HasSubstr("output.snapshot_times_s = [1, -2]: item 2 (= -2) "
                                        "out of range; valid: numbers, each >= 0 s"));
  const std::string marker =
      with("7markers", "[[markers]]\nname = \"v\"\nstation_m = 5.0\n"
                       "field_depth_range_m = [6.0]\n");
  EXPECT_THAT(error_of(marker), HasSubstr("markers[0].field_depth_range_m = [6]: has 1 item; "
                                          "valid: 2 numbers, each >= 0 m"));
}

TEST(ScenarioErrors, WrongType) {
  const std::string text = with("5run", "[run]\nduration_s = \"long\"\nthreads = 1.5\n");
  const std::string e = error_of(text);
  EXPECT_THAT(e, HasSubstr(place(text, "duration_s", 14) +
                           " run.duration_s = \"long\": wrong type: expected a number, got "
                           "string"));
  EXPECT_THAT(e, HasSubstr("run.threads = 1.5: wrong type: expected an integer, got "
                           "floating-point"));
  const std::string item = with("6output", "[output]\nsnapshot_times_s = [1.0, \"2\"]\n");
  EXPECT_THAT(error_of(item), HasSubstr("output.snapshot_times_s = [1, \"2\"]: wrong type: item 2 "
                                        "is string; expected an array of numbers"));
}

TEST(ScenarioErrors, MissingRequiredKeyAndSection) {
  const std::string text = with("1site", "[site]\ncrs = \"EPSG:32643\"\n");
  EXPECT_THAT(error_of(text), HasSubstr(place(text, "[site]") +
                                        " missing required key 'site.name'"));
  auto no_site = base_sections();
  no_site.erase("1site");
  EXPECT_THAT(error_of(join(no_site)),
              HasSubstr(testing::scenario_path().string() + ": missing required section [site]"));
  const std::string slope = with("4slope", "[slope]\nmaterial = \"soil\"\nsource_from_m = 0.0\n"
                                           "source_to_m = 10.0\nsoil_thickness_m = 1.0\n");
  const std::string e = error_of(slope);
  EXPECT_THAT(e, HasSubstr("missing required key 'slope.erodible_bed_m'"));
  EXPECT_THAT(e, HasSubstr("missing required key 'slope.lateral_convergence'"));
}

TEST(ScenarioErrors, EnumTypoSuggests) {
  const std::string text = with("5trigger", "[trigger]\nkind = \"saturaton\"\n");
  EXPECT_THAT(error_of(text),
              HasSubstr(place(text, "saturaton", 8) +
                        " trigger.kind = \"saturaton\": not an allowed value; valid: saturation | "
                        "phreatic_rise | bond_degradation; did you mean 'saturation'?"));
  const std::string fields = with("6output", "[output]\nfields = [\"depth\", \"velocty\"]\n");
  EXPECT_THAT(error_of(fields), HasSubstr("item 2 (\"velocty\") is not an allowed value"));
  EXPECT_THAT(error_of(fields), HasSubstr("did you mean 'velocity'?"));
}

TEST(ScenarioErrors, CrsIsAnEpsgCode) {
  for (const char* bad : {"UTM43N", "EPSG:", "EPSG:32643x", "epsg:32643"}) {
    const std::string text = with("1site", std::string("[site]\nname = \"t\"\ncrs = \"") + bad +
                                               "\"\n");
    EXPECT_THAT(error_of(text), HasSubstr("not an EPSG code; valid: 'EPSG:<code>'")) << bad;
  }
  EXPECT_EQ(testing::load_text(with("1site", "[site]\nname = \"t\"\ncrs = \"EPSG:4326\"\n"))
                .site.crs,
            "EPSG:4326");
}

TEST(ScenarioErrors, DminNotBelowDmax) {
  const std::string text = with("3materials", "[materials.soil]\ndmin_m = 0.2\ndmax_m = 0.1\n");
  EXPECT_THAT(error_of(text), HasSubstr(place(text, "dmin_m", 10) +
                                        " materials.soil.dmin_m = 0.2: must be < dmax_m = 0.1"));
  const std::string equal = with("3materials", "[materials.soil]\ndmin_m = 0.1\ndmax_m = 0.1\n");
  EXPECT_THAT(error_of(equal), HasSubstr("must be < dmax_m"));
}

TEST(ScenarioErrors, MissingFiles) {
  const std::string text = with("2transects", "[[transects]]\nid = \"a\"\ncsv = \"nope.csv\"\n");
  EXPECT_THAT(error_of(text),
              HasSubstr(place(text, "nope.csv", 7) + " transects[0].csv = \"nope.csv\": file not "
                        "found: " + (testing::work_folder() / "nope.csv").string()));
  try {
    load_scenario(testing::work_folder() / "absent.toml");
    ADD_FAILURE() << "no error for a missing scenario file";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr((testing::work_folder() / "absent.toml").string() +
                                    ": cannot open the scenario file"));
  }
}

TEST(ScenarioErrors, CsvXorDemAndLines) {
  const std::string both = with("2transects", "[[transects]]\nid = \"a\"\ncsv = \"p.csv\"\n"
                                              "dem = \"p.csv\"\nlines = \"p.csv\"\n");
  EXPECT_THAT(error_of(both), HasSubstr("transects[0]: give either csv, or dem + lines"));
  const std::string none = with("2transects", "[[transects]]\nid = \"a\"\n");
  EXPECT_THAT(error_of(none), HasSubstr("transects[0]: no profile"));
  const std::string half = with("2transects", "[[transects]]\nid = \"a\"\ndem = \"p.csv\"\n");
  EXPECT_THAT(error_of(half), HasSubstr("'dem' needs 'lines' too"));
}

// A transect id names its result folder (DIR/<id>): before this check, id = "../evil" wrote
// beside DIR, "a/b" into a subfolder and "" into DIR itself. Plain names load.
TEST(ScenarioErrors, TransectIdMustBeAPlainName) {
  for (const char* bad : {"../evil", "a/b", "", ".hidden", "a b", "..", "a:b"}) {
    const std::string text =
        with("2transects", std::string("[[transects]]\nid = \"") + bad + "\"\ncsv = \"p.csv\"\n");
    EXPECT_THAT(error_of(text), HasSubstr(place(text, "id =", 6) + " transects[0].id = \"" + bad +
                                          "\": not a plain name; valid: letters, digits"))
        << bad;
  }
  for (const char* good : {"a", "Malin-2014_axis.v2", "7"})
    EXPECT_NO_THROW(load_text(with("2transects", std::string("[[transects]]\nid = \"") + good +
                                                     "\"\ncsv = \"p.csv\"\n")))
        << good;
}

TEST(ScenarioErrors, MarkerChecks) {
  const std::string range =
      with("7markers", "[[markers]]\nname = \"v\"\nfrom_m = 1.0\nto_m = 2.0\n"
                       "field_depth_range_m = [8.0, 6.0]\n");
  EXPECT_THAT(error_of(range), HasSubstr("markers[0].field_depth_range_m = [8, 6]: lo > hi"));
  const std::string order =
      with("7markers", "[[markers]]\nname = \"v\"\nfrom_m = 3.0\nto_m = 2.0\n");
  EXPECT_THAT(error_of(order), HasSubstr("markers[0].to_m = 2: must be >= from_m = 3"));
  const std::string both =
      with("7markers", "[[markers]]\nname = \"v\"\nstation_m = 1.0\nfrom_m = 1.0\nto_m = 2.0\n");
  EXPECT_THAT(error_of(both), HasSubstr("give station_m, or from_m and to_m, not both"));
  const std::string outside =
      with("7markers", "[[markers]]\nname = \"v\"\nstation_m = 1.0\nfield_depth_m = 9.0\n"
                       "field_depth_range_m = [6.0, 8.0]\n");
  EXPECT_THAT(error_of(outside), HasSubstr("outside its field_depth_range_m [6, 8]"));
}

TEST(ScenarioErrors, MaterialReferenceMustExist) {
  const std::string text = with("4slope",
                                "[slope]\nmaterial = \"sol\"\nsource_from_m = 0.0\n"
                                "source_to_m = 10.0\nsoil_thickness_m = 1.0\n"
                                "erodible_bed_m = 0.0\nlateral_convergence = 1.0\n");
  EXPECT_THAT(error_of(text), HasSubstr("slope.material = \"sol\": no such material; defined: "
                                        "soil; did you mean 'soil'?"));
}

TEST(ScenarioErrors, LayersMustHoldOneParticle) {
  const std::string text = with("3materials", "[materials.soil]\ndmin_m = 1.2\ndmax_m = 2.0\n");
  EXPECT_THAT(error_of(text), HasSubstr("slope.soil_thickness_m = 1: thinner than one largest "
                                        "particle of material 'soil' (dmax_m = 2)"));
}

TEST(ScenarioErrors, SnapshotsWithinTheRun) {
  auto s = base_sections();
  s["5run"] = "[run]\nduration_s = 20.0\n";
  const std::string e = error_of(join(s));  // default snapshots go to 100 s
  EXPECT_THAT(e, HasSubstr("output.snapshot_times_s: item 2 (= 25 s) is after run.duration_s = "
                           "20 s (the default times; set output.snapshot_times_s)"));
}

TEST(ScenarioErrors, HookeNeedsStiffness) {
  const std::string text =
      with("3materials", "[materials.soil]\nlaw = \"hooke\"\ndmin_m = 0.1\ndmax_m = 0.2\n");
  const std::string e = error_of(text);
  EXPECT_THAT(e, HasSubstr("materials.soil.kn_n_m = 0: law 'hooke' needs a stiffness; valid: "
                           "> 0 N/m"));
  EXPECT_THAT(e, HasSubstr("materials.soil.kt_n_m = 0"));
}

TEST(ScenarioErrors, TriggerKeysOfAnotherKind) {
  const std::string text = with("5trigger", "[trigger]\nkind = \"saturation\"\n"
                                            "phreatic_depth_m = 0.5\n");
  EXPECT_THAT(error_of(text), HasSubstr("trigger.phreatic_depth_m: applies to kind = "
                                        "\"phreatic_rise\" only (kind is \"saturation\")"));
  // Weakening on wetting needs bonds to weaken.
  const std::string weakened = with("5trigger", "[trigger]\nkind = \"saturation\"\n"
                                                "bond_strength_factor = 0.5\n");
  EXPECT_THAT(error_of(weakened), HasSubstr("trigger.bond_strength_factor = 0.5: slope material "
                                            "'soil' has no bonds to weaken"));
  // bond_degradation needs bonds in the slope material
  const std::string unbonded = with("5trigger", "[trigger]\nkind = \"bond_degradation\"\n");
  EXPECT_THAT(error_of(unbonded), HasSubstr("slope material 'soil' has no bonds"));
}

TEST(ScenarioErrors, SyntaxErrorHasItsPlace) {
  const std::string text = with("5run", "[run]\nduration_s = = 3\n");
  EXPECT_THAT(error_of(text), HasSubstr(testing::scenario_path().string() + ":" +
                                        std::to_string(testing::line_of(text, "= =")) + ":"));
  EXPECT_THAT(error_of(text), HasSubstr("TOML syntax error"));
}

TEST(ScenarioErrors, AllProblemsReportedInFileOrder) {
  auto s = base_sections();
  s["5run"] = "[run]\nduration_s = -1.0\ndt_safety = 2.0\nsed = 3\n";
  s["5trigger"] = "[trigger]\nkind = \"rain\"\n";
  const std::string text = join(s);
  try {
    load_text(text);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 4u) << e.what();
    for (std::size_t i = 1; i < e.issues().size(); ++i)
      EXPECT_LT(e.issues()[i - 1].line, e.issues()[i].line);
    const std::string msg = e.what();
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 3) << msg;
    EXPECT_THAT(msg, HasSubstr("did you mean 'run.seed'?"));
  }
}

TEST(ScenarioErrors, AtMostTwentyShown) {
  std::string run = "[run]\n";
  for (int i = 0; i < 25; ++i) run += "bogus_" + std::to_string(i) + " = 1\n";
  const std::string e = error_of(with("5run", run));
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 20) << e;
  EXPECT_THAT(e, HasSubstr("... and 5 more problems"));
}

TEST(ScenarioErrors, NothingToRun) {
  auto s = base_sections();
  s.erase("2transects");
  s.erase("4slope");
  EXPECT_THAT(error_of(join(s)), HasSubstr("nothing to run"));
  auto t = base_sections();
  t.erase("4slope");
  EXPECT_THAT(error_of(join(t)), HasSubstr("[[transects]] given without a [slope] section"));
}

TEST(ScenarioErrors, SectionsInTheirDeclaredForm) {
  auto s = base_sections();
  s["2transects"] = "[transects]\nid = \"a\"\ncsv = \"p.csv\"\n";
  EXPECT_THAT(error_of(join(s)), HasSubstr("'transects' must be written as [[transects]]"));
  auto m = base_sections();
  m["3materials"] = "[materials]\nfric = 0.3\n";
  EXPECT_THAT(error_of(join(m)), HasSubstr("'materials.fric' must be a table written as "
                                           "[materials.fric]"));
}

TEST(ScenarioErrors, KernelValidationBecomesScenarioError) {
  MaterialSpec m;
  m.name = "x";
  m.density_kg_m3 = 1000.0;
  m.emod_pa = 1e6;
  m.kratio = 2.0;
  m.fric = -1.0;  // the loader would not let this through; to_kernel checks again
  EXPECT_THROW(to_kernel(m), ScenarioError);
}

}  // namespace
}  // namespace runout::scenario
