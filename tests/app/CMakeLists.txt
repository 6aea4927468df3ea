# Tests of the app modules: scenario files (runout::scenario). Builds the library from here
# when app/CMakeLists.txt does not (yet) add it.
include(GoogleTest)
if(NOT TARGET runout_scenario)
  add_subdirectory(${PROJECT_SOURCE_DIR}/app/scenario ${CMAKE_BINARY_DIR}/app_scenario)
endif()

add_executable(runout_app_tests
  test_options.cpp
  test_scenario.cpp
  test_scenario_errors.cpp
  test_scenario_help.cpp
)
target_link_libraries(runout_app_tests PRIVATE runout::scenario fmt::fmt GTest::gtest_main GTest::gmock)
target_compile_definitions(runout_app_tests PRIVATE
  RUNOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(runout_app_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")

# `runout study --vary` (app/study/): options set in the scenario text, their messages, and
# the deposit-profile error; the ensemble's members; the run digest (app/run/); how many
# transect runs a batch makes at once (app/batch/); the static stop (app/run/). Needs the
# whole app library.
if(TARGET runout_app)
  add_executable(runout_study_tests test_study_vary.cpp test_ensemble_members.cpp test_run_digest.cpp
                 test_batch_concurrency.cpp test_static_watch.cpp)
  target_link_libraries(runout_study_tests PRIVATE runout::app GTest::gtest_main)
  target_compile_definitions(runout_study_tests PRIVATE RUNOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(runout_study_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${RUNOUT_TEST_ENV}")
endif()
