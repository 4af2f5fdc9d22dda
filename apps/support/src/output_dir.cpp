// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/output_dir.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "asmc/common/errors.hpp"

namespace fs = std::filesystem;

namespace asmc::app {

namespace {

constexpr const char* kStagingPrefix = ".asmc-partial-";
constexpr const char* kManifest = ".asmc-outputs";

std::vector<std::string>& figure_failures() {
  static std::vector<std::string> failures;
  return failures;
}

/// Removes the staging folders of processes that no longer run (killed or stopped runs).
void remove_dead_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0 || !e.is_directory(ec)) continue;
    const std::string digits = name.substr(std::string(kStagingPrefix).size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const auto pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || (::kill(pid, 0) != 0 && errno == ESRCH)) fs::remove_all(e.path(), ec);
  }
}

std::vector<std::string> read_manifest(const fs::path& dir) {
  std::vector<std::string> names;
  std::ifstream in(dir / kManifest);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) names.push_back(line);
  return names;
}

/// A name of an older manifest, kept only if it stays inside DIR ("a/b.csv", not "../x").
bool inside(const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

/// Adds the failed figures to summary.json (else report.json, else warnings.json) in staging.
void record_figure_failures(const fs::path& staging, std::vector<std::string>& names,
                            const std::vector<std::string>& failures) {
  for (const char* candidate : {"summary.json", "report.json"}) {
    const fs::path f = staging / candidate;
    if (!fs::exists(f)) continue;
    nlohmann::json j;
    try {
      std::ifstream in(f);
      j = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      continue;
    }
    if (!j.is_object()) continue;
    j["figure_warnings"] = failures;
    std::ofstream(f) << j.dump(2) << "\n";
    return;
  }
  names.push_back("warnings.json");
  std::ofstream(staging / "warnings.json")
      << nlohmann::json({{"figure_warnings", failures}}).dump(2) << "\n";
}

}  // namespace

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  created_ = !fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw InputError("--out " + dir_.string(), "cannot create directory: " + ec.message());
  remove_dead_staging(dir_);
  staging_ = dir_ / (kStagingPrefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw InputError("--out " + dir_.string(), "cannot write: " + ec.message());
  figures_before_ = figure_failures().size();
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (committed_) return;
  fs::remove_all(staging_, ec);
  if (created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);  // a refusal leaves nothing
}

fs::path OutputDir::file(const std::string& name) {
  if (!inside(name))
    throw InputError("--out " + dir_.string(), "output name '" + name + "' leaves the folder");
  names_.push_back(name);
  const fs::path p = staging_ / name;
  fs::create_directories(p.parent_path());
  return p;
}

void OutputDir::commit() {
  const auto& all = figure_failures();
  if (all.size() > figures_before_)
    record_figure_failures(
        staging_, names_,
        std::vector<std::string>(all.begin() + static_cast<long>(figures_before_), all.end()));
  std::vector<std::string> committed;
  for (const auto& name : names_) {
    const fs::path from = staging_ / name, to = dir_ / name;
    if (!fs::exists(from)) continue;
    fs::create_directories(to.parent_path());
    fs::rename(from, to);  // atomic per file on one filesystem
    committed.push_back(name);
  }
  // files an earlier run in this folder wrote and this one did not: stale, removed
  std::error_code ec;
  for (const auto& old : read_manifest(dir_))
    if (inside(old) && std::find(committed.begin(), committed.end(), old) == committed.end())
      fs::remove(dir_ / old, ec);
  {
    std::ofstream m(dir_ / kManifest);
    for (const auto& name : committed) m << name << "\n";
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

namespace {
/// Runs argv[0] (looked up in PATH) with `argv`, no shell, in `workdir`, stderr to
/// `stderr_file`; returns its exit status, 128 + signal, or -1 when it could not start.
int spawn_and_wait(const std::vector<std::string>& argv, const fs::path& workdir,
                   const fs::path& stderr_file) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, workdir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
}  // namespace

void run_gnuplot(const std::string& script, const fs::path& workdir) {
  const fs::path dir = fs::absolute(workdir);
  const fs::path script_file = dir / ".plot.gp", err_file = dir / ".plot.err";
  {
    std::ofstream out(script_file);
    out << script;
  }
  const int rc = spawn_and_wait({"gnuplot", script_file.string()}, dir, err_file);
  std::string err;
  {
    std::ifstream in(err_file);
    err.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::error_code ec;
  fs::remove(script_file, ec);
  fs::remove(err_file, ec);
  if (rc == 0) return;
  const std::string why =
      rc < 0 ? "gnuplot could not be started (is it installed?)" : "gnuplot failed: " + err;
  std::cerr << "asmc: warning: figure not made (results kept): " << why << "\n";
  figure_failures().push_back(why);
}

}  // namespace asmc::app
