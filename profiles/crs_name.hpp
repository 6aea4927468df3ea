#pragma once
// The short name of a coordinate reference system for messages and reports: "EPSG:32643"
// where it has an authority and a code, else its own name. Header-only, so that maps/ can
// use it without linking the profiles; every user reads GDAL/OGR already.
#include <ogr_spatialref.h>

#include <string>

namespace runout::profiles {

inline std::string crs_name(const OGRSpatialReference& s) {
  const char* auth = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (auth && code) return std::string(auth) + ":" + code;
  const char* name = s.GetName();
  return name ? name : "unnamed CRS";
}

}  // namespace runout::profiles
