// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc sweep SWEEP.toml --out DIR [--set k=v]... [--threads N] [--resume]` (docs/sweep.md).
#include "asmc/app/suite_command.hpp"

namespace {
const bool registered = asmc::app::register_command(
    "sweep", "Grid or Latin-hypercube sweep of scenario parameters: metric table and figure",
    asmc::app::suite_command(asmc::app::run_sweep, "Sweep file (TOML)"));
}  // namespace
