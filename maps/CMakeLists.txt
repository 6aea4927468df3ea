# maps: rasters, vectors and validation.
#
# ---- validation (wt-valid) -------------------------------------------------------------
# `runout validate`: field data (OGR) against the rasters of `runout map` (GDAL); JSON,
# Markdown and PNG (Cairo) reports written atomically (runout::io). See docs/validation.md.
find_package(GDAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(runout_maps_validation STATIC
  validation.cpp
  validation_plots.cpp
)
add_library(runout::maps_validation ALIAS runout_maps_validation)
target_include_directories(runout_maps_validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_maps_validation
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE runout::io GDAL::GDAL PkgConfig::CAIRO)
# ---- end validation ---------------------------------------------------------------------
# ---- map step (wt-maps) ----------------------------------------------------------------
# `runout map`: per-transect envelopes to map-view hazard rasters and vectors (GDAL),
# triangulated between transects (CGAL), with a quick-look figure (Cairo). Does not depend
# on the kernel (core/) or on profiles/: the caller gives the transects' map positions.
# See docs/maps.md.
find_package(CGAL REQUIRED)
find_package(GDAL REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(runout_maps STATIC
  envelopes.cpp
  exceedance.cpp
  intensity.cpp
  grid.cpp
  rasterise.cpp
  raster_io.cpp
  summary.cpp
  vectors.cpp
  styles.cpp
  quicklook.cpp
)
add_library(runout::maps ALIAS runout_maps)
target_include_directories(runout_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_maps
  PUBLIC runout::options
  PRIVATE runout::io_atomic runout::io_png CGAL::CGAL GDAL::GDAL OpenSSL::Crypto PkgConfig::CAIRO
          PkgConfig::tomlplusplus)
# ---- end map step ----------------------------------------------------------------------
