#pragma once
// `runout help scenario`: the option table of scenario files, rendered from the declarations
// in schema.cpp (nothing here names an option).
#include <string>

namespace runout::scenario {

/// Plain text, aligned: per section its header and description, then per key a row of
/// key, unit, default and valid values, with the description below it.
std::string scenario_help();
/// The same table as Markdown (one table per section), for docs/scenario.md.
std::string scenario_help_markdown();

}  // namespace runout::scenario
