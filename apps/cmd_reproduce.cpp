// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc reproduce --out DIR [--only ID]... [--quick] [--manifest FILE]` (docs/reproduce.md).
#include <filesystem>
#include <system_error>

#include "asmc/app/command.hpp"
#include "asmc/app/reproduce.hpp"

namespace {
// The chapter-5 manifest: beside an installed binary its installed copy
// (<prefix>/share/asmc/scenarios), otherwise the source tree's.
std::filesystem::path default_manifest() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path() / ASMC_INSTALLED_MANIFEST;
    if (std::filesystem::exists(installed, ec)) return installed.lexically_normal();
  }
  return ASMC_DEFAULT_MANIFEST;
}

const bool registered = asmc::app::register_command(
    "reproduce", "Run every chapter-5 study: figures, claims table, report.md",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<asmc::app::ReproduceOptions>();
      o->manifest = default_manifest();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--manifest", o->manifest, "Study manifest (TOML)")->capture_default_str();
      sub.add_option("--only", o->only, "Run only these study ids (repeatable), e.g. 5.1.1");
      sub.add_flag("--quick", o->quick, "Cap every horizon at 2 s (smoke test, not the study)");
      sub.add_option("--threads", o->threads,
                     "Runs simulated at once, -1 all cores (the outputs do not depend on it)")
          ->check(asmc::app::threads_rule());
      return [o] { return asmc::app::run_reproduce(*o); };
    });
}  // namespace
