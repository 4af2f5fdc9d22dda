// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// Fuzz target: the `--set key=value` parser (apps/support/toml_reader.hpp). Each line of
/// the input is one assignment, applied to a small scenario document. The document with the
/// overrides must then print as TOML that parses back to the same text (the replayable
/// scenario of `asmc verify`'s replay.toml). A clean refusal is an InputError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"

namespace {

constexpr const char* kBase = R"(name = "fuzz"
[plant]
type = "linear"
dof = 1
[sim]
h = 1e-3
t_end = 1.0
[[inputs]]
name = "u"
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  std::string text;
  try {
    text = asmc::app::TomlDocument::parse(kBase, "fuzz.toml", overrides).text();
  } catch (const asmc::InputError&) {
    return 0;  // the clean refusal
  }
  // the printed document is a scenario again (an InputError here escapes: a finding), and
  // printing it again changes nothing
  if (asmc::app::TomlDocument::parse(text, "fuzz-replay.toml").text() != text) std::abort();
  return 0;
}
