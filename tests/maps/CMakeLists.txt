# maps tests.
#
# ---- validation (wt-valid) -------------------------------------------------------------
# runout::maps_validation against small GeoTIFFs (tests/support/synthetic_raster.hpp) and
# field files written with OGR, and `runout validate` end to end; the shipped SYNTHETIC
# Malin site (data/malin-site/) read by profiles::sample_transects.
find_package(GDAL REQUIRED)

add_executable(runout_validation_tests
  test_validation.cpp
  test_malin_site.cpp
)
target_include_directories(runout_validation_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_validation_tests PRIVATE runout::maps_validation runout::profiles
                      runout::scenario GDAL::GDAL nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(runout_validation_tests PRIVATE
                           RUNOUT_EXE="$<TARGET_FILE:runout>"
                           RUNOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           RUNOUT_MAKE_SITE_EXE="$<TARGET_FILE:runout_make_malin_site>")
add_dependencies(runout_validation_tests runout runout_make_malin_site)
gtest_discover_tests(runout_validation_tests TEST_PREFIX "maps." DISCOVERY_TIMEOUT 30
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
# ---- end validation ---------------------------------------------------------------------
# ---- map step (wt-maps) ----------------------------------------------------------------
# runout::maps: envelopes, intensity rules, grids, rasterising between transects, raster
# and vector outputs (read back with GDAL), and `runout map` end to end on a synthetic DEM.
find_package(GDAL REQUIRED)

add_executable(runout_maps_tests
  test_envelopes.cpp
  test_exceedance.cpp
  test_intensity.cpp
  test_grid.cpp
  test_rasterise.cpp
  test_outputs.cpp
  test_cmd_map.cpp
)
target_link_libraries(runout_maps_tests PRIVATE runout::maps runout::app runout::options GDAL::GDAL
                      GTest::gtest_main)
target_include_directories(runout_maps_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(runout_maps_tests PRIVATE
                           RUNOUT_EXE="$<TARGET_FILE:runout>"
                           RUNOUT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(runout_maps_tests runout)
gtest_discover_tests(runout_maps_tests TEST_PREFIX "maps." DISCOVERY_TIMEOUT 30
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
# ---- end map step ----------------------------------------------------------------------
