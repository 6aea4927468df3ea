#pragma once
// Declarations of scenario options, and the generic reader they drive (style-anchors 5, 7).
// Each option is declared once (key, unit, kind, default, valid range or values, whether it
// is required, description) in schema.cpp. The same declaration checks a TOML file, words
// the error messages, fills in defaults and renders `runout help scenario`.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <toml++/toml.h>

namespace runout::scenario {

/// A value of any option kind; monostate = no value (an optional option that was not given).
using Value = std::variant<std::monostate, double, std::int64_t, bool, std::string,
                           std::vector<double>, std::vector<std::string>>;

/// One end of a valid range.
struct Bound {
  double value = 0.0;
  bool inclusive = true;
};

struct OptionSpec {
  enum Kind { Number, Integer, Bool, String, Enum, NumberArray, StringArray };

  /// Dotted path: "run.duration_s", "materials.*.fric" (any material name), "transects[].id"
  /// (each table of the array). Names carry their unit (_m, _s, _pa, _deg ...).
  std::string key;
  std::string unit;  ///< SI unit for help and messages; "" for dimensionless or text
  Kind kind = Number;
  Value default_value;  ///< monostate: no default (required, or optional without a value)
  std::optional<Bound> min;  ///< numbers; for arrays, each element
  std::optional<Bound> max;
  std::vector<std::string> allowed;  ///< Enum values; for StringArray, each element
  std::size_t min_items = 0;         ///< arrays
  std::size_t max_items = std::numeric_limits<std::size_t>::max();
  bool required = false;  ///< must be given when its section is present
  bool path = false;      ///< String: a file path, relative to the scenario's folder; must exist
  std::string description;

  /// The name inside its section ("duration_s" for "run.duration_s").
  [[nodiscard]] std::string_view leaf() const;
  /// Plain-text rendering of the default ("100", "[15, 25, 35]", "" when none).
  [[nodiscard]] std::string default_text() const;
  /// What is valid, in words ("> 0", "[0, 1)", "linear | hooke", "2 numbers, each >= 0").
  [[nodiscard]] std::string valid_text() const;
  /// Kind in words ("a number", "an array of strings").
  [[nodiscard]] std::string kind_text() const;
};

struct SectionSpec {
  enum Kind {
    Table,          ///< [run]
    ArrayOfTables,  ///< [[transects]]
    NamedTables,    ///< [materials.NAME]
  };
  std::string name;  ///< "run", "transects", "materials"
  Kind kind = Table;
  bool required = false;  ///< the file must contain the section
  std::string description;
  std::vector<OptionSpec> options;

  /// How the section is written in a file: "[run]", "[[transects]]", "[materials.NAME]".
  [[nodiscard]] std::string header() const;
  [[nodiscard]] const OptionSpec* find(std::string_view leaf) const;
};

/// The whole declaration table, in schema.cpp.
const std::vector<SectionSpec>& scenario_schema();

/// Restricted Damerau-Levenshtein distance (insertions, deletions, substitutions and
/// transpositions of neighbours each cost 1).
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The candidate nearest to `word` if it is near enough to be a likely typo, else "".
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

/// A problem found in a file, with its place (line 0: no place in the file).
struct Issue {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string message;
};

/// All values of one section instance after checking: given, or the declared default.
class SectionValues {
 public:
  SectionValues(const SectionSpec& spec, std::string path, std::uint32_t line,
                std::uint32_t column);

  [[nodiscard]] const SectionSpec& spec() const { return *spec_; }
  /// Instance path for messages: "run", "transects[0]", "materials.malin_field".
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint32_t line() const { return line_; }
  [[nodiscard]] std::uint32_t column() const { return column_; }

  // Typed access by leaf name. Asking for an undeclared key, or with the wrong kind, is a
  // programming error (std::logic_error). Each read is recorded; see unread().
  [[nodiscard]] double number(std::string_view leaf) const;
  [[nodiscard]] std::optional<double> optional_number(std::string_view leaf) const;
  [[nodiscard]] std::int64_t integer(std::string_view leaf) const;
  [[nodiscard]] bool boolean(std::string_view leaf) const;
  /// String, Enum, or a path (then absolute and normalised).
  [[nodiscard]] std::string text(std::string_view leaf) const;
  [[nodiscard]] std::vector<double> numbers(std::string_view leaf) const;
  [[nodiscard]] std::vector<std::string> texts(std::string_view leaf) const;

  /// The key was given in the file (not defaulted).
  [[nodiscard]] bool given(std::string_view leaf) const;
  /// The key was given or defaulted, and passed its own checks (use before cross checks).
  [[nodiscard]] bool ok(std::string_view leaf) const;
  /// Place of the key in the file, or of the section when the key was not given.
  [[nodiscard]] Issue place(std::string_view leaf) const;

  /// Declared keys that no accessor has read (the loader checks this is empty).
  [[nodiscard]] std::vector<std::string> unread() const;

  /// Records a value (the generic reader uses this).
  void set(std::string_view leaf, Value v, bool given, bool ok, std::uint32_t line,
           std::uint32_t column);
  /// All values as JSON (null for no value).
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  struct Entry {
    Value value;
    bool given = false;
    bool ok = true;
    std::uint32_t line = 0;
    std::uint32_t column = 0;
  };
  const Entry& entry(std::string_view leaf, OptionSpec::Kind kind) const;

  const SectionSpec* spec_;
  std::string path_;
  std::uint32_t line_;
  std::uint32_t column_;
  std::map<std::string, Entry, std::less<>> entries_;
  mutable std::set<std::string, std::less<>> read_;
};

/// The checked content of a file, by section name; sections absent from the file have no
/// entry, except Table sections, which always have one (with defaults) so that a missing
/// optional section reads as all its defaults.
struct ParsedFile {
  std::map<std::string, std::vector<SectionValues>, std::less<>> sections;
  std::vector<Issue> issues;
  /// Table sections actually written in the file.
  std::set<std::string, std::less<>> present;

  [[nodiscard]] const std::vector<SectionValues>& all(std::string_view section) const;
  [[nodiscard]] const SectionValues& one(std::string_view section) const;
};

/// Checks `root` against `schema`: unknown sections and keys (with a suggestion), kinds,
/// ranges, allowed values, item counts, required keys and sections, and that path options
/// name existing files (relative paths are taken from `folder`). Never throws for bad input:
/// every problem becomes an Issue.
ParsedFile read_with_schema(const toml::table& root, const std::vector<SectionSpec>& schema,
                            const std::filesystem::path& folder);

}  // namespace runout::scenario
