// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Running the built `asmc` binary from tests: exit code and captured stderr/stdout.
#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace asmc_test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

/// `env` ("NAME=value ...") is prepended to the command line (empty: none).
inline CliResult run_asmc(const std::string& args, const std::string& env = "") {
  std::string cmd = env.empty() ? std::string(ASMC_EXE) : env + " " + ASMC_EXE;
  cmd.append(" ").append(args).append(" 2>&1");
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A fresh empty directory under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(ASMC_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline std::filesystem::path source(const std::string& rel) {
  return std::filesystem::path(ASMC_SOURCE_DIR) / rel;
}

}  // namespace asmc_test
