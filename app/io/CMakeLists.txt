# io: output files beside the CSVs - GeoPackage (GDAL/OGR), HDF5 (C++ API) and PNG (Cairo,
# libpng).
# Kept apart from core/ and profiles/: only the app links these libraries.
find_package(GDAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
# GLOBAL: app/run's figures include app/io/plot.hpp (cairo.h) too.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

# Writing via a temporary name, on its own so that maps/ can use it without linking the
# profiles and the kernel.
add_library(runout_io_atomic STATIC atomic_file.cpp)
add_library(runout::io_atomic ALIAS runout_io_atomic)
target_include_directories(runout_io_atomic PUBLIC ${PROJECT_SOURCE_DIR})

# PNG files of Cairo surfaces (libpng), for the figures of io and of maps/.
find_package(PNG REQUIRED)
add_library(runout_io_png STATIC png_file.cpp)
add_library(runout::io_png ALIAS runout_io_png)
target_include_directories(runout_io_png PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_io_png PUBLIC PkgConfig::CAIRO PRIVATE runout::io_atomic PNG::PNG)

add_library(runout_io STATIC
  slope_data.cpp
  geopackage.cpp
  hdf5_file.cpp
  hdf5_slope.cpp
  plot.cpp
  section_png.cpp
)
add_library(runout::io ALIAS runout_io)
target_include_directories(runout_io PUBLIC ${PROJECT_SOURCE_DIR})
# HDF5::HDF5 (CMake's FindHDF5) carries ${HDF5_LIBRARIES}, which with COMPONENTS CXX holds
# libhdf5_cpp and libhdf5, and ${HDF5_INCLUDE_DIRS} (Debian: /usr/include/hdf5/serial).
target_link_libraries(runout_io
  PUBLIC runout::profiles runout::options runout::io_atomic runout::io_png PkgConfig::CAIRO
  PRIVATE GDAL::GDAL HDF5::HDF5)
