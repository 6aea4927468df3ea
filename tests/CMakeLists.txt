add_executable(runout_tests dummy.cpp)
