// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Running the built `asmc` binary with an argument vector (posix_spawn, no shell): tests of
/// hostile strings pass them as they are, and nothing of them is interpreted on the way.
#include <fcntl.h>
#include <pty.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace asmc_test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// A fresh empty directory under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(ASMC_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path source(const std::string& rel) {
  return std::filesystem::path(ASMC_SOURCE_DIR) / rel;
}

/// Runs the program all[0] (searched on PATH when it has no '/') with the arguments all[1..],
/// environment `env` ("NAME=value"; empty: this process's), in `cwd` (empty: this
/// process's); stdout and stderr together in the result; exit code -1 if it did not start.
inline CliResult run_program(std::vector<std::string> all, const std::vector<std::string>& env = {},
                             const std::filesystem::path& cwd = {}) {
  const auto log = std::filesystem::path(ASMC_BINARY_DIR) / "test-scratch" /
                   (".spawn-" + std::to_string(::getpid()) + ".log");
  std::filesystem::create_directories(log.parent_path());
  std::vector<char*> argv, envp;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  CliResult r;
  pid_t pid = 0;
  const int err =
      posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), env.empty() ? environ : envp.data());
  posix_spawn_file_actions_destroy(&fa);
  r.exit_code = -1;
  if (err != 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_file(log);
  std::filesystem::remove(log);
  return r;
}

/// Runs ASMC_EXE with `args` (run_program).
inline CliResult run_argv(const std::vector<std::string>& args,
                          const std::vector<std::string>& env = {},
                          const std::filesystem::path& cwd = {}) {
  std::vector<std::string> all{ASMC_EXE};
  all.insert(all.end(), args.begin(), args.end());
  return run_program(std::move(all), env, cwd);
}

/// Runs ASMC_EXE with `args` in `cwd` on a pseudo-terminal (stdin, stdout and stderr are
/// the terminal, as for a user at a shell): what the progress lines look like.
inline CliResult run_on_terminal(const std::vector<std::string>& args,
                                 const std::filesystem::path& cwd) {
  std::vector<std::string> all{ASMC_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  CliResult r;
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return r;
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    if (chdir(cwd.c_str()) != 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  char buf[4096];
  for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) r.output.append(buf, n);
  close(master);  // read fails with EIO once the child has closed the terminal
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// This process's environment with NAME=value entries added or replaced.
inline std::vector<std::string> environment_with(const std::vector<std::string>& changes) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& c : changes)
      replaced |= entry.substr(0, entry.find('=') + 1) == c.substr(0, c.find('=') + 1);
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), changes.begin(), changes.end());
  return env;
}

}  // namespace asmc_test
