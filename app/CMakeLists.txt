# app: the command line, scenario files and output writers. Everything but main() is in a
# library so that the tests can reach it.
add_library(runout_app STATIC
  cmd_bench.cpp
  cmd_prepare.cpp
  lammps_data.cpp
  output_files.cpp
)
add_library(runout::app ALIAS runout_app)
target_link_libraries(runout_app PUBLIC runout::core runout::profiles runout::options CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(runout main.cpp)
target_link_libraries(runout PRIVATE runout::app)
