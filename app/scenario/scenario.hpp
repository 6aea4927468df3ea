#pragma once
// A scenario file (TOML) read into plain structs: SI units, names carry their unit, defaults
// applied, paths absolute. The options are declared in schema.cpp; see docs/scenario.md.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/scenario/options.hpp"
#include "core/material.hpp"

namespace runout::scenario {

/// Every problem in a scenario file, one per line ("file:line:col: message"), at most
/// kMaxShown of them followed by a count of the rest.
class ScenarioError : public std::runtime_error {
 public:
  static constexpr std::size_t kMaxShown = 20;
  ScenarioError(const std::filesystem::path& file, std::vector<Issue> issues);
  /// All problems, sorted by place in the file (the message shows the first kMaxShown).
  [[nodiscard]] const std::vector<Issue>& issues() const { return issues_; }

 private:
  std::vector<Issue> issues_;
};

struct Site {
  std::string name;
  std::string crs;  ///< "EPSG:<code>", or "" for a local section
  std::string description;
};

struct Transect {
  std::string id;
  std::optional<std::filesystem::path> csv;    ///< profile CSV, or
  std::optional<std::filesystem::path> dem;    ///< DEM raster ...
  std::optional<std::filesystem::path> lines;  ///< ... sampled along this line layer
  std::string line_name;                       ///< "" = every line of the layer
  double spacing_m = 0.0;                      ///< DEM sampling spacing [m]
};

struct MaterialSpec {
  std::string name;
  double density_kg_m3 = 0.0;
  core::ContactLaw law = core::ContactLaw::Linear;
  double emod_pa = 0.0;
  double kratio = 0.0;
  double fric = 0.0;
  double dp_nratio = 0.0;
  double dp_sratio = 0.0;
  double rr_fric = 0.0;
  double kn_n_m = 0.0;
  double kt_n_m = 0.0;
  double gamma_n_per_s = 0.0;
  double gamma_t_per_s = 0.0;
  double kroll_n_m = 0.0;
  // Parallel bond ('linear pbond', paper Table 3) and attraction ('arrlinear', Table 2).
  double pb_emod_pa = 0.0;
  double pb_kratio = 0.0;
  double pb_coh_pa = 0.0;
  double pb_ten_pa = 0.0;
  double pb_fa_deg = 0.0;
  double gap_m = 0.0;
  double arr_f0_n = 0.0;
  double arr_d0_m = 0.0;
  // Packing.
  double dmin_m = 0.0;
  double dmax_m = 0.0;
  double porosity = 0.0;

  [[nodiscard]] bool bonded() const { return pb_emod_pa > 0.0; }
  [[nodiscard]] bool attractive() const { return arr_f0_n > 0.0; }
};

struct Slope {
  std::string material;
  double source_from_m = 0.0;
  double source_to_m = 0.0;
  double soil_thickness_m = 0.0;  ///< vertical source depth [m]
  double erodible_bed_m = 0.0;
  double erodible_from_m = 0.0;   ///< resolved: source_to_m when not given
  std::optional<double> erodible_to_m;  ///< nullopt = to the end of the transect
  double lateral_convergence = 1.0;
  std::vector<double> zone_breaks_deg;
  double grid_column_m = 0.0;
  double grid_row_m = 0.0;
  double simplify_tolerance_m = 0.0;
  double end_wall_height_m = 0.0;
  bool open_end = false;  ///< no wall at the downstream end: debris leaves the domain there
  bool rough_base = false;
};

struct Trigger {
  enum class Kind { Saturation, PhreaticRise, BondDegradation };
  Kind kind = Kind::Saturation;
  double phreatic_depth_m = 0.0;
  double bond_strength_factor = 1.0;
  bool seepage_in_debris = false;  ///< slope-parallel seepage also on debris above the ground
  double ramp_s = 0.0;
};

struct Run {
  double duration_s = 0.0;
  double stop_ke_fraction = 0.0;  ///< 0 = run the full duration
  double stop_static_s = 0.0;   ///< window of the "stands" stop [s]; 0 = never (run/static_watch.hpp)
  double dt_s = 0.0;              ///< 0 = auto
  double dt_safety = 0.0;
  double skin_m = 0.0;            ///< Verlet skin [m]; 0 = 0.2 x largest radius (>= bond gap)
  int threads = 0;                ///< 0 = all cores
  std::uint64_t seed = 0;
  double settle_local_damping = 0.0;
  double local_damping = 0.0;
  double gravity_m_s2 = 0.0;
  double settle_fric = 0.0;         ///< friction of the settling material
  double settle_rr_fric = 0.0;      ///< rolling friction of the settling material
  double dry_hold_s = 0.0;          ///< dry hold after bonding, before the trigger [s]
  double checkpoint_every_s = 0.0;  ///< wall-clock seconds between checkpoints; 0 = none
  std::int64_t max_particles = 0;   ///< estimated particles per transect above this are refused
  bool sleep = false;               ///< sleeping disks at rest during the runout (core::SleepOptions)
  double sleep_speed_m_s = 0.0;     ///< 0 = 0.01 |g| dt
  std::uint32_t sleep_steps = 0;
  double sleep_force_ratio = 0.0;
};

struct Output {
  std::filesystem::path directory;  ///< absolute
  std::vector<double> snapshot_times_s;
  std::vector<std::string> fields;
  double record_every_s = 0.0;       ///< simulated time between records [s]
  double station_spacing_m = 0.0;    ///< envelope bin width [m]; 0 = largest diameter
  double arrival_threshold_m = 0.0;  ///< flow height marking arrival [m]
  double moving_speed_m_s = 0.0;     ///< speed above which a particle counts as flowing [m/s]
  std::int64_t max_snapshot_bytes = 0;  ///< estimated run.h5 snapshot bytes per transect above this are refused
};

struct Marker {
  std::string name;
  std::optional<double> station_m;  ///< a point, or
  std::optional<double> from_m;     ///< a stretch from_m..to_m
  std::optional<double> to_m;
  std::optional<double> field_depth_m;
  std::optional<std::array<double, 2>> field_depth_range_m;  ///< [lo, hi]
  std::string source;

  [[nodiscard]] double begin_m() const { return station_m ? *station_m : from_m.value_or(0.0); }
  [[nodiscard]] double end_m() const { return station_m ? *station_m : to_m.value_or(0.0); }
};

struct Calibration {
  std::string test;
  std::string material;
  std::vector<double> confinements_pa;
  double target_c_pa = 0.0;
  double target_phi_deg = 0.0;
  double sample_width_m = 0.0;
  double sample_height_m = 0.0;
  double strain_rate_per_s = 0.0;  ///< 0 = automatic (inertial number 2.5e-4 at the lowest confinement)
  double max_axial_strain = 0.0;
  double local_damping = 0.0;      ///< PFC local damping in both phases [-]
};

/// [map]: `runout map` options (docs/maps.md).
struct MapOptions {
  double cell_size_m = 0.0;  ///< 0 = the DEM's grid
  double support_distance_m = 50.0;
  std::optional<std::filesystem::path> intensity_rules;  ///< nullopt = the bundled default
  std::optional<std::filesystem::path> field_file;
  double arrival_threshold_m = 0.5;  ///< output.arrival_threshold_m (the runs' threshold)
  double impact_threshold_m = 0.5;
  double deposit_threshold_m = 0.5;
  std::int64_t max_raster_cells = 100'000'000;  ///< raster grids with more cells are refused
};

/// [ensemble]: the members of a hazard ensemble (`runout map`, docs/maps.md).
struct Ensemble {
  std::vector<std::string> vary;  ///< each as a `runout study --vary` argument
  bool zip = false;               ///< pair the vary entries in order instead of the grid
  std::int64_t samples = 0;       ///< > 0: a Latin hypercube sample of this many members
  std::int64_t seed = 1;          ///< of the sample
};

struct Scenario {
  std::filesystem::path file;  ///< absolute path of the scenario file
  Site site;
  std::vector<Transect> transects;
  std::vector<MaterialSpec> materials;  ///< sorted by name
  std::optional<Slope> slope;           ///< absent for a calibration-only scenario
  Trigger trigger;
  Run run;
  Output output;
  std::vector<Marker> markers;
  std::optional<Calibration> calibration;
  MapOptions map;
  std::optional<Ensemble> ensemble;  ///< absent: no ensemble
  /// Every option with the value used (defaults filled in, paths absolute), by section, for
  /// recording next to results.
  nlohmann::json resolved;

  /// The material of that name; throws std::out_of_range when there is none.
  [[nodiscard]] const MaterialSpec& material(const std::string& name) const;
};

/// Reads and checks a scenario file. Throws ScenarioError listing every problem found.
Scenario load_scenario(const std::filesystem::path& file);
/// The same for TOML text; `file` names it in messages, and its folder anchors relative paths.
Scenario load_scenario_text(std::string_view toml_text, const std::filesystem::path& file);

/// A material as the kernel takes it.
struct KernelMaterial {
  core::Material material;
  core::ContactLaw law = core::ContactLaw::Linear;
  /// Parameters given (non-zero) that the kernel has no part for yet (none today; kept for parts to come):
  /// the caller should say so rather than silently ignore them.
  std::vector<std::string> unsupported;
};

/// Converts a material section to the kernel's Material and contact law, and checks it with
/// core::validate (a core::InputError from there is rethrown as ScenarioError).
KernelMaterial to_kernel(const MaterialSpec& m);

}  // namespace runout::scenario
