#pragma once
// Sizes that would exhaust memory or disk are refused before any work (issue 8): the
// particle count of a transect or calibration sample (estimated from the soil body's area
// before packing), the snapshot size of a run and the cell count of the hazard rasters.
// Each limit is a scenario option (schema.cpp: run.max_particles, output.max_snapshot_bytes,
// map.max_raster_cells); the error names the scenario file, the estimate, the limit and the
// option that raises it. See docs/reliability.md for how the defaults were sized.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/run/transect_setup.hpp"
#include "app/scenario/scenario.hpp"
#include "profiles/profile_csv.hpp"
#include "profiles/slope.hpp"

namespace runout::app {

/// A size over a scenario limit.
class LimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Peak memory per particle of `runout run` [bytes]: measured (peak resident set of two runs
/// of 9 266 and 37 287 particles, difference over the particle difference; docs/reliability.md).
inline constexpr double kRunBytesPerParticle = 2700.0;
/// Peak memory per raster cell of `runout map` [bytes]: measured the same way (4 and 16
/// million cells on one DEM; docs/reliability.md).
inline constexpr double kMapBytesPerCell = 60.0;
/// Bytes per particle and snapshot in run.h5 (app/run/run_outputs.cpp): position and velocity
/// (3 x f64 each), speed, displacement, spin and radius (f64), id (u32) and four i32 tags.
inline constexpr double kSnapshotFileBytesPerParticle = 6 * 8 + 4 * 8 + 4 + 4 * 4;
/// Bytes per particle of one snapshot held in memory (run::Snapshot: 6 doubles and the id).
inline constexpr double kSnapshotMemoryBytesPerParticle = 6 * 8 + 4;

/// Disks the packing draws for a body of `area_m2`: radii are uniform in [r_min, r_max] and
/// drawn until their area is (1 - porosity) of the body (profiles/packing.hpp), so the count
/// is area (1 - porosity) / E[pi r^2], with E[r^2] = (r_min^2 + r_min r_max + r_max^2) / 3.
/// An upper estimate: a thin body packs looser, and disks without room are left out.
double estimated_disks(double area_m2, double r_min_m, double r_max_m, double porosity);

/// What the estimate of one transect is made of.
struct ParticleEstimate {
  double source_area_m2 = 0.0;  ///< soil_thickness x source length (vertical thickness)
  double bed_area_m2 = 0.0;     ///< erodible_bed x bed length
  double base_disks = 0.0;      ///< rough base: ground length / smallest diameter
  double particles = 0.0;       ///< disks of both areas plus the base disks
};

/// The particles build_slope() will make for this profile and these options, from the
/// areas alone (before packing). The body's base is the ground lowered vertically
/// (use_profile_bedrock is off in `prepare` and `run`), so its area is the thickness times
/// the horizontal length.
ParticleEstimate estimate_particles(const profiles::Profile& profile,
                                    const profiles::SlopeOptions& so);

/// Throws LimitError if `estimate` exceeds run.max_particles = `limit`. `scenario` names the
/// file whose option to raise (empty: none; the message then says to use one), `what` the
/// transect or sample and `detail` what the estimate is made of.
void check_particle_limit(const std::filesystem::path& scenario, const std::string& what,
                          double estimate, std::int64_t limit, const std::string& detail);

/// The particle check of one transect: its message gives the areas, porosity and sizes.
void check_transect_particles(const std::filesystem::path& scenario, const std::string& id,
                              const profiles::Profile& profile, const profiles::SlopeOptions& so,
                              std::int64_t limit);

/// Largest number of snapshots `runout run` writes: t = 0, one per output.snapshot_times_s,
/// and the final state (app/run/run_transect.cpp).
std::size_t max_snapshots(const scenario::Scenario& sc);

/// The particle and snapshot checks of every transect of a `runout run` (or of the runs
/// `runout map` starts): all problems in one LimitError. Transects whose setup fails are
/// left to fail in their own turn (a batch reports them and runs the others).
void check_run_limits(const scenario::Scenario& sc, const std::vector<run::TransectInput>& inputs);

/// Peak memory of one `runout run` of transect `in` [bytes]: its estimated particles times
/// kRunBytesPerParticle, plus its snapshots held in memory until written; 0 when its setup
/// fails (it will fail in its turn). For how many runs a batch may hold at once.
double estimated_run_bytes(const scenario::Scenario& sc, const run::TransectInput& in);

/// Throws LimitError if `nx` x `ny` cells exceed map.max_raster_cells. `grid_text` says
/// where the grid comes from (the DEM, map.cell_size_m).
void check_raster_cells(const scenario::Scenario& sc, double nx, double ny,
                        const std::string& grid_text);

/// The declared default of an integer option ("run.max_particles"), for commands that run
/// without a scenario file.
std::int64_t default_limit(const std::string& key);

}  // namespace runout::app
