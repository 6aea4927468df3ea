# profiles: slope cross-sections (CSV transects or DEM samples) -> walls and a packed slope.
# CGAL (header-only) for polyline simplification and polygon checks; GDAL for DEM transects.
find_package(CGAL REQUIRED)
find_package(GDAL REQUIRED)

add_library(runout_profiles
  profile_csv.cpp
  geometry.cpp
  packing.cpp
  slope.cpp
  dem_transect.cpp
)
add_library(runout::profiles ALIAS runout_profiles)
target_include_directories(runout_profiles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_profiles
  PUBLIC runout::core runout::options
  PRIVATE CGAL::CGAL GDAL::GDAL)

# Packing benchmark (a plain timing program; the figures go to bench/RESULTS.md).
add_executable(runout_bench_packing bench_packing.cpp)
target_link_libraries(runout_bench_packing PRIVATE runout::profiles runout::options)
