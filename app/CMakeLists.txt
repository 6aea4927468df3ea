add_executable(runout main.cpp)
target_link_libraries(runout PRIVATE runout::core)
