#pragma once
// From a scenario to what one transect's run needs: its profile (a CSV file, or a line
// sampled from a DEM, with its map position), the slope and packing options, the material
// and the settling options. Shared by `runout prepare`, `runout run` and `runout map`.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "core/material.hpp"
#include "profiles/dem_transect.hpp"
#include "profiles/profile_csv.hpp"
#include "profiles/slope.hpp"

namespace runout::run {

/// One cross-section to simulate. A scenario [[transects]] entry naming a DEM and a line
/// layer without line_name gives one per line.
struct TransectInput {
  std::string id;  ///< scenario id, or map_transect_id()'s "<id>_<line>" for a layer of several lines
  profiles::Profile profile;
  std::optional<profiles::Transect> map_line;  ///< DEM transects: stations in map view
  std::filesystem::path dem;                   ///< DEM transects: the raster sampled
};

/// The ids of a scenario transect's lines: the transect's id for one line (the one named by
/// line_name, or the layer's only line); "<id>_<line name>" (app::sanitise()d) for each line
/// of a layer with several when line_name is ''. `runout run` names its folders so, and
/// `runout map` reads them so.
std::string map_transect_id(const std::string& transect_id, const std::string& line_name,
                            bool several_lines);

/// Which of the scenario's transects load_transects() reads: every one, or only those
/// sampled from a DEM (the ones with a map position: `runout map`).
enum class TransectKinds { all, dem_lines };

/// The scenario's transects, in order. Throws std::runtime_error (or ProfileError) naming
/// the scenario, the transect and the problem, and when two get one id (their results would
/// go to one folder).
std::vector<TransectInput> load_transects(const scenario::Scenario& sc,
                                          TransectKinds kinds = TransectKinds::all);

struct TransectSetup {
  profiles::SlopeOptions slope;
  profiles::SettleOptions settle;
  core::Material material;        ///< as the run uses it
  core::ContactLaw law = core::ContactLaw::Linear;
  double porosity = 0.0;          ///< target 2D porosity of the packing [-]
  double bond_gap_m = 0.0;        ///< > 0: parallel bonds are installed at rest
  std::vector<std::string> unsupported;  ///< material parts the kernel does not model
  std::string material_note;
};

/// The slope, packing, material and settling options of the scenario's [slope] for this
/// transect's profile. Throws std::runtime_error naming the scenario and the field.
TransectSetup setup_transect(const scenario::Scenario& sc, const TransectInput& t);

}  // namespace runout::run
