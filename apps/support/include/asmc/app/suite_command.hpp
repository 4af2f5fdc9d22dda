// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The command-line options `asmc check` and `asmc sweep` share (docs/check.md).
#include "asmc/app/check.hpp"
#include "asmc/app/command.hpp"

namespace asmc::app {

/// SUITE --out DIR [--set key=value]... [--threads N] [--resume], then `run`.
inline Setup suite_command(int (*run)(const SuiteRunOptions&), const char* what) {
  return [run, what](CLI::App& sub) -> Action {
    auto o = std::make_shared<SuiteRunOptions>();
    auto suite = std::make_shared<std::string>(), out = std::make_shared<std::string>();
    sub.add_option("suite", *suite, what)->required();
    sub.add_option("--out", *out, "Output directory")->required();
    sub.add_option("--set", o->overrides, "Override a key of the suite file: key=value");
    sub.add_option("--threads", o->threads,
                   "Worker threads, -1 all cores (default: the file's, else all cores)")
        ->check(threads_rule());
    sub.add_flag("--resume", o->resume, "Continue an interrupted run from DIR/checkpoint.json");
    return [o, suite, out, run] {
      o->suite = *suite;
      o->out = *out;
      return run(*o);
    };
  };
}

}  // namespace asmc::app
