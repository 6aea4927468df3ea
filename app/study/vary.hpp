#pragma once
// `runout study --vary`: which scenario options a study varies, and a scenario with some
// options set to other values. An option is named by its dotted path as declared in
// app/scenario/schema.cpp ("run.dt_safety", "materials.soil.dmin_m", "transects[0].spacing_m"
// or "markers.field_depth_m" for every table of an array); its value is written as in a
// scenario file. The scenario text is parsed with toml++, the key set (its table created when
// missing), the table serialised again and loaded with scenario::load_scenario_text, so that
// every check and message of a scenario file applies to the value.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "app/scenario/scenario.hpp"

namespace runout::study {

/// One option set to a value; `value` is TOML value text ("0.6", "\"hooke\"", "[10, 20]");
/// text that is not a TOML value is taken as a string (so `kind=phreatic_rise` works).
struct Setting {
  std::string key;
  std::string value;
};

/// One --vary argument: `KEY=V1,V2,...`, or keys varied together,
/// `K1,K2=A1:A2,B1:B2,...` (each value a tuple, one part per key).
struct Vary {
  std::string argument;                         ///< as given, for messages
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  ///< values[i][k] = value i of keys[k]
};

/// Parses a --vary argument. Commas and colons inside brackets or quotes do not split.
/// Throws core::InputError naming the argument (messages start with `what`, by default
/// "--vary 'ARGUMENT'"): no '=', an empty key or value, a value with the wrong number of
/// ':' parts, a value given twice.
Vary parse_vary(const std::string& argument, const std::string& what = {});

/// The settings of each combination of several Vary: every combination (the grid, the first
/// Vary slowest), or with `zip` their values paired in order. Throws core::InputError when a
/// key is varied twice, or with `zip` when the Vary have different numbers of values; the
/// message starts with `what`.
std::vector<std::vector<Setting>> combinations(const std::vector<Vary>& varies, bool zip,
                                               const std::string& what);

/// A folder name for a combination: "dmin_m-0.6_dmax_m-1.0" (the keys' last parts, or the
/// full keys when `full_keys`); characters other than letters, digits, '.', '-', '_' become '_'.
std::string folder_of(const std::vector<Setting>& settings, bool full_keys);

/// A label for a combination: "dmin_m=0.6 dmax_m=1.0".
std::string label_of(const std::vector<Setting>& settings, bool full_keys);

/// Whether two of the keys share their last part (then folders and labels need full keys).
bool leaves_repeat(const std::vector<std::string>& keys);

/// The scenario text with each setting applied, as TOML. Throws core::InputError (the
/// message starts with `what`) when a key is not a path the schema has a place for: no such
/// material (with the nearest name), an array index out of range, a key that is not
/// SECTION.KEY, SECTION.NAME.KEY or SECTION[i].KEY.
std::string override_text(std::string_view toml_text, const std::vector<Setting>& settings,
                          const std::string& what);

/// override_text, then scenario::load_scenario_text(text, file): a problem with the values
/// becomes a core::InputError whose message starts with `what` and lists the scenario's own
/// messages (with its near-miss suggestions for unknown keys).
scenario::Scenario load_with(std::string_view toml_text, const std::filesystem::path& file,
                             const std::vector<Setting>& settings, const std::string& what);

}  // namespace runout::study
