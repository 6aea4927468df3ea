// The generic parts of the declaration registry: edit distance, suggestions, rendering of
// defaults and valid ranges.
#include <gtest/gtest.h>

#include "app/scenario/options.hpp"

namespace runout::scenario {
namespace {

TEST(Options, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("duration_s", "durration_s"), 1u);  // insertion
  EXPECT_EQ(edit_distance("fric", "firc"), 1u);               // transposition
  EXPECT_EQ(edit_distance("seed", "sed"), 1u);                // deletion
}

TEST(Options, NearestOnlyForLikelyTypos) {
  const std::vector<std::string> c{"duration_s", "dt_s", "dt_safety", "threads", "seed"};
  EXPECT_EQ(nearest("durration_s", c), "duration_s");
  EXPECT_EQ(nearest("Duration_S", c), "duration_s");  // case is ignored
  EXPECT_EQ(nearest("thread", c), "threads");
  EXPECT_EQ(nearest("gravity", c), "");
  EXPECT_EQ(nearest("x", c), "");
  EXPECT_EQ(nearest("anything", {}), "");
}

TEST(Options, Rendering) {
  OptionSpec o;
  o.key = "run.dt_safety";
  o.kind = OptionSpec::Number;
  o.default_value = 0.5;
  o.min = Bound{0.0, false};
  o.max = Bound{1.0, true};
  EXPECT_EQ(o.leaf(), "dt_safety");
  EXPECT_EQ(o.default_text(), "0.5");
  EXPECT_EQ(o.valid_text(), "(0, 1]");
  o.max.reset();
  EXPECT_EQ(o.valid_text(), "> 0");
  o.default_value = 1e8;
  EXPECT_EQ(o.default_text(), "1e+08");
  o.default_value = 36000.0;
  EXPECT_EQ(o.default_text(), "36000");
  o.default_value = 0.555;
  EXPECT_EQ(o.default_text(), "0.555");

  OptionSpec e;
  e.key = "trigger.kind";
  e.kind = OptionSpec::Enum;
  e.default_value = std::string{"a"};
  e.allowed = {"a", "b"};
  EXPECT_EQ(e.valid_text(), "a | b");
  EXPECT_EQ(e.default_text(), "\"a\"");

  OptionSpec r;
  r.key = "markers[].field_depth_range_m";
  r.unit = "m";
  r.kind = OptionSpec::NumberArray;
  r.min = Bound{0.0, true};
  r.min_items = 2;
  r.max_items = 2;
  EXPECT_EQ(r.valid_text(), "2 numbers, each >= 0");
  EXPECT_EQ(r.default_text(), "");
}

TEST(Options, SectionHeaders) {
  EXPECT_EQ((SectionSpec{"run", SectionSpec::Table, false, "", {}}).header(), "[run]");
  EXPECT_EQ((SectionSpec{"markers", SectionSpec::ArrayOfTables, false, "", {}}).header(),
            "[[markers]]");
  EXPECT_EQ((SectionSpec{"materials", SectionSpec::NamedTables, false, "", {}}).header(),
            "[materials.NAME]");
}

}  // namespace
}  // namespace runout::scenario
