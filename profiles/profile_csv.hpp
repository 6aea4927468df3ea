#pragma once
// Slope cross-sections (profiles) read from CSV files.
//
// Format: '#' lines are comments (kept as provenance); the first other line is a header
// naming the columns. Numeric columns carry their unit in the name ('_m' = metres):
//   station   x_from_crown_m | station_m | x_m   horizontal position [m], strictly increasing
//   ground    elevation_m | z_m                  ground elevation [m]
//   optional  bedrock_m (bedrock elevation [m]) or soil_thickness_m (vertical, [m]),
//             phreatic_m (water-table elevation [m])
//   text      zone, marker | description, status (free text, may be quoted)
// Any other column with a recognised unit suffix is kept in Profile::extra; a column
// without one is an error. Fields follow RFC 4180 quoting ("a, b" and "" for a quote).
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "profiles/error.hpp"

namespace runout::profiles {

/// A named position along the profile (e.g. "road", "village centre").
struct Marker {
  std::string name;
  double x = 0.0;  ///< station [m]
};

struct Profile {
  std::string source;                                ///< file name or other origin
  std::vector<std::string> comments;                 ///< '#' lines without the '#' (provenance)
  std::string x_column;                              ///< header name the stations came from
  std::vector<double> x;                             ///< station, strictly increasing [m]
  std::vector<double> z;                             ///< ground elevation [m]
  std::optional<std::vector<double>> bedrock;        ///< bedrock elevation [m], <= z
  std::optional<std::vector<double>> phreatic;       ///< water-table elevation [m]
  std::vector<std::string> zones;                    ///< zone label per point (empty if no column)
  std::vector<std::string> status;                   ///< status per point (empty if no column)
  std::vector<Marker> markers;                       ///< points with a non-empty marker/description
  std::map<std::string, std::vector<double>> extra;  ///< other unit-named columns

  [[nodiscard]] std::size_t size() const { return x.size(); }
};

/// Reads a profile CSV file. Throws ProfileError.
Profile read_profile_csv(const std::string& path);

/// Parses CSV text; `source` names it in error messages. Throws ProfileError.
Profile parse_profile_csv(std::string_view text, const std::string& source);

/// Ground elevation [m] at station x by linear interpolation; x must lie in the profile.
double interpolate(const std::vector<double>& xs, const std::vector<double>& zs, double x);

}  // namespace runout::profiles
