// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Atomic outputs (SPEC 7, docs/trust.md): files are written under DIR/.asmc-partial-<pid>/
/// and renamed into DIR by commit(). Without commit (an error), the staging folder is
/// removed, and DIR too when this run created it and it is empty: a refusal leaves nothing.
/// A killed run leaves only its hidden staging folder, which the next run in DIR removes
/// (the staging folders of processes no longer running). commit() also removes the files that
/// the previous run in DIR wrote (listed in DIR/.asmc-outputs) and this one did not, so a
/// reused DIR holds no stale result.
#include <filesystem>
#include <string>
#include <vector>

namespace asmc::app {

class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Staging path of `name` (subfolders allowed); the file appears in DIR at commit().
  std::filesystem::path file(const std::string& name);
  /// Moves every staged file into DIR (replacing older ones) and removes the staging folder.
  void commit();
  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> names_;
  bool committed_ = false, created_ = false;
  std::size_t figures_before_ = 0;
};

/// Runs gnuplot on `script` (pngcairo terminals set by the script) in `workdir`: no shell,
/// an argument vector and a script file. A failure (gnuplot missing or refusing) is a
/// warning on stderr, never an error: the results stay, and the next commit() of an
/// OutputDir names the failure in summary.json (else report.json, else warnings.json) under
/// "figure_warnings".
void run_gnuplot(const std::string& script, const std::filesystem::path& workdir);

}  // namespace asmc::app
