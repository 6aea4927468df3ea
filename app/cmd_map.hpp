#pragma once
// `runout map SCENARIO --out DIR`: the per-transect envelopes in DIR/<id>/envelopes.csv to
// hazard rasters, extent polygons, a quick-look figure and QGIS styles in DIR (docs/maps.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

namespace runout::app {

struct MapArgs {
  std::string scenario;  ///< scenario file
  std::string out;       ///< folder with DIR/<id>/envelopes.csv; the maps go here too
  int threads = 0;       ///< for the transects that must be run first; 0 = the scenario's
  int jobs = 0;          ///< transect runs at once per rank; 0 = auto (batch::choose_concurrency)
  bool no_run = false;   ///< only existing envelopes; a missing one is an error
};

/// Gives the envelope file of transect `id`, making it first if it can; throws (naming the
/// transect and what to do) if it cannot. `runout map` calls it once per mapped transect,
/// so a caller that can run a missing transect (`runout run`) plugs in here.
using EnsureTransectResults = std::function<std::filesystem::path(const std::string& id)>;

/// The default: DIR/<id>/envelopes.csv must exist already; otherwise an error naming the
/// transect, the file, and that `runout run SCENARIO` makes it.
EnsureTransectResults existing_results(const std::filesystem::path& dir,
                                       const std::string& scenario);

/// Runs the map step; prints one line per file written and per skipped transect. Throws
/// (scenario::ScenarioError, maps::MapError, profiles::ProfileError, std::runtime_error)
/// with a message naming the file on bad input; nothing is left half-written.
int run_map(const MapArgs& args, const EnsureTransectResults& ensure);

/// `runout map`.
void add_map_command(CLI::App& app);

}  // namespace runout::app
