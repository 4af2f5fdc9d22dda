// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc check SUITE.toml --out DIR [--set k=v]... [--threads N] [--resume]` (docs/check.md).
#include "asmc/app/suite_command.hpp"

namespace {
const bool registered = asmc::app::register_command(
    "check", "Property-based check of a scenario: sample cases, find and shrink counterexamples",
    asmc::app::suite_command(asmc::app::run_check, "Suite file (TOML)"));
}  // namespace
