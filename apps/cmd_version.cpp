// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc info`: versions and the build's settings (rounding flags, prebuilt scalars).
#include <iostream>

#include "asmc/app/command.hpp"

namespace {
const bool registered = asmc::app::register_command(
    "info", "Print the build's version and settings", [](CLI::App&) -> asmc::app::Action {
      return [] {
        std::cout << "asmc 0.1.0 (GPL-3.0-or-later)\n"
                  << "compiler: " << __VERSION__ << "\n"
                  << "build type: " << ASMC_BUILD_TYPE << "\n"
                  << "flags: " << ASMC_BUILD_FLAGS << "\n";
        return 0;
      };
    });
}  // namespace
