// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/command.hpp"

#include <unistd.h>

#include <algorithm>

namespace asmc::app {
namespace {
std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> commands;
  return commands;
}
}  // namespace

bool register_command(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
  return true;
}

std::vector<CommandSpec> registered_commands() {
  auto commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return commands;
}

bool show_progress() {
  return isatty(STDERR_FILENO) != 0;
}

}  // namespace asmc::app
