// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Shared test helpers: RapidCheck generators of bounded doubles and Eigen vectors.
#include <rapidcheck.h>
#include <rapidcheck/catch.h>
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <sstream>
#include <string>

namespace asmc_test {

/// A double uniform in [lo, hi], drawn from a 2^32-step integer grid (shrinks towards lo).
inline rc::Gen<double> in_range(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange<std::uint32_t>(0, 0xFFFFFFFFu), [lo, hi](std::uint32_t k) {
    return lo + (hi - lo) * (static_cast<double>(k) / 4294967295.0);
  });
}

/// An n-vector with components uniform in [lo, hi].
inline rc::Gen<Eigen::VectorXd> vector_in(int n, double lo, double hi) {
  return rc::gen::map(
      rc::gen::container<std::vector<double>>(n, in_range(lo, hi)),
      [](const std::vector<double>& v) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()));
      });
}

/// rc::prop with an explicit number of cases (simulation-heavy properties keep the executable
/// well under a minute). Seeded from RapidCheck's configuration, so runs are reproducible;
/// not shrunk.
template <class Testable>
void prop_cases(const std::string& description, int cases, Testable&& testable) {
  SECTION(description) {
    rc::detail::TestParams params = rc::detail::configuration().testParams;
    params.maxSuccess = cases;
    // a failing simulation case is reported as found (seed in the message): shrinking would
    // rerun hundreds of simulations, long enough to turn a clear failure into a ctest timeout
    params.disableShrinking = true;
    const auto result = rc::detail::checkTestable(std::forward<Testable>(testable),
                                                  rc::detail::TestMetadata{}, params);
    std::ostringstream ss;
    rc::detail::printResultMessage(result, ss);
    INFO(ss.str());
    CHECK(result.template is<rc::detail::SuccessResult>());
  }
}

}  // namespace asmc_test
