// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/output_dir.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "asmc/common/errors.hpp"

namespace fs = std::filesystem;

namespace asmc::app {

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError("--out " + dir_.string(), "cannot create directory: " + ec.message());
  staging_ = dir_ / (".asmc-partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw InputError("--out " + dir_.string(), "cannot write: " + ec.message());
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

fs::path OutputDir::file(const std::string& name) {
  names_.push_back(name);
  const fs::path p = staging_ / name;
  fs::create_directories(p.parent_path());
  return p;
}

void OutputDir::commit() {
  for (const auto& name : names_) {
    const fs::path from = staging_ / name, to = dir_ / name;
    if (!fs::exists(from)) continue;
    fs::create_directories(to.parent_path());
    fs::rename(from, to);  // atomic per file on one filesystem
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
  committed_ = true;
}

void run_gnuplot(const std::string& script, const fs::path& workdir) {
  const fs::path script_file = workdir / ".plot.gp";
  {
    std::ofstream out(script_file);
    out << script;
  }
  const std::string cmd = "cd '" + workdir.string() + "' && gnuplot .plot.gp 2> .plot.err";
  const int rc = std::system(cmd.c_str());
  std::string err;
  {
    std::ifstream in(workdir / ".plot.err");
    err.assign(std::istreambuf_iterator<char>(in), {});
  }
  fs::remove(script_file);
  fs::remove(workdir / ".plot.err");
  if (rc != 0) throw NumericalFailure("gnuplot failed: " + err);
}

}  // namespace asmc::app
