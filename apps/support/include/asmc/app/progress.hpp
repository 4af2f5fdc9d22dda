// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// One progress line on stderr for every long job (docs/trust.md): shown only when stderr is a
/// terminal (and on MPI rank 0), at most five times a second, as
///   asmc check: 120/1000 (12%), 35.2/s, ETA 25 s
/// Thread-safe; the destructor ends the line.
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace asmc::app {

class Progress {
 public:
  /// `what` names the job; `total` units of work (0: unknown, no percentage or ETA).
  /// `enabled` false (e.g. a rank other than 0) shows nothing.
  Progress(std::string what, std::size_t total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` units finished so far (from any thread).
  void update(std::size_t done);
  /// The same, naming the unit now running (a stage: "asmc simulate: post-processing:
  /// 1/4 (25%), 3.1/s, ETA 1 s, now figure"); shown at once, not rate-limited.
  void update(std::size_t done, const std::string& now);
  /// update as a callback (run_parallel's and run_distributed's `done`); empty when disabled.
  std::function<void(std::size_t)> callback();
  bool shown() const { return enabled_; }

  /// The line for `done` of `total` after `seconds` (tests).
  static std::string line(const std::string& what, std::size_t done, std::size_t total,
                          double seconds);

 private:
  std::string what_;
  std::size_t total_;
  bool enabled_, printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace asmc::app
