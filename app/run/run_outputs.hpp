#pragma once
// What a finished transect run leaves in its folder (docs/outputs.md):
//   envelopes.csv   along-station envelopes (the map pipeline reads these)
//   series.csv      time series of energy, front, speed and counts
//   run.h5          snapshots, series, envelopes, ground (HDF5), and run.xdmf for ParaView
//   transect.json   this transect's summary: settling, trigger, runout, markers, provenance
// and the figures (app/io/run_figures.hpp). Everything is written atomically, between the
// writing of outputs.incomplete and its removal (run::kOutputsIncomplete).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/run/run_transect.hpp"
#include "app/scenario/scenario.hpp"

namespace runout::run {

/// Deposit depth reported at bin k [m]: the 2D surface change, >= 0, multiplied by the
/// scenario's lateral_convergence downslope of the source (an explicit funnelling factor:
/// a flow that narrows from width W1 to W2 deepens by W1/W2; 1 = plain 2D).
double reported_deposit_m(const TransectRun& r, double lateral_convergence, std::size_t k);

/// The transect's summary (markers with their field checks, runout, provenance by zone).
nlohmann::json transect_summary(const scenario::Scenario& sc, const TransectRun& r);

/// Writes every file of the transect into dir and returns the summary it wrote.
nlohmann::json write_transect_outputs(const scenario::Scenario& sc, const TransectRun& r,
                                      const std::filesystem::path& dir);

}  // namespace runout::run
