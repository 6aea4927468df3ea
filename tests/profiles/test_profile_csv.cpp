// CSV profile reading: the Malin file, quoting, and every rejected input with a message
// that names the source, the line and the offending value.
#include <gtest/gtest.h>

#include <string>

#include "profiles/profile_csv.hpp"

namespace rp = runout::profiles;

namespace {

// Parses text expected to fail; returns the error message.
std::string error_of(const std::string& text) {
  try {
    rp::parse_profile_csv(text, "bad.csv");
  } catch (const rp::ProfileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ProfileError for:\n" << text;
  return {};
}

void expect_mentions(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

}  // namespace

TEST(ProfileCsv, ReadsTheMalinFileWithProvenanceAndQuotedCommas) {
  const rp::Profile p =
      rp::read_profile_csv(std::string(RUNOUT_DATA_DIR) + "/malin_profile_inferred.csv");
  ASSERT_EQ(p.size(), 14u);
  EXPECT_EQ(p.x_column, "x_from_crown_m");
  // Exact decimal values of the file (parsed by from_chars, correctly rounded).
  EXPECT_EQ(p.x.front(), -150.0);
  EXPECT_EQ(p.z.front(), 972.0);
  EXPECT_EQ(p.x[8], 270.0);
  EXPECT_EQ(p.z[8], 761.0);
  EXPECT_FALSE(p.bedrock.has_value());
  ASSERT_EQ(p.zones.size(), 14u);
  EXPECT_EQ(p.zones[3], "4/3");
  ASSERT_EQ(p.markers.size(), 14u);
  // This description holds two commas inside quotes.
  EXPECT_EQ(p.markers[4].name,
            "mid zone 3 (30 deg); source; exposed basalt 30-40 deg after failure");
  EXPECT_EQ(p.markers[0].name,
            "hilltop / plateau edge (unfailed; drains toward slide area per GSI)");
  ASSERT_FALSE(p.comments.empty());
  bool says_not_digitised = false;
  for (const auto& c : p.comments) says_not_digitised |= c.find("NOT a") != std::string::npos;
  EXPECT_TRUE(says_not_digitised);
}

TEST(ProfileCsv, ParsesOptionalColumnsAndQuotes) {
  const rp::Profile p = rp::parse_profile_csv(
      "# test\nstation_m,z_m,soil_thickness_m,phreatic_m,marker,slope_deg\n"
      "0,10,1.5,9,\"a, \"\"quoted\"\" name\",5\n10,9,2,8.5,,6\r\n",
      "t.csv");
  ASSERT_EQ(p.size(), 2u);
  ASSERT_TRUE(p.bedrock.has_value());
  EXPECT_DOUBLE_EQ((*p.bedrock)[0], 8.5);
  EXPECT_DOUBLE_EQ((*p.bedrock)[1], 7.0);
  ASSERT_TRUE(p.phreatic.has_value());
  EXPECT_DOUBLE_EQ((*p.phreatic)[1], 8.5);
  ASSERT_EQ(p.markers.size(), 1u);
  EXPECT_EQ(p.markers[0].name, "a, \"quoted\" name");
  ASSERT_EQ(p.extra.count("slope_deg"), 1u);
  EXPECT_DOUBLE_EQ(p.extra.at("slope_deg")[1], 6.0);
}

TEST(ProfileCsv, RejectsDuplicateStation) {
  expect_mentions(error_of("x_m,z_m\n0,1\n5,2\n5,3\n"),
                  {"bad.csv:4", "'5'", "duplicates", "line 3"});
}

TEST(ProfileCsv, RejectsUnsortedStationAsOverhang) {
  expect_mentions(error_of("x_m,z_m\n0,1\n5,2\n4.5,3\n"),
                  {"bad.csv:4", "x_m", "'4.5'", "strictly increasing", "overhang"});
}

TEST(ProfileCsv, RejectsNaNAndNonNumeric) {
  expect_mentions(error_of("x_m,z_m\n0,1\n5,nan\n"), {"bad.csv:3", "z_m", "'nan'", "finite"});
  expect_mentions(error_of("x_m,z_m\n0,1\n5,12a\n"), {"bad.csv:3", "z_m", "'12a'", "not a number"});
  expect_mentions(error_of("x_m,z_m\n0,1\n,2\n"), {"bad.csv:3", "x_m", "empty"});
}

TEST(ProfileCsv, RejectsBedrockAboveGround) {
  expect_mentions(error_of("x_m,z_m,bedrock_m\n0,10,9\n5,10,10.5\n"),
                  {"bad.csv:3", "bedrock_m", "'10.5'", "above the ground", "station 5"});
  expect_mentions(error_of("x_m,z_m,soil_thickness_m\n0,10,1\n5,10,-0.2\n"),
                  {"bad.csv:3", "soil_thickness_m", "'-0.2'", ">= 0"});
}

TEST(ProfileCsv, RejectsFewerThanTwoPoints) {
  expect_mentions(error_of("x_m,z_m\n0,1\n"), {"bad.csv", "1 data point", "at least 2"});
  expect_mentions(error_of("# only a comment\n"), {"bad.csv", "no header"});
}

TEST(ProfileCsv, RejectsColumnsWithoutUnit) {
  expect_mentions(error_of("x_m,elevation\n0,1\n1,2\n"),
                  {"bad.csv:1", "'elevation'", "elevation_m"});
  expect_mentions(error_of("x_m,z_m,depth_ft\n0,1,2\n1,2,3\n"),
                  {"bad.csv:1", "'depth_ft'", "unit"});
}

TEST(ProfileCsv, RejectsMissingColumnsAndBadRows) {
  expect_mentions(error_of("z_m\n1\n2\n"), {"bad.csv:1", "station"});
  expect_mentions(error_of("x_m,z_m,description\n0,1,a,b\n"), {"bad.csv:2", "4 fields", "quote"});
  expect_mentions(error_of("x_m,z_m,description\n0,1,\"open\n"), {"bad.csv:2", "unterminated"});
  expect_mentions(error_of("x_m,z_m,bedrock_m,soil_thickness_m\n0,1,0,1\n"), {"both"});
}

TEST(ProfileCsv, MissingFileIsAnError) {
  EXPECT_THROW(rp::read_profile_csv("/nonexistent/profile.csv"), rp::ProfileError);
}
