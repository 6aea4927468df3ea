#pragma once
// `runout study`: the results of a set of variants of one scenario compared with a reference
// variant, and the files that report them (docs/speed-vs-error.md):
//   study.csv            one row per variant and transect: cost and errors
//   study.md             the same as tables, the tolerance and the knee in a sentence
//   study.json           everything, with the tolerance of each compared output
//   speed_vs_error.png   wall time against error / tolerance, one series per output
#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/study/vary.hpp"

namespace runout::study {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One marker of a finished transect (transect.json "markers").
struct MarkerResult {
  std::string name;
  double deposit_mean_m = kNaN;  ///< NaN: no station bin on the marker
  double arrival_s = kNaN;       ///< NaN: the flow never arrived
  std::optional<double> field_depth_m;
  std::optional<std::array<double, 2>> field_range_m;
};

/// One transect of one variant, read back from its folder (transect.json, envelopes.csv).
struct TransectResult {
  std::string id;
  bool ok = false;
  std::string error;  ///< why not ok
  bool reused = false;
  std::size_t particles = 0;
  double wall_s = kNaN;
  double front_station_m = kNaN;
  double length_from_crown_m = kNaN;
  std::vector<double> station_m, deposit_m;  ///< envelopes.csv deposit_depth_m profile
  std::vector<MarkerResult> markers;
};

/// Reads DIR/transect.json and DIR/envelopes.csv. Throws std::runtime_error naming the file.
TransectResult read_transect_result(const std::filesystem::path& dir);

struct Variant {
  int number = 0;            ///< 1-based, the order of the grid
  std::string label;         ///< "dmin_m=0.6, dmax_m=1.0"
  std::string folder;        ///< DIR/<folder>
  std::vector<Setting> settings;
  double mean_diameter_m = kNaN;  ///< (dmin + dmax) / 2 of its slope material
  double record_every_s = kNaN;   ///< its output.record_every_s
  std::vector<TransectResult> transects;

  [[nodiscard]] bool ok() const;
  [[nodiscard]] double wall_s() const;  ///< sum over transects
  [[nodiscard]] std::size_t particles() const;
};

/// One output of a variant against the reference's.
struct Check {
  std::string transect;
  std::string output;  ///< "runout front", "deposit profile", "deposit at X", "arrival at X"
  std::string unit;    ///< "m" or "s"
  double value = kNaN, reference = kNaN;
  double error = kNaN;  ///< |value - reference| (profile: RMSE); NaN = not comparable
  double tolerance = kNaN;
  [[nodiscard]] bool within() const { return error <= tolerance; }  // false for NaN
};

/// How close counts as "the same": max(relative x |reference value|, floor), the floor one
/// mean particle diameter of the reference for lengths and its record interval for times.
struct Tolerance {
  double relative = 0.1;
  double length_floor_m = 0.0;
  double time_floor_s = 0.0;
};

/// Root-mean-square difference of deposit profiles [m] at the reference's stations (the
/// other profile interpolated linearly, 0 outside its stations), over the stations where
/// either profile has a deposit; `ref_rms` gets the reference's RMS depth over the same
/// stations. 0 (and 0) when neither has a deposit.
double profile_rmse_m(const std::vector<double>& ref_station_m, const std::vector<double>& ref_m,
                      const std::vector<double>& station_m, const std::vector<double>& depth_m,
                      double* ref_rms_m = nullptr);

/// The checks of variant v against the reference, transect by transect (matched by id).
std::vector<Check> compare(const Variant& v, const Variant& ref, const Tolerance& tol);

struct Study {
  std::filesystem::path scenario;
  std::vector<std::string> keys;  ///< every varied key, in order
  std::vector<std::string> vary_arguments;
  bool zip = false;
  int threads = 0;       ///< OpenMP threads of each variant's run
  int runs_at_once = 1;  ///< variant runs side by side (`--jobs`)
  std::vector<Variant> variants;
  std::size_t reference = 0;  ///< index into variants
  std::string reference_reason;
  Tolerance tolerance;
};

/// The knee: the cheapest variant (total wall time) that finished and whose checks are all
/// within tolerance; nullopt when none is.
std::optional<std::size_t> knee(const Study& s);

/// Writes study.csv, study.md, study.json and speed_vs_error.png into dir, each atomically.
/// Returns study.json's content.
nlohmann::json write_study(const Study& s, const std::filesystem::path& dir);

/// The figure alone (app/study/study_plot.cpp).
void write_speed_vs_error_png(const Study& s, const std::filesystem::path& path);

}  // namespace runout::study
