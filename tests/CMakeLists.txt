# One test executable per module; each registers its GoogleTest cases with CTest.
include(GoogleTest)
add_subdirectory(core)
add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/CMakeLists.txt AND NOT RUNOUT_SKIP_PROFILES)
  add_subdirectory(profiles)
endif()
