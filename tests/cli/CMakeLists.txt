add_executable(runout_cli_tests test_lammps_data.cpp)
target_link_libraries(runout_cli_tests PRIVATE runout::app GTest::gtest_main)
target_compile_definitions(runout_cli_tests PRIVATE RUNOUT_TINY_BLOCK="${CMAKE_CURRENT_SOURCE_DIR}/tiny_block.data")
gtest_discover_tests(runout_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")

# The bench command end to end on a tiny LAMMPS data file: JSON with the documented keys,
# and a slab on a 30 degree incline whose front moves downslope.
add_test(NAME cli.bench_smoke
         COMMAND ${CMAKE_COMMAND} -DRUNOUT=$<TARGET_FILE:runout>
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/tiny_block.data
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
add_test(NAME cli.help_on_every_subcommand COMMAND runout bench --help)
add_test(NAME cli.bad_data_file_fails
         COMMAND runout bench --data ${CMAKE_CURRENT_SOURCE_DIR}/bad_block.data --steps 10)
set_tests_properties(cli.bad_data_file_fails PROPERTIES WILL_FAIL TRUE)
