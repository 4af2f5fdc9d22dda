// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc reproduce --out DIR [--only ID]... [--quick] [--manifest FILE]` (docs/reproduce.md).
#include "asmc/app/command.hpp"
#include "asmc/app/reproduce.hpp"

namespace {
const bool registered = asmc::app::register_command(
    "reproduce", "Run every chapter-5 study: figures, claims table, report.md",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<asmc::app::ReproduceOptions>();
      o->manifest = std::string(ASMC_DEFAULT_MANIFEST);
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--manifest", o->manifest, "Study manifest (TOML)")->capture_default_str();
      sub.add_option("--only", o->only, "Run only these study ids (repeatable), e.g. 5.1.1");
      sub.add_flag("--quick", o->quick, "Cap every horizon at 2 s (smoke test, not the study)");
      return [o] { return asmc::app::run_reproduce(*o); };
    });
}  // namespace
