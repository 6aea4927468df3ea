# io: the output writers and readers (GeoPackage, HDF5, PNG) and `runout transect` and
# `runout prepare` end to end. The tests make their own GeoTIFF and line files with GDAL
# and run the built `runout` for the command-line cases.
find_package(GDAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_executable(runout_io_tests
  test_hdf5_slope.cpp
  test_geopackage.cpp
  test_section_png.cpp
  test_png_file.cpp
  test_cmd_transect.cpp
  test_cmd_prepare_outputs.cpp
)
target_link_libraries(runout_io_tests PRIVATE runout::app runout::io runout::options
                      GDAL::GDAL HDF5::HDF5 PkgConfig::CAIRO GTest::gtest_main)
target_compile_definitions(runout_io_tests PRIVATE
                           RUNOUT_EXE="$<TARGET_FILE:runout>"
                           RUNOUT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(runout_io_tests runout)
gtest_discover_tests(runout_io_tests TEST_PREFIX "io." DISCOVERY_TIMEOUT 30
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
