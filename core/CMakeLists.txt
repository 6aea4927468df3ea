# core: the DEM physics. No files, no printing, no GDAL/HDF5; OpenMP only.
add_library(runout_core
  particles.cpp
  walls.cpp
  material.cpp
  simulation.cpp
  simulation_state.cpp
  neighbor_search.cpp
  pore_water.cpp
  sleep.cpp
)
add_library(runout::core ALIAS runout_core)
target_include_directories(runout_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_core PUBLIC runout::options OpenMP::OpenMP_CXX)
