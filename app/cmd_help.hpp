#pragma once
#include <CLI/CLI.hpp>

namespace runout::app {
/// `runout help scenario`: every scenario option with unit, default, range and meaning.
void add_help_command(CLI::App& app);
}  // namespace runout::app
