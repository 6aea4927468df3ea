#include "app/ensemble/members.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <random>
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

// A Latin hypercube sample (McKay, Beckman & Conover 1979, Technometrics 21(2)): each range
// is cut into N equal strata, one value is drawn uniformly inside each, and the strata of the
// entries are paired by independent random permutations, so every entry's marginal is
// stratified. std::mt19937_64 is specified exactly by the C++ standard, and the draws below
// use only its raw output, so the same seed gives the same sample on every platform.
std::vector<study::Vary> latin_hypercube(const std::vector<std::string>& entries,
                                         std::int64_t samples, std::int64_t seed,
                                         const std::string& file) {
  std::mt19937_64 gen(static_cast<std::uint64_t>(seed));
  auto unit = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };  // [0, 1)
  const auto n = static_cast<std::size_t>(samples);
  std::vector<study::Vary> out;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& e = entries[i];
    const std::string what = fmt::format("{}: ensemble.vary[{}] = \"{}\"", file, i, e);
    const auto eq = e.find('='), dots = e.find("..");
    auto number = [](const std::string& t, double& v) {
      char* end = nullptr;
      v = std::strtod(t.c_str(), &end);
      return !t.empty() && end == t.c_str() + t.size() && std::isfinite(v);
    };
    double lo = 0, hi = 0;
    if (eq == std::string::npos || dots == std::string::npos || dots < eq ||
        e.substr(0, eq).find(',') != std::string::npos || !number(e.substr(eq + 1, dots - eq - 1), lo) ||
        !number(e.substr(dots + 2), hi) || !(lo < hi))
      throw core::InputError(fmt::format("{}: with ensemble.samples = {} each entry is one key "
                                         "and a range, 'KEY=LO..HI' with numbers LO < HI (e.g. "
                                         "'trigger.bond_strength_factor=0.7..0.9')",
                                         what, samples));
    study::Vary v;
    v.argument = e;
    v.keys = {e.substr(0, eq)};
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    for (std::size_t k = n; k > 1; --k) std::swap(perm[k - 1], perm[gen() % k]);  // Fisher-Yates
    for (std::size_t k = 0; k < n; ++k) {
      const double u = (static_cast<double>(perm[k]) + unit()) / static_cast<double>(n);
      v.values.push_back({fmt::format("{:.9g}", lo + u * (hi - lo))});
    }
    out.push_back(std::move(v));
  }
  return out;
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
  const bool sampled = base.ensemble->samples > 0;
  if (sampled && base.ensemble->zip)
    throw core::InputError(file + ": [ensemble]: zip = true with samples = " +
                           std::to_string(base.ensemble->samples) +
                           ": a sample pairs its values already; valid: zip = false");
  const std::vector<study::Vary> sample =
      sampled ? latin_hypercube(entries, base.ensemble->samples, base.ensemble->seed, file)
              : std::vector<study::Vary>{};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string what = fmt::format("{}: ensemble.vary[{}] = \"{}\"", file, i, entries[i]);
    study::Vary v = sampled ? sample[i] : study::parse_vary(entries[i], what);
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
  const bool zip = base.ensemble->zip || sampled;
  const auto combos = study::combinations(
      varies, zip, file + ": [ensemble] (zip = " + (zip ? "true" : "false") + ")");
  const bool full = study::leaves_repeat(keys);
  std::vector<Member> out;
  std::set<std::string> folders;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    Member m;
    m.number = static_cast<int>(c) + 1;
    m.settings = combos[c];
    m.label = study::label_of(m.settings, full);
    // Sampled values have nine digits: folders are numbered instead.
    m.folder = sampled ? fmt::format("sample-{:0{}d}", m.number,
                                     std::to_string(combos.size()).size())
                       : study::folder_of(m.settings, full);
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
