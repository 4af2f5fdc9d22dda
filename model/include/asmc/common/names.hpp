// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Column and state names numbered from 1, as in the recorder CSV ("sigma1", "u2", ...).
#include <string>
#include <vector>

namespace asmc {

/// {stem1, stem2, ..., stemN}: the names of the components of an N-vector.
inline std::vector<std::string> numbered_names(const std::string& stem, int n) {
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(n > 0 ? n : 0));
  for (int i = 1; i <= n; ++i) out.push_back(stem + std::to_string(i));
  return out;
}

}  // namespace asmc
