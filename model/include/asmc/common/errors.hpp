// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The two failures every module reports, mapped to exit codes by the `asmc` command
/// (SPEC 7): bad input (2) and numerical failure (3).
#include <stdexcept>
#include <string>

namespace asmc {

/// Bad input: a scenario file, key, flag, formula or geometry that cannot be used.
/// `where` names the file and key (e.g. "scenarios/tss.toml: plant.mass").
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what) {}
};

/// A computation that could not be completed (divergence, no root, singular matrix).
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace asmc
