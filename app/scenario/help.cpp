#include "app/scenario/help.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "app/scenario/options.hpp"

namespace runout::scenario {
namespace {

constexpr std::size_t kWidth = 100;     ///< wrap descriptions at this column
constexpr std::size_t kDescIndent = 6;  ///< description lines start here
constexpr std::size_t kMaxCell = 28;    ///< longer default/valid cells do not set the width

std::string default_cell(const OptionSpec& o) {
  if (o.required) return "required";
  const std::string d = o.default_text();
  return d.empty() ? "-" : d;
}

std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string w, line;
  while (words >> w) {
    if (!line.empty() && line.size() + 1 + w.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s : s + std::string(w - s.size(), ' ');
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '<') out += "&lt;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string scenario_help() {
  const auto& schema = scenario_schema();
  std::size_t wk = 3, wu = 4, wd = 7, wv = 5;
  for (const auto& s : schema)
    for (const auto& o : s.options) {
      wk = std::max(wk, o.leaf().size());
      wu = std::max(wu, o.unit.size());
      wd = std::max(wd, std::min(kMaxCell, default_cell(o).size()));
      wv = std::max(wv, std::min(kMaxCell, o.valid_text().size()));
    }
  std::string out =
      "Scenario files (TOML). Each section with its keys: unit (SI), default, valid values;\n"
      "the description is below each key. Keys not listed are errors. Paths are relative to\n"
      "the scenario file's folder.\n";
  for (const auto& s : schema) {
    const std::string head = s.header() + (s.required ? " (required)" : "");
    const auto desc = wrap(s.description, kWidth - head.size() - 2);
    out += "\n" + head + (desc.empty() ? "\n" : "");
    for (std::size_t i = 0; i < desc.size(); ++i)
      out += (i ? std::string(head.size() + 2, ' ') : std::string("  ")) + desc[i] + "\n";
    out += "  " + pad("key", wk) + "  " + pad("unit", wu) + "  " + pad("default", wd) + "  " +
           "valid\n";
    for (const auto& o : s.options) {
      const std::string d = default_cell(o);
      std::string row = "  " + pad(std::string(o.leaf()), wk) + "  " + pad(o.unit, wu) + "  ";
      const std::size_t valid_column = row.size() + wd + 2;
      const std::string indent(valid_column, ' ');
      // A long default pushes the valid values to the next line, in their column.
      row += d.size() <= wd ? pad(d, wd) + "  " : d + "\n" + indent;
      const auto valid = wrap(o.valid_text(), std::max<std::size_t>(20, kWidth - valid_column));
      for (std::size_t i = 0; i < valid.size(); ++i) row += (i ? "\n" + indent : "") + valid[i];
      out += row + "\n";
      for (const auto& line : wrap(o.description, kWidth - kDescIndent))
        out += std::string(kDescIndent, ' ') + line + "\n";
    }
  }
  return out;
}

std::string scenario_help_markdown() {
  std::string out;
  for (const auto& s : scenario_schema()) {
    out += fmt::format("### `{}`{}\n\n{}\n\n", s.header(), s.required ? " (required)" : "",
                       s.description);
    out += "| key | unit | default | valid | description |\n";
    out += "| --- | --- | --- | --- | --- |\n";
    for (const auto& o : s.options) {
      const std::string d = default_cell(o);
      const bool plain = d == "required" || d == "-";
      out += fmt::format("| `{}` | {} | {}{}{} | {} | {} |\n", o.leaf(), md_escape(o.unit),
                         plain ? "" : "`", md_escape(d), plain ? "" : "`",
                         md_escape(o.valid_text()), md_escape(o.description));
    }
    out += "\n";
  }
  return out;
}

}  // namespace runout::scenario
