// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Numbers in the texts of events and messages: the shortest decimal that reads back to the
/// same double (std::to_chars), so a time in a text is as precise as the one in the JSON.
#include <charconv>
#include <string>

namespace asmc::filippov {

inline std::string shortest(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace asmc::filippov
