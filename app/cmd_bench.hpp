#pragma once
#include <CLI/CLI.hpp>

namespace runout::app {
/// `runout bench`: the LAMMPS side-by-side kernel benchmark (bench/README.md).
void add_bench_command(CLI::App& app);
}  // namespace runout::app
