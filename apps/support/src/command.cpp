// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/command.hpp"

#include <unistd.h>

#include <algorithm>
#include <string>

#include "asmc/common/errors.hpp"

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

namespace {
std::string threads_problem(long long n) {
  if (n == -1 || (n >= 1 && n <= kMaxThreads)) return "";
  return "threads must be -1 (all cores) or 1 to " + std::to_string(kMaxThreads) + " (got " +
         std::to_string(n) + ")";
}
}  // namespace

CLI::Validator threads_rule() {
  return CLI::Validator(
      [](std::string& text) {
        long long n = 0;
        std::size_t used = 0;
        try {
          n = std::stoll(text, &used);
        } catch (const std::exception&) {
          return std::string("threads must be an integer (got " + text + ")");
        }
        if (used != text.size())
          return std::string("threads must be an integer (got " + text + ")");
        return threads_problem(n);
      },
      "-1 or 1..256");
}

int checked_threads(long long n, const std::string& where) {
  if (const std::string p = threads_problem(n); !p.empty()) throw InputError(where, p);
  return static_cast<int>(n);
}

bool show_progress() {
  return isatty(STDERR_FILENO) != 0;
}

}  // namespace asmc::app
