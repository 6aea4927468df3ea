#pragma once
#include <CLI/CLI.hpp>

namespace runout::app {
/// `runout prepare`: a profile to walls and a packed, settled slope.
void add_prepare_command(CLI::App& app);
}  // namespace runout::app
