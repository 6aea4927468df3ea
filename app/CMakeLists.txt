# app: the command line, scenario files and output writers. Everything but main() is in a
# library so that the tests can reach it.
add_subdirectory(io)  # runout::io: walls.gpkg, slope.h5, slope.png, transects.gpkg
add_subdirectory(scenario)  # runout::scenario: scenario files, option declarations, help
add_library(runout_app STATIC
  batch/ranks.cpp
  batch/transect_batch.cpp
  calibrate/biaxial.cpp
  calibrate/calibration.cpp
  calibrate/cmd_calibrate.cpp
  calibrate/mohr_coulomb.cpp
  calibrate/plots.cpp
  cmd_bench.cpp
  cmd_help.cpp
  cmd_map.cpp
  cmd_prepare.cpp
  cmd_run.cpp
  cmd_study.cpp
  cmd_transect.cpp
  cmd_validate.cpp
  ensemble/members.cpp
  lammps_data.cpp
  limits.cpp
  output_files.cpp
  run/checkpoint.cpp
  run/recorder.cpp
  run/run_figures.cpp
  run/run_outputs.cpp
  run/run_transect.cpp
  run/static_watch.cpp
  run/transect_setup.cpp
  run/trigger.cpp
  study/study.cpp
  study/study_plot.cpp
  study/vary.cpp
)
add_library(runout::app ALIAS runout_app)
target_link_libraries(runout_app PUBLIC runout::core runout::profiles runout::options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_link_libraries(runout_app PUBLIC runout::io)
target_link_libraries(runout_app PUBLIC runout::scenario)
# app/run writes checkpoints and run.h5 with the HDF5 C++ API and fmt.
find_package(HDF5 REQUIRED COMPONENTS CXX)
target_link_libraries(runout_app PRIVATE HDF5::HDF5 fmt::fmt)
target_link_libraries(runout_app PUBLIC runout::maps_validation)  # runout validate

# calibrate/plots.cpp draws with Cairo; OpenMP runs the calibration tests side by side.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(OpenMP REQUIRED)
target_link_libraries(runout_app PRIVATE PkgConfig::CAIRO OpenMP::OpenMP_CXX)
target_link_libraries(runout_app PUBLIC runout::maps)
# The bundled data (intensity rules) of `runout map`; $RUNOUT_DATA_DIR overrides it.
target_compile_definitions(runout_app PRIVATE RUNOUT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The source revision goes into the digest of every run (app/run/run_transect.cpp), so that
# results and checkpoints of another version of the code are never reused. Taken when CMake
# configures; "unknown" outside a git checkout.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE RUNOUT_SOURCE_ID OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR RUNOUT_SOURCE_ID STREQUAL "")
  set(RUNOUT_SOURCE_ID "unknown")
endif()
set_source_files_properties(run/run_transect.cpp PROPERTIES
                            COMPILE_DEFINITIONS "RUNOUT_SOURCE_ID=\"${RUNOUT_SOURCE_ID}\"")

# Open MPI, when installed (scripts/setup.sh installs it): `mpirun -np N runout map` spreads
# transect runs over ranks (app/batch/ranks.hpp). Without it the build is serial.
# (found in cmake/Dependencies.cmake, option RUNOUT_MPI)
if(RUNOUT_MPI AND MPI_CXX_FOUND)
  target_link_libraries(runout_app PRIVATE MPI::MPI_CXX)
  set_property(SOURCE batch/ranks.cpp APPEND PROPERTY COMPILE_DEFINITIONS RUNOUT_HAVE_MPI)
  message(STATUS "runout: MPI found (MPI ${MPI_CXX_VERSION}); transect batches can run over ranks")
else()
  message(STATUS "runout: built without MPI (serial batches only)")
endif()

add_executable(runout main.cpp)
target_link_libraries(runout PRIVATE runout::app)
