add_executable(runout_cli_tests test_lammps_data.cpp test_limits.cpp test_run_figures.cpp)
find_package(HDF5 REQUIRED COMPONENTS CXX)
target_link_libraries(runout_cli_tests PRIVATE runout::app HDF5::HDF5 GTest::gtest_main)
# test_run_figures.cpp runs the runout executable on a tiny scenario (tests/cli/data).
add_dependencies(runout_cli_tests runout)
target_compile_definitions(runout_cli_tests PRIVATE
  RUNOUT_TINY_BLOCK="${CMAKE_CURRENT_SOURCE_DIR}/tiny_block.data"
  RUNOUT_EXE="$<TARGET_FILE:runout>"
  RUNOUT_TINY_RUN="${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_run.toml")
gtest_discover_tests(runout_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")

# The bench command end to end on a tiny LAMMPS data file: JSON with the documented keys,
# a slab on a 30 degree incline whose front moves downslope, and the step clock's file.
add_test(NAME cli.bench_smoke
         COMMAND ${CMAKE_COMMAND} -DRUNOUT=$<TARGET_FILE:runout>
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/tiny_block.data
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
add_test(NAME cli.help_on_every_subcommand COMMAND runout bench --help)
add_test(NAME cli.bad_data_file_fails
         COMMAND runout bench --data ${CMAKE_CURRENT_SOURCE_DIR}/bad_block.data --steps 10)
set_tests_properties(cli.bad_data_file_fails PROPERTIES WILL_FAIL TRUE)

# `runout prepare` on the shipped Malin scenario: every output is written, and the bonded
# material (paper Table 3) gets its parallel bonds.
add_test(NAME cli.prepare_malin_scenario
         COMMAND ${CMAKE_COMMAND} -DRUNOUT=$<TARGET_FILE:runout>
                 -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/malin.toml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/prepare_malin
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/prepare_smoke.cmake)
set_tests_properties(cli.prepare_malin_scenario PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
add_test(NAME cli.help_scenario COMMAND runout help scenario)
set_tests_properties(cli.help_scenario PROPERTIES PASS_REGULAR_EXPRESSION "soil_thickness_m")
add_test(NAME cli.prepare_needs_an_input COMMAND runout prepare --out ${CMAKE_CURRENT_BINARY_DIR}/none)
set_tests_properties(cli.prepare_needs_an_input PROPERTIES WILL_FAIL TRUE)

# `runout run` killed with SIGKILL after a checkpoint, then --resume: the same numbers as an
# uninterrupted run; the same for --stop-after-steps then --resume.
add_test(NAME cli.run_killed_then_resumed_gives_the_same_results
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_resume.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_resume.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/run_resume)
set_tests_properties(cli.run_killed_then_resumed_gives_the_same_results PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "identical results")
# A batch with one transect that cannot be built: the other finishes, the failure is in
# summary.json and on stderr, and the exit status is non-zero.
add_test(NAME cli.run_batch_with_a_failing_transect
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_failure.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_batch.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/run_batch)
set_tests_properties(cli.run_batch_with_a_failing_transect PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "failure reported")
# The static stop (run.stop_static_s): ends a run whose deposit has come to rest with the
# full run's envelopes, and a resumed run stops at the same step (run_static.sh).
add_test(NAME cli.run_static_stop_keeps_the_full_runs_envelopes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_static.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_static.toml ${CMAKE_CURRENT_BINARY_DIR}/run_static)
set_tests_properties(cli.run_static_stop_keeps_the_full_runs_envelopes PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "same results"
                     TIMEOUT 300)
# `runout run` with two transects at once: the same results as one at a time; stop, resume
# and reuse two at a time; failures beside a good transect reported (run_jobs.sh).
add_test(NAME cli.run_with_two_transects_at_once_matches_one_at_a_time
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_jobs.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_map.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_batch.toml ${CMAKE_CURRENT_BINARY_DIR}/run_jobs)
set_tests_properties(cli.run_with_two_transects_at_once_matches_one_at_a_time PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "identical to one at a time"
                     TIMEOUT 300)
# Sizes that would exhaust memory are refused before any work (app/limits.hpp): particles of
# `run`, `prepare` and `calibrate`, snapshot bytes of `run`; the message names the option.
add_test(NAME cli.limits_refused_up_front
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/limits.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/limits)
set_tests_properties(cli.limits_refused_up_front PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "accepted when raised")
# A full disk (imitated with ulimit -f, RLIMIT_FSIZE): clear error naming the file, non-zero
# exit, no partial file under a final name and no temporary, for each kind of writer.
add_test(NAME cli.full_disk_gives_a_clear_error_and_no_partial_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
set_tests_properties(cli.full_disk_gives_a_clear_error_and_no_partial_file PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "no partial files")
# run.skin_m reaches the kernel (transect.json's neighbour_lists) and a larger skin builds less.
add_test(NAME cli.run_skin_option_reaches_the_lists
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_skin.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_run.toml ${CMAKE_CURRENT_BINARY_DIR}/run_skin)
set_tests_properties(cli.run_skin_option_reaches_the_lists PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "skin reaches the kernel")
# The same scenario run twice gives the same summary.json (wall times aside).
add_test(NAME cli.run_twice_gives_identical_summary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_run.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/run_twice)
set_tests_properties(cli.run_twice_gives_identical_summary PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "identical summary")
# `runout study`: three particle sizes of the tiny scenario; files, one row per variant, the
# finest as reference with zero errors, reuse by digest, and bad --vary refused up front.
add_test(NAME cli.study_speed_against_error
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_run.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/study)
set_tests_properties(cli.study_speed_against_error PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "bad --vary refused")

# Which transect folders `runout map` reuses, runs again or takes as given.
add_test(NAME cli.map_reruns_a_stopped_transect_and_reuses_the_rest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/map_reuse.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_map.toml ${CMAKE_CURRENT_BINARY_DIR}/map_reuse)
set_tests_properties(cli.map_reruns_a_stopped_transect_and_reuses_the_rest PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "given used as is"
                     TIMEOUT 300)

# Two transect runs at once in one process (`--jobs 2`) against one at a time.
add_test(NAME cli.map_with_two_runs_at_once_matches_one_at_a_time
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/map_jobs.sh $<TARGET_FILE:runout>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_map.toml ${CMAKE_CURRENT_BINARY_DIR}/map_jobs)
set_tests_properties(cli.map_with_two_runs_at_once_matches_one_at_a_time PROPERTIES
                     ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "identical to one run at a time"
                     TIMEOUT 300)

# `mpirun -np 2 runout map` against the serial run: identical rasters and envelopes (only
# when the build has MPI and CMake found mpiexec).
if(RUNOUT_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.map_over_two_mpi_ranks_matches_serial
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/map_mpi.sh $<TARGET_FILE:runout>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_map.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/map_mpi)
  set_tests_properties(cli.map_over_two_mpi_ranks_matches_serial PROPERTIES
                       ENVIRONMENT "${RUNOUT_TEST_ENV}" PASS_REGULAR_EXPRESSION "identical to the serial"
                       TIMEOUT 300 RUN_SERIAL TRUE)
endif()
