// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/run_units.hpp"

#include "asmc/common/errors.hpp"
#include "asmc/exec/executor.hpp"

namespace asmc::analysis {

bool run_units(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work, int threads,
               std::vector<nlohmann::json>& results, const std::function<void(std::size_t)>& done,
               const std::string& where, const std::string& unit) {
  return exec::run_distributed(
      n,
      [&](std::size_t i) {
        try {
          return work(i);
        } catch (const InputError& e) {
          throw InputError(where, unit + " " + std::to_string(i) + ": " + e.what());
        }
      },
      threads, results, done);
}

}  // namespace asmc::analysis
