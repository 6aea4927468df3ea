# scenario: declarative TOML scenario files. Options are declared once in schema.cpp; that
# table drives parsing, checking, messages and `runout help scenario` (docs/scenario.md).
add_library(runout_scenario STATIC
  options.cpp
  schema.cpp
  scenario.cpp
  help.cpp
)
add_library(runout::scenario ALIAS runout_scenario)
target_include_directories(runout_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runout_scenario
  PUBLIC runout::core runout::options PkgConfig::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
