// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Subcommand registry of the `asmc` binary. Each apps/cmd_*.cpp registers itself:
///
///   static const bool registered = asmc::app::register_command(
///       "simulate", "Simulate one scenario", [](CLI::App& sub) { ...; return run; });
///
/// The setup function declares the options on `sub` and returns the action, which returns
/// the exit code. InputError maps to exit 2, NumericalFailure to 3 (SPEC 7).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "asmc/exec/executor.hpp"

namespace asmc::app {

using Action = std::function<int()>;
using Setup = std::function<Action(CLI::App&)>;

struct CommandSpec {
  std::string name;
  std::string description;
  Setup setup;
};

/// Adds a subcommand to the registry; returns true (for static registration).
bool register_command(std::string name, std::string description, Setup setup);
/// All registered subcommands, sorted by name.
std::vector<CommandSpec> registered_commands();

/// The thread-count rule of every command (docs/trust.md): a count is -1 (all cores, at
/// most kMaxThreads) or 1 to kMaxThreads; anything else is refused.
inline constexpr int kMaxThreads = exec::kMaxThreads;
/// `--threads` under that rule (CLI11 reports a refusal with exit 2).
CLI::Validator threads_rule();
/// A count read from a file under that rule: returned as is, or InputError(where, ...).
int checked_threads(long long n, const std::string& where);

/// True when stderr is a terminal: long work shows a progress line then.
bool show_progress();

}  // namespace asmc::app
