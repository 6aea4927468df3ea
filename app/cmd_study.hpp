#pragma once
#include <CLI/CLI.hpp>

namespace runout::app {

/// `runout study SCENARIO --vary KEY=V1,V2,... [--vary ...] [--zip] --out DIR [--threads N]
/// [--transect ID] [--reference N] [--tolerance F]`: the scenario run with each combination
/// of values, each into DIR/<variant>/, and compared with the finest variant: DIR/study.csv,
/// study.md, study.json, speed_vs_error.png (docs/speed-vs-error.md).
void add_study_command(CLI::App& app);

}  // namespace runout::app
