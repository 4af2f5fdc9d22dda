// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Atomic outputs (SPEC 7): files are written under DIR/.asmc-partial-<pid>/ and renamed
/// into DIR by commit(). Without commit (an error), the staging folder is removed, so a
/// failed run leaves no partial output; a killed run leaves only the hidden staging folder.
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
  bool committed_ = false;
};

/// Runs gnuplot on `script` (pngcairo terminals set by the script) in `workdir`.
/// Throws NumericalFailure with gnuplot's message if it fails.
void run_gnuplot(const std::string& script, const std::filesystem::path& workdir);

}  // namespace asmc::app
