# app: the command line, scenario files and output writers.
add_executable(runout
  main.cpp
  cmd_bench.cpp
  lammps_data.cpp
)
target_link_libraries(runout PRIVATE runout::core runout::options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
