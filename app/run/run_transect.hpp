#pragma once
// One transect from profile to deposit: pack the soil body, settle it under gravity as a
// holding material, bond the settled packing, hold it dry, trigger, simulate, record. Checkpoints by wall-clock time; a resumed
// run ends with the same numbers as an uninterrupted one (bit for bit: the kernel's whole
// state is restored, core::Simulation::visit_state).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "app/run/recorder.hpp"
#include "app/run/transect_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "profiles/slope.hpp"

namespace runout::run {

struct Progress {
  std::string transect;
  std::string stage;           ///< "packing", "settling", "running"
  double t_s = 0.0;            ///< simulated time after the trigger [s]
  double duration_s = 0.0;     ///< [s]
  double steps_per_s = 0.0;    ///< wall-clock rate
  double eta_s = -1.0;         ///< wall-clock seconds left; < 0 unknown
};

struct RunControl {
  bool resume = false;
  /// Called every few hundred steps (and at stage changes).
  std::function<void(const Progress&)> progress;
  /// Overrides the scenario's checkpoint interval when >= 0 [s of wall time].
  double checkpoint_every_s = -1.0;
  /// Stop after this many steps after the trigger (tests of --resume); 0 = no limit.
  std::uint64_t stop_after_steps = 0;
};

struct TransectRun {
  std::string id;
  TransectInput input;
  TransectSetup setup;
  profiles::PackedSlope slope;       ///< as packed; particles as settled (pre-trigger)
  /// Settling, bonding and the dry hold (profiles::settle); when resumed, the fields the
  /// outputs use, from the checkpoint header.
  profiles::SettleReport settle;
  double settle_worst_from_m = 0.0;  ///< packed station of the disk that moved most while settling [m]
  std::string trigger;               ///< what the trigger did
  std::optional<Recorder> recorder;
  std::uint64_t steps = 0;           ///< after the trigger
  double dt_s = 0.0;
  double simulated_s = 0.0;          ///< after the trigger [s]
  std::string stop_reason;           ///< "duration", "at rest", "static", "step limit"
  double wall_s = 0.0;               ///< this process's wall time for the transect [s]
  double runout_wall_s = 0.0;        ///< of which the runout loop after the trigger [s]
  std::uint64_t fell_asleep = 0;     ///< disks put to sleep during the runout (run.sleep)
  std::uint64_t woke = 0;            ///< sleeping disks woken during the runout
  double skin_m = 0.0;               ///< Verlet skin of the neighbour lists [m]
  std::uint64_t list_builds = 0;     ///< neighbour-list builds after the trigger
  double cell_size_m = 0.0;          ///< side of the neighbour grid's cells at the last build [m]
  bool resumed = false;
  bool complete = false;             ///< false when stopped by RunControl::stop_after_steps
  std::size_t escaped = 0;          ///< disks that left the domain and were frozen there
  double escaped_kinetic_J = 0.0;    ///< kinetic energy they took with them [J]
  core::Energy final_energy;
  std::size_t bond_breaks_tension = 0, bond_breaks_shear = 0;
};

/// A digest of everything that determines a transect's numbers (the scenario's resolved
/// options, the transect id and the code's source revision): a checkpoint or a finished
/// result with another digest is not reused.
std::string run_digest(const scenario::Scenario& sc, const std::string& transect_id);

/// The transect folder `dir` holds a finished result with these inputs: its transect.json
/// (read into `transect`) carries `digest` (`runout run --resume`, `runout map` and
/// `runout study` reuse such a result instead of running the transect again).
bool finished_with(const std::filesystem::path& dir, const std::string& digest,
                   nlohmann::json& transect);

/// The file that write_transect_outputs() puts in a transect folder before its first output
/// and removes after transect.json: where it is left, a run stopped while writing (killed, or
/// a full disk), and the envelopes.csv there is this tool's, unfinished, not one made by
/// another tool (which `runout map` would use as it is).
inline constexpr const char* kOutputsIncomplete = "outputs.incomplete";

/// `dir` holds kOutputsIncomplete.
bool outputs_incomplete(const std::filesystem::path& dir);

/// Runs one transect; `dir` is its own folder (checkpoint.h5 lives there). Throws on bad
/// input (the message names the scenario and transect) or a kernel refusal.
TransectRun run_transect(const scenario::Scenario& sc, const TransectInput& input,
                         const std::filesystem::path& dir, const RunControl& control);

}  // namespace runout::run
