#include "app/ensemble/members.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace runout::ensemble {

namespace {

// Keys a member may not vary, with why.
const char* forbidden(const std::string& key) {
  auto starts = [&](const char* p) { return key.rfind(p, 0) == 0; };
  if (starts("transects")) return "every member is mapped on the same transects";
  if (starts("map.")) return "every member is mapped on the same grid with the same [map] options";
  if (starts("ensemble.")) return "an ensemble cannot vary itself";
  if (key == "output.arrival_threshold_m") return "the map takes one arrival threshold";
  return nullptr;
}

}  // namespace

std::vector<Member> members_of(const scenario::Scenario& base) {
  if (!base.ensemble) return {};
  const std::string file = base.file.string();
  std::string text;
  {
    std::ifstream in(base.file, std::ios::binary);
    if (!in) throw std::runtime_error(file + ": cannot open the scenario file");
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  // Members are made by a TOML round trip of the file's text: it must not change a value.
  if (study::load_with(text, base.file, {}, file + ": [ensemble]").resolved != base.resolved)
    throw std::logic_error(file + " reads differently after a TOML round trip; please report this");

  std::vector<study::Vary> varies;
  std::vector<std::string> keys;
  const auto& entries = base.ensemble->vary;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string what = fmt::format("{}: ensemble.vary[{}] = \"{}\"", file, i, entries[i]);
    study::Vary v = study::parse_vary(entries[i], what);
    for (const auto& k : v.keys) {
      if (const char* why = forbidden(k))
        throw core::InputError(fmt::format("{}: key '{}' cannot be varied ({}); valid: options "
                                           "of the material, slope, trigger, run or output",
                                           what, k, why));
      keys.push_back(k);
    }
    // Each value alone first, so that the message names the entry and the value.
    for (const auto& tuple : v.values) {
      std::vector<study::Setting> settings;
      for (std::size_t k = 0; k < v.keys.size(); ++k) settings.push_back({v.keys[k], tuple[k]});
      std::string shown;
      for (const auto& p : tuple) shown += (shown.empty() ? "" : ":") + p;
      study::load_with(text, base.file, settings, fmt::format("{} (value {})", what, shown));
    }
    varies.push_back(std::move(v));
  }
  const auto combos =
      study::combinations(varies, base.ensemble->zip, file + ": [ensemble] (zip = " +
                                                          (base.ensemble->zip ? "true" : "false") + ")");
  const bool full = study::leaves_repeat(keys);
  std::vector<Member> out;
  std::set<std::string> folders;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    Member m;
    m.number = static_cast<int>(c) + 1;
    m.settings = combos[c];
    m.label = study::label_of(m.settings, full);
    m.folder = study::folder_of(m.settings, full);
    if (!folders.insert(m.folder).second)
      throw core::InputError(fmt::format("{}: [ensemble]: two members would share the folder "
                                         "'{}'; give values that differ in letters or digits",
                                         file, m.folder));
    m.scenario = std::make_shared<const scenario::Scenario>(study::load_with(
        text, base.file, m.settings,
        fmt::format("{}: [ensemble] member {} ({})", file, m.number, m.label)));
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace runout::ensemble
