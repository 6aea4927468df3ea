// `runout help scenario` is generated from the declarations: every declared key appears
// exactly once, under its section; docs/scenario.md carries the same table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "app/scenario/help.hpp"
#include "app/scenario/options.hpp"
#include "scenario_fixture.hpp"

namespace runout::scenario {
namespace {

/// Rows of the plain-text help: section header -> first word of each key row.
std::map<std::string, std::vector<std::string>> rows_by_section(const std::string& help) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(help);
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') {
      section = line.substr(0, line.find(' '));
      out[section];
      continue;
    }
    // Key rows are indented by exactly two spaces; descriptions by more.
    if (section.empty() || line.size() < 3 || line.rfind("  ", 0) != 0 || line[2] == ' ')
      continue;
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first != "key") out[section].push_back(first);
  }
  return out;
}

TEST(ScenarioHelp, ListsEveryDeclaredKeyOnce) {
  const auto rows = rows_by_section(scenario_help());
  std::size_t declared = 0, listed = 0;
  for (const auto& s : scenario_schema()) {
    SCOPED_TRACE(s.header());
    ASSERT_TRUE(rows.count(s.header()));
    const auto& r = rows.at(s.header());
    listed += r.size();
    for (const auto& o : s.options) {
      ++declared;
      EXPECT_EQ(std::count(r.begin(), r.end(), std::string(o.leaf())), 1) << o.key;
    }
  }
  EXPECT_EQ(listed, declared);
  EXPECT_EQ(rows.size(), scenario_schema().size());
}

/// Runs of white space as one space (help wraps long cells).
std::string squeezed(const std::string& s) {
  std::istringstream in(s);
  std::string word, out;
  while (in >> word) out += (out.empty() ? "" : " ") + word;
  return out;
}

TEST(ScenarioHelp, RowsShowUnitDefaultAndRange) {
  const std::string help = squeezed(scenario_help());
  for (const auto& s : scenario_schema())
    for (const auto& o : s.options) {
      SCOPED_TRACE(o.key);
      EXPECT_NE(help.find(squeezed(o.valid_text())), std::string::npos);
      if (!o.required && !o.default_text().empty()) {
        EXPECT_NE(help.find(squeezed(o.default_text())), std::string::npos);
      }
      if (!o.unit.empty()) {
        EXPECT_NE(help.find(std::string(o.leaf()) + " " + o.unit + " "), std::string::npos);
      }
    }
}

TEST(ScenarioHelp, SchemaIsConsistent) {
  std::set<std::string> keys;
  for (const auto& s : scenario_schema())
    for (const auto& o : s.options) {
      SCOPED_TRACE(o.key);
      EXPECT_TRUE(keys.insert(o.key).second) << "declared twice";
      EXPECT_FALSE(o.description.empty());
      const std::string prefix = s.kind == SectionSpec::Table           ? s.name + "."
                                 : s.kind == SectionSpec::ArrayOfTables ? s.name + "[]."
                                                                        : s.name + ".*.";
      EXPECT_EQ(o.key.rfind(prefix, 0), 0u) << "key outside its section";
      EXPECT_FALSE(o.required && !std::holds_alternative<std::monostate>(o.default_value))
          << "required with a default";
      if (o.kind == OptionSpec::Enum) {
        EXPECT_FALSE(o.allowed.empty());
        if (const auto* d = std::get_if<std::string>(&o.default_value)) {
          EXPECT_NE(std::find(o.allowed.begin(), o.allowed.end(), *d), o.allowed.end());
        }
      }
      if (const auto* d = std::get_if<double>(&o.default_value)) {
        if (o.min) {
          EXPECT_TRUE(o.min->inclusive ? *d >= o.min->value : *d > o.min->value);
        }
        if (o.max) {
          EXPECT_TRUE(o.max->inclusive ? *d <= o.max->value : *d < o.max->value);
        }
      }
    }
}

TEST(ScenarioHelp, DocsCarryTheGeneratedTable) {
  const auto doc_path = testing::source_dir() / "docs" / "scenario.md";
  std::ifstream in(doc_path);
  ASSERT_TRUE(in) << doc_path;
  std::stringstream ss;
  ss << in.rdbuf();
  std::string doc = ss.str();
  const std::string begin = "<!-- BEGIN scenario_help_markdown() -->\n";
  const std::string end = "<!-- END scenario_help_markdown() -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::string current = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string expected = scenario_help_markdown();
  if (current != expected && std::getenv("RUNOUT_UPDATE_DOCS")) {
    doc.replace(b + begin.size(), e - b - begin.size(), expected);
    std::ofstream(doc_path) << doc;
    GTEST_SKIP() << "updated " << doc_path;
  }
  EXPECT_EQ(current, expected) << "docs/scenario.md is out of date; run the test with "
                                  "RUNOUT_UPDATE_DOCS=1 to regenerate its option table";
}

}  // namespace
}  // namespace runout::scenario
