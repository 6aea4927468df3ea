#include "app/cmd_help.hpp"

#include <iostream>

#include "app/scenario/help.hpp"

namespace runout::app {

void add_help_command(CLI::App& app) {
  auto* help = app.add_subcommand("help", "Reference documentation");
  help->require_subcommand(1);
  auto* scenario = help->add_subcommand(
      "scenario", "Every scenario-file option: section, key, unit, default, valid range, meaning");
  bool markdown = false;
  scenario->add_flag("--markdown", markdown, "print as a Markdown table");
  scenario->callback([scenario]() {
    const bool md = scenario->get_option("--markdown")->as<bool>();
    std::cout << (md ? runout::scenario::scenario_help_markdown() : runout::scenario::scenario_help());
  });
}

}  // namespace runout::app
