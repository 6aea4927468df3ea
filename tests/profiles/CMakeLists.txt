# The DEM test writes its own GeoTIFF and GeoPackage through GDAL.
find_package(GDAL REQUIRED)

add_executable(runout_profiles_tests
  test_profile_csv.cpp
  test_geometry.cpp
  test_packing.cpp
  test_slope.cpp
  test_dem_transect.cpp
)
target_link_libraries(runout_profiles_tests PRIVATE runout::profiles runout::options
                      GDAL::GDAL GTest::gtest_main)
target_compile_definitions(runout_profiles_tests PRIVATE
                           RUNOUT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# One OpenMP thread: the machine's cores are shared, and idle-spinning threads slow the
# kernel down by an order of magnitude when another job holds a core.
gtest_discover_tests(runout_profiles_tests TEST_PREFIX "profiles." DISCOVERY_TIMEOUT 30
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
