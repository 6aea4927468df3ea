#pragma once
// `runout map SCENARIO --out DIR`: the per-transect envelopes in DIR/<id>/envelopes.csv to
// hazard rasters, extent polygons, a quick-look figure and QGIS styles in DIR (docs/maps.md).
#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace runout::profiles {
struct Transect;
}

namespace runout::app {

struct MapArgs {
  std::string scenario;  ///< scenario file
  std::string out;       ///< folder with DIR/<id>/envelopes.csv; the maps go here too
  int threads = 0;       ///< for the transects that must be run first; 0 = the scenario's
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

/// The map ids of a scenario transect's lines: the transect's id for one line (the one named
/// by line_name, or the layer's only line); "<id>_<line name>" for each line of a layer with
/// several when line_name is ''. Exposed for `runout run`, which must name its folders so.
std::string map_transect_id(const std::string& transect_id, const std::string& line_name,
                            bool several_lines);

/// Throws a std::runtime_error naming the scenario file, both origins and the id if two
/// transects have the same id: their results would go to the same folder (DIR/<id>).
/// `origins[k]` says where `ids[k]` comes from ("transect 'x'", "line 'a' of FILE ...").
void require_unique_transect_ids(const std::vector<std::string>& ids,
                                 const std::vector<std::string>& origins,
                                 const std::string& scenario_file);

/// The index of the one line of `lines` named `name`: throws a std::runtime_error naming
/// the scenario file, the transect and the lines file if none or several have that name.
std::size_t line_named(const std::vector<profiles::Transect>& lines, const std::string& name,
                       const std::string& scenario_file, const std::string& transect_id,
                       const std::string& lines_file);

/// "line 'NAME' of FILE (transect 'ID')", an origin for require_unique_transect_ids().
std::string line_origin(const std::string& transect_id, const std::string& line_name,
                        const std::string& lines_file);

/// Runs the map step; prints one line per file written and per skipped transect. Throws
/// (scenario::ScenarioError, maps::MapError, profiles::ProfileError, std::runtime_error)
/// with a message naming the file on bad input; nothing is left half-written.
int run_map(const MapArgs& args, const EnsureTransectResults& ensure);

/// `runout map`.
void add_map_command(CLI::App& app);

}  // namespace runout::app
