#pragma once
// Transects sampled from a DEM: any GDAL raster and an OGR line layer. Each line is
// walked at a fixed spacing in a projected CRS (metres), the DEM is interpolated
// bilinearly between pixel centres, and the result keeps the map polyline and stations.
#include <string>
#include <vector>

#include "profiles/error.hpp"
#include "profiles/profile_csv.hpp"

namespace runout::profiles {

struct TransectOptions {
  double spacing_m = 1.0;  ///< station spacing along the line [m]; the end is always sampled
  std::string layer;       ///< line layer name; empty = the first layer
  int band = 1;            ///< raster band
};

struct Transect {
  std::string name;                  ///< feature's 'name' field, else "feature <fid>"
  std::vector<double> station_m;     ///< distance along the line in the working CRS [m]
  std::vector<double> z_m;           ///< DEM elevation [DEM units, metres assumed]
  std::vector<double> map_x, map_y;  ///< sample positions in the working CRS [m]
  std::string crs;                   ///< working CRS, e.g. "EPSG:32643"
  /// True when the DEM is geographic and the line was walked in the UTM zone of its
  /// centroid (named in `crs`); the samples are then mapped back to the DEM's CRS.
  bool utm_from_geographic = false;

  /// As a profile (x = station, z = elevation), source "dem:<raster>#<name>".
  [[nodiscard]] Profile to_profile(const std::string& raster) const;
};

/// Samples every line of the layer. Throws ProfileError for: a raster or layer that cannot
/// be opened, a raster without CRS, a projected CRS not in metres, a line that is empty or
/// not a LineString, a line partly outside the raster (bilinear needs the four pixel
/// centres around a sample), nodata along a line.
std::vector<Transect> sample_transects(const std::string& raster_path,
                                       const std::string& lines_path,
                                       const TransectOptions& opt = {});

}  // namespace runout::profiles
