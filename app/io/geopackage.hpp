#pragma once
// GeoPackage output (GDAL/OGR): the wall polylines of a cross-section, in the profile's
// own engineering coordinates (no CRS), and transect lines in map coordinates (with their
// CRS). Layers and fields are described in docs/outputs.md.
#include <filesystem>
#include <string>
#include <vector>

#include "app/io/slope_data.hpp"
#include "profiles/dem_transect.hpp"

namespace runout::io {

/// Writes layer `walls` (LINESTRING): one feature per wall polyline, fields wall_id (the
/// polyline index, as in walls.csv and slope.h5) and kind (terrain, left_end, right_end).
/// Coordinates are (station x [m], elevation z [m]) of the profile plane, not map
/// coordinates: the layer has no CRS (GeoPackage srs_id -1, "undefined Cartesian"), and its
/// description (gpkg_contents) says so. Replaces `path`; throws IoError.
void write_walls_gpkg(const std::filesystem::path& path, const SlopeData& slope);

/// What the transects were sampled from, for the layer description and fields.
struct TransectSource {
  std::string dem;        ///< DEM path
  std::string dem_crs;    ///< the DEM's CRS, e.g. "EPSG:4326"
  std::string lines;      ///< line layer path
  double spacing_m = 0.0; ///< station spacing [m]
};

/// Writes layer `transects` (LINESTRING through the sample points): fields id (as in
/// transect_<id>.csv), name, length_m, spacing_m, samples, crs (the CRS the stations were
/// measured in) and utm_zone (e.g. "43N" when a geographic DEM was walked in that UTM zone;
/// null when the DEM is projected). The layer is in the transects' CRS; if they were
/// walked in different UTM zones, in EPSG:4326 (said in the description). `ids` is
/// parallel to `transects`. Replaces `path`; throws IoError.
void write_transects_gpkg(const std::filesystem::path& path,
                          const std::vector<profiles::Transect>& transects,
                          const std::vector<std::string>& ids, const TransectSource& source);

/// "43N" / "17S" for "EPSG:32643" / "EPSG:32717"; empty for any other CRS name.
std::string utm_zone_label(const std::string& crs);

/// The CRS of a GDAL raster as "AUTH:CODE" (else its name; "none" without one). Throws
/// IoError if the raster cannot be opened.
std::string raster_crs(const std::string& raster_path);

}  // namespace runout::io
