add_executable(runout_core_tests
  test_integrator.cpp
  test_contact_laws.cpp
  test_walls.cpp
  test_energy.cpp
  test_input.cpp
  test_determinism.cpp
  test_bonds.cpp
  test_state.cpp
  test_attraction.cpp
  test_pore_water.cpp
  test_hard_cases.cpp
  test_sleep.cpp
  test_team_queue.cpp
  test_team_sync.cpp
  test_particles.cpp
  test_anchor.cpp
  test_neighbor_search.cpp
)
target_link_libraries(runout_core_tests PRIVATE runout::core GTest::gtest_main)
gtest_discover_tests(runout_core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
                     TEST_FILTER "-Determinism.*"
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
# The thread-count tests use two threads: run them alone, not beside another test.
gtest_discover_tests(runout_core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
                     TEST_FILTER "Determinism.*"
                     PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" RUN_SERIAL TRUE)
