// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Running the built `asmc` binary from a command line written as one string, as in the docs:
/// the string is split into words here (no shell sees it) and run with an argument vector.
#include <stdexcept>
#include <string>
#include <vector>

#include "asmc_test/spawn.hpp"

namespace asmc_test {

/// The words of `line` as a POSIX shell splits them, without expansions: blanks separate,
/// '...' is literal, "..." keeps \" and \\ escapes, a backslash outside quotes escapes the next
/// character. Redirections, pipes and $ are ordinary characters: nothing is interpreted.
inline std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(std::move(word));
      word.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\'') {
      const auto end = line.find('\'', i + 1);
      if (end == std::string::npos) throw std::invalid_argument("unterminated ' in: " + line);
      word.append(line, i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      for (++i; i < line.size() && line[i] != '"'; ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == '"' || line[i + 1] == '\\'))
          ++i;
        word += line[i];
      }
      if (i >= line.size()) throw std::invalid_argument("unterminated \" in: " + line);
    } else if (c == '\\' && i + 1 < line.size()) {
      word += line[++i];
    } else {
      word += c;
    }
  }
  if (in_word) words.push_back(std::move(word));
  return words;
}

/// Runs ASMC_EXE with the words of `args`; `env`: "NAME=value ..." added to this process's
/// environment (empty: none).
inline CliResult run_asmc(const std::string& args, const std::string& env = "") {
  return run_argv(split_words(args),
                  env.empty() ? std::vector<std::string>{} : environment_with(split_words(env)));
}

}  // namespace asmc_test
