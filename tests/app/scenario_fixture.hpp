#pragma once
// Helpers for scenario tests: a minimal valid scenario assembled from sections, written to
// a temporary folder next to an (empty) profile CSV, so that any one section can be replaced.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <unistd.h>

#include "app/scenario/scenario.hpp"

namespace runout::scenario::testing {

inline std::filesystem::path source_dir() { return RUNOUT_SOURCE_DIR; }

/// Sections of a small valid scenario, by name; tests replace or drop entries.
inline std::map<std::string, std::string> base_sections() {
  return {
      {"1site", "[site]\nname = \"test\"\n"},
      {"2transects", "[[transects]]\nid = \"a\"\ncsv = \"p.csv\"\n"},
      {"3materials", "[materials.soil]\ndmin_m = 0.1\ndmax_m = 0.2\n"},
      {"4slope",
       "[slope]\nmaterial = \"soil\"\nsource_from_m = 0.0\nsource_to_m = 10.0\n"
       "soil_thickness_m = 1.0\nerodible_bed_m = 0.0\nlateral_convergence = 1.0\n"},
  };
}

inline std::string join(const std::map<std::string, std::string>& sections) {
  std::string s;
  for (const auto& [k, v] : sections) s += v + "\n";
  return s;
}

/// A folder with p.csv in it; scenario texts are loaded as if they were <folder>/t.toml.
inline std::filesystem::path work_folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::path(::testing::TempDir()) / "runout_app_tests";
    std::filesystem::create_directories(d);
    // Written under a name of this process's own, then renamed: ctest runs test processes
    // in parallel in this folder, and one must never read the file half-written by another.
    const auto tmp = d / ("p.csv." + std::to_string(::getpid()));
    std::ofstream(tmp) << "x_m,z_m\n0,10\n10,0\n";
    std::filesystem::rename(tmp, d / "p.csv");
    return d;
  }();
  return dir;
}

inline std::filesystem::path scenario_path() { return work_folder() / "t.toml"; }

inline Scenario load_text(const std::string& text) {
  return load_scenario_text(text, scenario_path());
}

/// The ScenarioError message for `text` ("" and a test failure when it loads).
inline std::string error_of(const std::string& text) {
  try {
    load_text(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError for:\n" << text;
  return {};
}

/// 1-based line of the first occurrence of `needle` in `text`.
inline int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  if (pos == std::string::npos) return -1;
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n';
  return line;
}

/// "<folder>/t.toml:<line>:" for the line of `needle`.
inline std::string place(const std::string& text, const std::string& needle, int column = 1) {
  return scenario_path().string() + ":" + std::to_string(line_of(text, needle)) + ":" +
         std::to_string(column) + ":";
}

}  // namespace runout::scenario::testing
