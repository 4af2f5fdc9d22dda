// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Expectation files under proofs_tests/apps/expected/ (docs/golden.md): one line per fact
/// (a claim's verdict, a document's example count), '#' lines are comments, so a change
/// shows as one line in review and merges line by line. With ASMC_UPDATE_EXPECTED set in
/// the environment a test rewrites its file from what it measured instead of comparing.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace asmc_test {

inline std::filesystem::path expected_file(const std::string& name) {
  return std::filesystem::path(ASMC_SOURCE_DIR) / "proofs_tests" / "apps" / "expected" / name;
}

inline std::vector<std::string> expected_lines(const std::string& name) {
  std::ifstream in(expected_file(name));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

/// Compares `actual` with the file's lines (in order), naming each line that is missing or
/// new; or rewrites the file (`header`: its comment lines) under ASMC_UPDATE_EXPECTED.
inline void check_expected(const std::string& name, const std::string& header,
                           const std::vector<std::string>& actual) {
  if (std::getenv("ASMC_UPDATE_EXPECTED") != nullptr) {
    std::ofstream out(expected_file(name));
    out << header;
    for (const auto& l : actual) out << l << "\n";
    WARN("rewrote " << expected_file(name).string());
    return;
  }
  const auto expected = expected_lines(name);
  std::string diff;
  for (const auto& l : expected)
    if (std::find(actual.begin(), actual.end(), l) == actual.end()) diff += "- " + l + "\n";
  for (const auto& l : actual)
    if (std::find(expected.begin(), expected.end(), l) == expected.end()) diff += "+ " + l + "\n";
  INFO(expected_file(name).string() << " (- expected, + found; regenerate with "
                                       "ASMC_UPDATE_EXPECTED=1, docs/golden.md):\n"
                                    << diff);
  CHECK(actual == expected);
}

}  // namespace asmc_test
