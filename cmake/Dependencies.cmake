# Every third-party dependency is found here, once. All come from Debian 12 packages
# installed by scripts/setup.sh.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(tomlplusplus REQUIRED IMPORTED_TARGET tomlplusplus)
# Open MPI is optional: without it `runout map` runs its batches serially (app/batch/ranks.hpp).
if(RUNOUT_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(RUNOUT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(RUNOUT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
