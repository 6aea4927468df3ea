#include "app/scenario/options.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

namespace runout::scenario {
namespace {

/// Shortest text that reads back as the same double; %g style when that is shorter.
std::string number_text(double v) {
  std::string exact = fmt::format("{}", v);
  std::string g = fmt::format("{:g}", v);
  if (g.size() < exact.size() && std::stod(g) == v) return g;
  return exact;
}

std::string bound_text(const Bound& b) { return number_text(b.value); }

std::string range_text(const OptionSpec& o) {
  if (o.min && o.max)
    return fmt::format("{}{}, {}{}", o.min->inclusive ? "[" : "(", bound_text(*o.min),
                       bound_text(*o.max), o.max->inclusive ? "]" : ")");
  if (o.min) return fmt::format("{} {}", o.min->inclusive ? ">=" : ">", bound_text(*o.min));
  if (o.max) return fmt::format("{} {}", o.max->inclusive ? "<=" : "<", bound_text(*o.max));
  return "";
}

bool in_range(const OptionSpec& o, double v) {
  if (o.min && (o.min->inclusive ? v < o.min->value : v <= o.min->value)) return false;
  if (o.max && (o.max->inclusive ? v > o.max->value : v >= o.max->value)) return false;
  return true;
}

std::string node_text(const toml::node& n) {
  std::ostringstream s;
  if (const auto* v = n.as_floating_point()) {
    s << number_text(v->get());
  } else if (const auto* a = n.as_array()) {
    s << '[';
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i) s << ", ";
      s << node_text(*a->get(i));
    }
    s << ']';
  } else if (const auto* str = n.as_string()) {
    s << '"';
    for (char c : str->get()) {
      if (c == '"' || c == '\\') s << '\\';
      s << c;
    }
    s << '"';
  } else if (n.is_table()) {
    s << "{...}";
  } else {
    n.visit([&](const auto& x) { s << x; });
  }
  return s.str();
}

std::string type_text(const toml::node& n) {
  std::ostringstream s;
  s << n.type();
  return s.str();
}

std::string quoted_list(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += " | ";
    out += v[i];
  }
  return out;
}

Issue at(const toml::node& n, std::string message) {
  return {n.source().begin.line, n.source().begin.column, std::move(message)};
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

struct Checked {
  Value value;
  bool ok = true;
};

/// Checks one number against the option's range; "" when valid.
std::string number_problem(const OptionSpec& o, double v) {
  if (!std::isfinite(v)) return "not a finite number";
  if (!in_range(o, v)) return "out of range";
  return "";
}

std::string valid_with_unit(const OptionSpec& o) {
  std::string v = o.valid_text();
  if (!o.unit.empty() && (o.min || o.max)) v += " " + o.unit;
  return v;
}

Checked check_value(const OptionSpec& o, const std::string& key, const toml::node& n,
                    const std::filesystem::path& folder, std::vector<Issue>& issues) {
  const std::string shown = node_text(n);
  auto fail = [&](const std::string& problem) {
    issues.push_back(at(n, fmt::format("{} = {}: {}; valid: {}", key, shown, problem,
                                       valid_with_unit(o))));
    return Checked{o.default_value, false};
  };
  auto wrong_type = [&]() {
    issues.push_back(at(n, fmt::format("{} = {}: wrong type: expected {}, got {}", key, shown,
                                       o.kind_text(), type_text(n))));
    return Checked{o.default_value, false};
  };
  auto wrong_item = [&](std::size_t i, const toml::node& item) {
    issues.push_back(at(n, fmt::format("{} = {}: wrong type: item {} is {}; expected {}", key,
                                       shown, i + 1, type_text(item), o.kind_text())));
    return Checked{o.default_value, false};
  };
  auto as_number = [](const toml::node& x) -> std::optional<double> {
    if (const auto* f = x.as_floating_point()) return f->get();
    if (const auto* i = x.as_integer()) return static_cast<double>(i->get());
    return std::nullopt;
  };
  auto check_count = [&](std::size_t count) -> std::string {
    if (count < o.min_items || count > o.max_items)
      return fmt::format("has {} item{}", count, count == 1 ? "" : "s");
    return "";
  };

  switch (o.kind) {
    case OptionSpec::Number: {
      const auto v = as_number(n);
      if (!v) return wrong_type();
      if (auto p = number_problem(o, *v); !p.empty()) return fail(p);
      return {*v, true};
    }
    case OptionSpec::Integer: {
      const auto* i = n.as_integer();
      if (!i) return wrong_type();
      const auto v = i->get();
      if (!in_range(o, static_cast<double>(v))) return fail("out of range");
      return {v, true};
    }
    case OptionSpec::Bool: {
      const auto* b = n.as_boolean();
      if (!b) return wrong_type();
      return {b->get(), true};
    }
    case OptionSpec::String:
    case OptionSpec::Enum: {
      const auto* s = n.as_string();
      if (!s) return wrong_type();
      std::string v = s->get();
      if (o.kind == OptionSpec::Enum &&
          std::find(o.allowed.begin(), o.allowed.end(), v) == o.allowed.end()) {
        std::string problem = "not an allowed value";
        issues.push_back(at(n, fmt::format("{} = {}: {}; valid: {}", key, shown, problem,
                                           o.valid_text())));
        if (auto near = nearest(v, o.allowed); !near.empty())
          issues.back().message += fmt::format("; did you mean '{}'?", near);
        return {o.default_value, false};
      }
      if (o.path) {
        if (v.empty()) return fail("empty path");
        std::filesystem::path p(v);
        if (p.is_relative()) p = folder / p;
        p = p.lexically_normal();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(p, ec)) {
          issues.push_back(at(
              n, fmt::format("{} = {}: file not found: {} (relative paths start at the "
                             "scenario file's folder)",
                             key, shown, p.string())));
          return {std::string{}, false};
        }
        return {p.string(), true};
      }
      return {std::move(v), true};
    }
    case OptionSpec::NumberArray: {
      const auto* a = n.as_array();
      if (!a) return wrong_type();
      std::vector<double> out;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto v = as_number(*a->get(i));
        if (!v) return wrong_item(i, *a->get(i));
        if (auto p = number_problem(o, *v); !p.empty())
          return fail(fmt::format("item {} (= {}) {}", i + 1, node_text(*a->get(i)), p));
        out.push_back(*v);
      }
      if (auto p = check_count(out.size()); !p.empty()) return fail(p);
      return {std::move(out), true};
    }
    case OptionSpec::StringArray: {
      const auto* a = n.as_array();
      if (!a) return wrong_type();
      std::vector<std::string> out;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto* s = a->get(i)->as_string();
        if (!s) return wrong_item(i, *a->get(i));
        const std::string& v = s->get();
        if (!o.allowed.empty() &&
            std::find(o.allowed.begin(), o.allowed.end(), v) == o.allowed.end()) {
          issues.push_back(at(n, fmt::format("{} = {}: item {} (\"{}\") is not an allowed "
                                             "value; valid: {}",
                                             key, shown, i + 1, v, o.valid_text())));
          if (auto near = nearest(v, o.allowed); !near.empty())
            issues.back().message += fmt::format("; did you mean '{}'?", near);
          return {o.default_value, false};
        }
        out.push_back(v);
      }
      if (auto p = check_count(out.size()); !p.empty()) return fail(p);
      return {std::move(out), true};
    }
  }
  return wrong_type();
}

/// "output.snapshot_times_s" for a key given in the wrong section, else "".
std::string same_leaf_elsewhere(std::string_view leaf, const SectionSpec* here,
                                const std::vector<SectionSpec>& schema) {
  for (const auto& s : schema) {
    if (&s == here) continue;
    if (s.find(leaf)) {
      if (s.kind == SectionSpec::Table) return fmt::format("{}.{}", s.name, leaf);
      return fmt::format("{} in {}", leaf, s.header());
    }
  }
  return "";
}

void read_section(const SectionSpec& spec, const toml::table* t, std::string path,
                  const toml::source_region& where, const std::vector<SectionSpec>& schema,
                  const std::filesystem::path& folder, ParsedFile& out) {
  SectionValues sv(spec, path, where.begin.line, where.begin.column);
  if (t) {
    std::vector<std::string> leaves;
    for (const auto& o : spec.options) leaves.emplace_back(o.leaf());
    for (const auto& [k, node] : *t) {
      const std::string_view leaf = k.str();
      if (spec.find(leaf)) continue;
      std::string msg = fmt::format("unknown key '{}.{}'", path, leaf);
      if (auto near = nearest(leaf, leaves); !near.empty())
        msg += fmt::format("; did you mean '{}.{}'?", path, near);
      else if (auto other = same_leaf_elsewhere(leaf, &spec, schema); !other.empty())
        msg += fmt::format("; did you mean '{}'?", other);
      else
        msg += fmt::format("; {} takes: {}", spec.header(), fmt::join(leaves, ", "));
      const auto& src = k.source().begin.line ? k.source() : node.source();
      out.issues.push_back({src.begin.line, src.begin.column, std::move(msg)});
    }
  }
  for (const auto& o : spec.options) {
    const std::string leaf(o.leaf());
    const std::string key = fmt::format("{}.{}", path, leaf);
    const toml::node* n = t ? t->get(leaf) : nullptr;
    if (!n) {
      if (o.required)
        out.issues.push_back({where.begin.line, where.begin.column,
                              fmt::format("missing required key '{}' ({}{}: {})", key,
                                          o.kind_text(), o.unit.empty() ? "" : " [" + o.unit + "]",
                                          o.description)});
      sv.set(leaf, o.default_value, false, !o.required, where.begin.line, where.begin.column);
      continue;
    }
    Checked c = check_value(o, key, *n, folder, out.issues);
    sv.set(leaf, std::move(c.value), true, c.ok, n->source().begin.line,
           n->source().begin.column);
  }
  out.sections[spec.name].push_back(std::move(sv));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// OptionSpec, SectionSpec

std::string_view OptionSpec::leaf() const {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string_view(key) : std::string_view(key).substr(dot + 1);
}

std::string OptionSpec::default_text() const {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return "";
        } else if constexpr (std::is_same_v<T, double>) {
          return number_text(v);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "\"" + v + "\"";
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::vector<std::string> parts;
          for (double x : v) parts.push_back(number_text(x));
          return fmt::format("[{}]", fmt::join(parts, ", "));
        } else {
          std::vector<std::string> parts;
          for (const auto& x : v) parts.push_back("\"" + x + "\"");
          return fmt::format("[{}]", fmt::join(parts, ", "));
        }
      },
      default_value);
}

std::string OptionSpec::valid_text() const {
  switch (kind) {
    case Number:
    case Integer: {
      std::string r = range_text(*this);
      if (kind == Integer) return r.empty() ? "integer" : "integer " + r;
      return r.empty() ? "any number" : r;
    }
    case Bool:
      return "true | false";
    case String:
      return path ? "path to an existing file" : "text";
    case Enum:
      return quoted_list(allowed);
    case NumberArray:
    case StringArray: {
      std::string count;
      if (min_items == max_items)
        count = fmt::format("{} {}", min_items, kind == NumberArray ? "numbers" : "strings");
      else if (max_items == std::numeric_limits<std::size_t>::max())
        count = min_items > 0 ? fmt::format(">= {} {}", min_items,
                                            kind == NumberArray ? "numbers" : "strings")
                              : (kind == NumberArray ? "numbers" : "strings");
      else
        count = fmt::format("{}-{} {}", min_items, max_items,
                            kind == NumberArray ? "numbers" : "strings");
      std::string each = kind == NumberArray ? range_text(*this) : quoted_list(allowed);
      return each.empty() ? count : fmt::format("{}, each {}", count, each);
    }
  }
  return "";
}

std::string OptionSpec::kind_text() const {
  switch (kind) {
    case Number: return "a number";
    case Integer: return "an integer";
    case Bool: return "true or false";
    case String: return path ? "a path (string)" : "a string";
    case Enum: return "a string";
    case NumberArray: return "an array of numbers";
    case StringArray: return "an array of strings";
  }
  return "";
}

std::string SectionSpec::header() const {
  switch (kind) {
    case Table: return "[" + name + "]";
    case ArrayOfTables: return "[[" + name + "]]";
    case NamedTables: return "[" + name + ".NAME]";
  }
  return name;
}

const OptionSpec* SectionSpec::find(std::string_view leaf) const {
  for (const auto& o : options)
    if (o.leaf() == leaf) return &o;
  return nullptr;
}

// ---------------------------------------------------------------------------------------
// Suggestions

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto D = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) D(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) D(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      D(i, j) = std::min({D(i - 1, j) + 1, D(i, j - 1) + 1, D(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        D(i, j) = std::min(D(i, j), D(i - 2, j - 2) + 1);
    }
  return D(n, m);
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string w = lower(word);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // A likely typo: about one edit per four characters, at least 1, at most 3.
  const std::size_t limit = std::clamp<std::size_t>(word.size() / 4, 1, 3);
  return best_d <= limit ? best : std::string{};
}

// ---------------------------------------------------------------------------------------
// SectionValues

SectionValues::SectionValues(const SectionSpec& spec, std::string path, std::uint32_t line,
                             std::uint32_t column)
    : spec_(&spec), path_(std::move(path)), line_(line), column_(column) {}

void SectionValues::set(std::string_view leaf, Value v, bool given, bool ok, std::uint32_t line,
                        std::uint32_t column) {
  entries_[std::string(leaf)] = Entry{std::move(v), given, ok, line, column};
}

const SectionValues::Entry& SectionValues::entry(std::string_view leaf,
                                                 OptionSpec::Kind kind) const {
  const OptionSpec* o = spec_->find(leaf);
  if (!o)
    throw std::logic_error(fmt::format("scenario: '{}.{}' is not declared in schema.cpp",
                                       spec_->name, leaf));
  const bool compatible =
      o->kind == kind || (kind == OptionSpec::String && o->kind == OptionSpec::Enum);
  if (!compatible)
    throw std::logic_error(fmt::format("scenario: '{}' is declared as {}", o->key,
                                       o->kind_text()));
  const auto it = entries_.find(leaf);
  if (it == entries_.end())
    throw std::logic_error(fmt::format("scenario: '{}' was not read", o->key));
  read_.insert(std::string(leaf));
  return it->second;
}

double SectionValues::number(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::Number);
  if (const auto* v = std::get_if<double>(&e.value)) return *v;
  return std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> SectionValues::optional_number(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::Number);
  if (const auto* v = std::get_if<double>(&e.value)) return *v;
  return std::nullopt;
}

std::int64_t SectionValues::integer(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::Integer);
  if (const auto* v = std::get_if<std::int64_t>(&e.value)) return *v;
  return 0;
}

bool SectionValues::boolean(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::Bool);
  if (const auto* v = std::get_if<bool>(&e.value)) return *v;
  return false;
}

std::string SectionValues::text(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::String);
  if (const auto* v = std::get_if<std::string>(&e.value)) return *v;
  return {};
}

std::vector<double> SectionValues::numbers(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::NumberArray);
  if (const auto* v = std::get_if<std::vector<double>>(&e.value)) return *v;
  return {};
}

std::vector<std::string> SectionValues::texts(std::string_view leaf) const {
  const auto& e = entry(leaf, OptionSpec::StringArray);
  if (const auto* v = std::get_if<std::vector<std::string>>(&e.value)) return *v;
  return {};
}

bool SectionValues::given(std::string_view leaf) const {
  const auto it = entries_.find(leaf);
  return it != entries_.end() && it->second.given;
}

bool SectionValues::ok(std::string_view leaf) const {
  const auto it = entries_.find(leaf);
  return it != entries_.end() && it->second.ok;
}

Issue SectionValues::place(std::string_view leaf) const {
  const auto it = entries_.find(leaf);
  if (it == entries_.end() || !it->second.given) return {line_, column_, {}};
  return {it->second.line, it->second.column, {}};
}

std::vector<std::string> SectionValues::unread() const {
  std::vector<std::string> out;
  for (const auto& o : spec_->options)
    if (!read_.count(o.leaf())) out.emplace_back(o.key);
  return out;
}

nlohmann::json SectionValues::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& o : spec_->options) {
    const auto it = entries_.find(o.leaf());
    nlohmann::json& slot = j[std::string(o.leaf())];
    if (it == entries_.end()) continue;
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::monostate>)
            slot = nullptr;
          else
            slot = v;
        },
        it->second.value);
  }
  return j;
}

// ---------------------------------------------------------------------------------------
// ParsedFile

const std::vector<SectionValues>& ParsedFile::all(std::string_view section) const {
  static const std::vector<SectionValues> none;
  const auto it = sections.find(section);
  return it == sections.end() ? none : it->second;
}

const SectionValues& ParsedFile::one(std::string_view section) const {
  const auto& v = all(section);
  if (v.empty())
    throw std::logic_error(fmt::format("scenario: section '{}' has no values", section));
  return v.front();
}

ParsedFile read_with_schema(const toml::table& root, const std::vector<SectionSpec>& schema,
                            const std::filesystem::path& folder) {
  ParsedFile out;
  std::vector<std::string> names;
  for (const auto& s : schema) names.push_back(s.name);
  auto find_section = [&](std::string_view name) -> const SectionSpec* {
    for (const auto& s : schema)
      if (s.name == name) return &s;
    return nullptr;
  };

  // Top level: only declared sections, each in its declared form.
  for (const auto& [k, node] : root) {
    const std::string name(k.str());
    const auto& src = k.source().begin.line ? k.source() : node.source();
    const SectionSpec* spec = find_section(name);
    if (!spec) {
      std::string msg;
      if (node.is_table() || node.is_array_of_tables()) {
        msg = fmt::format("unknown section '{}'", name);
        if (auto near = nearest(name, names); !near.empty())
          msg += fmt::format("; did you mean '{}'?", find_section(near)->header());
        else
          msg += fmt::format("; known sections: {}", fmt::join(names, ", "));
      } else {
        msg = fmt::format("unknown key '{}'", name);
        if (auto other = same_leaf_elsewhere(name, nullptr, schema); !other.empty())
          msg += fmt::format("; did you mean '{}'?", other);
        else
          msg += "; top-level keys belong in a section";
      }
      out.issues.push_back({src.begin.line, src.begin.column, std::move(msg)});
      continue;
    }
    bool form_ok = false;
    switch (spec->kind) {
      case SectionSpec::Table: form_ok = node.is_table(); break;
      case SectionSpec::ArrayOfTables: form_ok = node.is_array_of_tables(); break;
      case SectionSpec::NamedTables: form_ok = node.is_table(); break;
    }
    if (!form_ok) {
      out.issues.push_back({src.begin.line, src.begin.column,
                            fmt::format("'{}' must be written as {}", name, spec->header())});
      continue;
    }
    out.present.insert(name);
  }

  for (const auto& spec : schema) {
    const bool present = out.present.count(spec.name) > 0;
    if (!present && spec.required)
      out.issues.push_back(
          {0, 0, fmt::format("missing required section {} ({})", spec.header(), spec.description)});
    const toml::node* node = present ? root.get(spec.name) : nullptr;
    switch (spec.kind) {
      case SectionSpec::Table: {
        // An absent optional section reads as its defaults, unless it has required keys (then
        // it is a feature the file does not use, e.g. [calibration]).
        const bool has_required = std::any_of(spec.options.begin(), spec.options.end(),
                                               [](const OptionSpec& o) { return o.required; });
        if (!node && (spec.required || has_required)) break;
        const toml::table* t = node ? node->as_table() : nullptr;
        read_section(spec, t, spec.name, t ? t->source() : toml::source_region{}, schema, folder,
                     out);
        break;
      }
      case SectionSpec::ArrayOfTables: {
        if (!node) break;
        const toml::array& a = *node->as_array();
        for (std::size_t i = 0; i < a.size(); ++i) {
          const toml::table* t = a.get(i)->as_table();
          read_section(spec, t, fmt::format("{}[{}]", spec.name, i), t->source(), schema, folder,
                       out);
        }
        break;
      }
      case SectionSpec::NamedTables: {
        if (!node) break;
        for (const auto& [k, sub] : *node->as_table()) {
          const std::string path = fmt::format("{}.{}", spec.name, k.str());
          const toml::table* t = sub.as_table();
          if (!t) {
            const auto& src = k.source().begin.line ? k.source() : sub.source();
            out.issues.push_back(
                {src.begin.line, src.begin.column,
                 fmt::format("'{}' must be a table written as [{}] (one per {})", path, path,
                             spec.name == "materials" ? "material" : "entry")});
            continue;
          }
          read_section(spec, t, path, t->source(), schema, folder, out);
        }
        break;
      }
    }
  }
  return out;
}

}  // namespace runout::scenario
