// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/progress.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "asmc/app/command.hpp"

namespace asmc::app {

Progress::Progress(std::string what, std::size_t total, bool enabled)
    : what_(std::move(what)),
      total_(total),
      enabled_(enabled && show_progress()),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (printed_) std::cerr << "\n" << std::flush;
}

std::string Progress::line(const std::string& what, std::size_t done, std::size_t total,
                           double seconds) {
  char buf[160];
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
  std::string s = what + ": " + std::to_string(done);
  if (total > 0) {
    std::snprintf(buf, sizeof buf, "/%zu (%.0f%%)", total,
                  100.0 * static_cast<double>(done) / static_cast<double>(total));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, ", %.3g/s", rate);
  s += buf;
  if (total > 0 && rate > 0 && done < total) {
    std::snprintf(buf, sizeof buf, ", ETA %.0f s", static_cast<double>(total - done) / rate);
    s += buf;
  }
  return s;
}

void Progress::update(std::size_t done) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (printed_ && now - last_ < std::chrono::milliseconds(200) && done != total_) return;
  last_ = now;
  printed_ = true;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::cerr << "\r" << line(what_, done, total_, s) << "\033[K" << std::flush;
}

void Progress::update(std::size_t done, const std::string& now) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  last_ = std::chrono::steady_clock::now();
  printed_ = true;
  const double s = std::chrono::duration<double>(last_ - start_).count();
  std::cerr << "\r" << line(what_, done, total_, s) << ", now " << now << "\033[K" << std::flush;
}

std::function<void(std::size_t)> Progress::callback() {
  if (!enabled_) return {};
  return [this](std::size_t done) { update(done); };
}

}  // namespace asmc::app
