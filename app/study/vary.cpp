#include "app/study/vary.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "app/scenario/options.hpp"
#include "core/error.hpp"

namespace runout::study {
namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

// Splits at `sep` outside brackets, braces and quotes (TOML arrays, inline tables, strings).
std::vector<std::string> split_top(std::string_view s, char sep) {
  std::vector<std::string> parts;
  int depth = 0;
  char quote = 0;
  std::string cur;
  for (char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == sep && depth == 0) {
      parts.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  parts.push_back(trim(cur));
  return parts;
}

[[noreturn]] void fail(const std::string& what, const std::string& message) {
  throw core::InputError(what + ": " + message);
}

const scenario::SectionSpec* find_section(std::string_view name) {
  for (const auto& s : scenario::scenario_schema())
    if (s.name == name) return &s;
  return nullptr;
}

// The value as a TOML node: `v = TEXT` parsed; text that is not a TOML value is a string.
toml::table value_table(const std::string& text) {
  try {
    toml::table t = toml::parse("v = " + text + "\n");
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert_or_assign("v", text);
  return t;
}

void assign(toml::table& tbl, const std::string& leaf, const std::string& value) {
  toml::table v = value_table(value);
  v.get("v")->visit([&](auto& node) { tbl.insert_or_assign(leaf, node); });
}

toml::table& table_at(toml::table& parent, const std::string& name) {
  if (toml::table* t = parent.get_as<toml::table>(name)) return *t;
  parent.insert_or_assign(name, toml::table{});
  return *parent.get_as<toml::table>(name);
}

void apply(toml::table& root, const Setting& s, const std::string& what) {
  const std::vector<std::string> parts = split_top(s.key, '.');
  for (const auto& p : parts)
    if (p.empty()) fail(what, fmt::format("'{}' is not an option name (an empty part between dots)", s.key));
  std::string section = parts[0];
  std::optional<std::size_t> index;
  if (const auto lb = section.find('['); lb != std::string::npos) {
    const auto rb = section.find(']', lb);
    const std::string digits = rb == std::string::npos ? "" : section.substr(lb + 1, rb - lb - 1);
    if (rb != section.size() - 1 || digits.empty() ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
      fail(what, fmt::format("'{}': an array index is written SECTION[i] with i = 0, 1, ...", s.key));
    index = std::stoul(digits);
    section = section.substr(0, lb);
  }
  const scenario::SectionSpec* spec = find_section(section);
  if (!spec) {
    // Not a section of the schema: put it in the file anyway, so that the scenario reader
    // reports it with its own suggestion ("unknown section 'rn'; did you mean '[run]'?").
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) t = &table_at(*t, i == 0 ? section : parts[i]);
    assign(*t, parts.back(), s.value);
    return;
  }
  using SK = scenario::SectionSpec;
  if (index && spec->kind != SK::ArrayOfTables)
    fail(what, fmt::format("'{}': {} is not an array of tables; write {}", s.key, spec->header(),
                           spec->kind == SK::Table ? section + ".KEY" : section + ".NAME.KEY"));
  switch (spec->kind) {
    case SK::Table: {
      if (parts.size() != 2)
        fail(what, fmt::format("'{}' is not an option: options of {} are written {}.KEY", s.key,
                               spec->header(), section));
      assign(table_at(root, section), parts[1], s.value);
      return;
    }
    case SK::NamedTables: {
      toml::table* named = root.get_as<toml::table>(section);
      std::vector<std::string> names;
      if (named)
        for (const auto& [k, v] : *named) names.emplace_back(k.str());
      const std::string defined = names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
      if (parts.size() != 3)
        fail(what, fmt::format("'{}' is not an option: options of {} are written {}.NAME.KEY "
                               "(defined: {})", s.key, spec->header(), section, defined));
      toml::table* t = named ? named->get_as<toml::table>(parts[1]) : nullptr;
      if (!t) {
        std::string msg = fmt::format("'{}': the scenario has no [{}.{}]; defined: {}", s.key,
                                      section, parts[1], defined);
        if (auto near = scenario::nearest(parts[1], names); !near.empty())
          msg += fmt::format("; did you mean '{}.{}.{}'?", section, near, parts[2]);
        fail(what, msg);
      }
      assign(*t, parts[2], s.value);
      return;
    }
    case SK::ArrayOfTables: {
      if (parts.size() != 2)
        fail(what, fmt::format("'{}' is not an option: options of {} are written {}[i].KEY (one "
                               "table) or {}.KEY (every table)", s.key, spec->header(), section,
                               section));
      toml::array* a = root.get_as<toml::array>(section);
      const std::size_t n = a ? a->size() : 0;
      if (n == 0) fail(what, fmt::format("'{}': the scenario has no {}", s.key, spec->header()));
      if (index && *index >= n)
        fail(what, fmt::format("'{}': index {} out of range; the scenario has {} {} (0 to {})",
                               s.key, *index, n, spec->header(), n - 1));
      for (std::size_t i = 0; i < n; ++i) {
        if (index && i != *index) continue;
        if (toml::table* t = a->get_as<toml::table>(i)) assign(*t, parts[1], s.value);
      }
      return;
    }
  }
}

}  // namespace

Vary parse_vary(const std::string& argument, const std::string& what_given) {
  Vary v;
  v.argument = argument;
  const std::string what = what_given.empty() ? "--vary '" + argument + "'" : what_given;
  const auto eq = argument.find('=');
  if (eq == std::string::npos)
    fail(what, "expected KEY=V1,V2,... (or K1,K2=A1:A2,B1:B2,... for keys varied together)");
  for (const std::string& k : split_top(argument.substr(0, eq), ',')) {
    if (k.empty()) fail(what, "an empty key name");
    if (std::any_of(k.begin(), k.end(), [](unsigned char c) { return std::isspace(c); }))
      fail(what, fmt::format("key '{}' has a space in it", k));
    if (std::find(v.keys.begin(), v.keys.end(), k) != v.keys.end())
      fail(what, fmt::format("key '{}' given twice", k));
    v.keys.push_back(k);
  }
  const std::string values = argument.substr(eq + 1);
  if (trim(values).empty()) fail(what, "no values after '='");
  std::set<std::vector<std::string>> seen;
  for (const std::string& item : split_top(values, ',')) {
    if (item.empty()) fail(what, "an empty value (two commas in a row, or one at the end)");
    std::vector<std::string> tuple =
        v.keys.size() == 1 ? std::vector<std::string>{item} : split_top(item, ':');
    if (tuple.size() != v.keys.size())
      fail(what, fmt::format("value '{}' has {} part{} but {} keys are varied together ({}); "
                             "write each value as {}", item, tuple.size(),
                             tuple.size() == 1 ? "" : "s", v.keys.size(),
                             fmt::join(v.keys, ","), fmt::join(std::vector<std::string>(
                                                                   v.keys.size(), "V"), ":")));
    for (const auto& p : tuple)
      if (p.empty()) fail(what, fmt::format("value '{}' has an empty part", item));
    if (!seen.insert(tuple).second) fail(what, fmt::format("value '{}' given twice", item));
    v.values.push_back(std::move(tuple));
  }
  return v;
}

std::vector<std::vector<Setting>> combinations(const std::vector<Vary>& varies, bool zip,
                                               const std::string& what) {
  std::vector<std::string> keys;
  for (const Vary& v : varies)
    for (const auto& k : v.keys) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end())
        fail(what, fmt::format("key '{}' is varied twice ('{}' and another)", k, v.argument));
      keys.push_back(k);
    }
  std::vector<std::vector<std::size_t>> combos;  // the value index of each Vary
  if (zip) {
    for (const Vary& v : varies)
      if (v.values.size() != varies.front().values.size())
        fail(what, fmt::format("paired in order (zip), every entry needs the same number of "
                               "values; '{}' has {}, '{}' has {}", varies.front().argument,
                               varies.front().values.size(), v.argument, v.values.size()));
    for (std::size_t i = 0; !varies.empty() && i < varies.front().values.size(); ++i)
      combos.push_back(std::vector<std::size_t>(varies.size(), i));
  } else {
    combos.push_back({});
    for (const Vary& v : varies) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& c : combos)
        for (std::size_t i = 0; i < v.values.size(); ++i) {
          auto d = c;
          d.push_back(i);
          next.push_back(std::move(d));
        }
      combos = std::move(next);
    }
  }
  std::vector<std::vector<Setting>> out;
  for (const auto& c : combos) {
    std::vector<Setting> settings;
    for (std::size_t a = 0; a < varies.size(); ++a)
      for (std::size_t k = 0; k < varies[a].keys.size(); ++k)
        settings.push_back({varies[a].keys[k], varies[a].values[c[a]][k]});
    out.push_back(std::move(settings));
  }
  return out;
}

namespace {
std::string leaf_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}
}  // namespace

bool leaves_repeat(const std::vector<std::string>& keys) {
  std::set<std::string> leaves;
  for (const auto& k : keys) leaves.insert(leaf_of(k));
  return leaves.size() != keys.size();
}

std::string folder_of(const std::vector<Setting>& settings, bool full_keys) {
  std::string name;
  for (const auto& s : settings) {
    if (!name.empty()) name += '_';
    name += (full_keys ? s.key : leaf_of(s.key)) + "-" + s.value;
  }
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  return name;
}

std::string label_of(const std::vector<Setting>& settings, bool full_keys) {
  std::vector<std::string> parts;
  for (const auto& s : settings) parts.push_back((full_keys ? s.key : leaf_of(s.key)) + "=" + s.value);
  return fmt::format("{}", fmt::join(parts, " "));
}

std::string override_text(std::string_view toml_text, const std::vector<Setting>& settings,
                          const std::string& what) {
  toml::table root;
  try {
    root = toml::parse(toml_text);
  } catch (const toml::parse_error& e) {
    fail(what, fmt::format("the scenario is not valid TOML: {}", e.description()));
  }
  for (const Setting& s : settings) apply(root, s, what);
  std::ostringstream out;
  out << root << '\n';
  return out.str();
}

scenario::Scenario load_with(std::string_view toml_text, const std::filesystem::path& file,
                             const std::vector<Setting>& settings, const std::string& what) {
  const std::string text = override_text(toml_text, settings, what);
  try {
    return scenario::load_scenario_text(text, file);
  } catch (const scenario::ScenarioError& e) {
    // Places refer to the serialised text, not the user's file: give the messages alone.
    std::string msg;
    for (const auto& is : e.issues()) msg += (msg.empty() ? "" : "; ") + is.message;
    fail(what, msg);
  }
}

}  // namespace runout::study
