#pragma once
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>


namespace runout::app {

/// `runout run SCENARIO --out DIR [--threads N] [--resume]`: every transect end to end.
void add_run_command(CLI::App& app);

}  // namespace runout::app
