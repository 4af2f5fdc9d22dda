// SPDX-License-Identifier: GPL-3.0-or-later
// Greedy shrinking of a failing case (analysis/include/asmc/analysis/shrink.hpp) against a
// property whose failing set is known: x > 1/2 on the parameter's range [0, 1].
#include "asmc/analysis/shrink.hpp"

#include <atomic>

#include "asmc_test/rc.hpp"

using namespace asmc::analysis;
using nlohmann::json;

namespace {

/// Fails where x > 1/2 (the scenario's own value, null, is 0.3: it holds).
json threshold(const CaseValues& v, double) {
  const double x = v[0].is_null() ? 0.3 : v[0].get<double>();
  return {{"properties", json::array({{{"holds", x <= 0.5}, {"witness", nullptr}}})}};
}

std::vector<ParameterSpec> unit_range() {
  ParameterSpec p;
  p.key = "x";
  p.distribution = "uniform";
  p.low = Eigen::VectorXd::Zero(1);
  p.high = Eigen::VectorXd::Ones(1);
  return {p};
}

}  // namespace

TEST_CASE("shrink: rounding candidates are 0 and v to 1, 2, 3 significant digits in range",
          "[analysis]") {
  CHECK(rounding_candidates(0.7834, 0.0, 1.0) == std::vector<double>{0.0, 0.8, 0.78, 0.783});
  CHECK(rounding_candidates(0.7834, 0.5, 0.79) == std::vector<double>{0.78, 0.783});
  CHECK(rounding_candidates(0.8, 0.0, 1.0) == std::vector<double>{0.0});
}

TEST_CASE("shrink: a failing case shrinks to the simplest failing value and horizon",
          "[analysis]") {
  const CaseValues start{0.7834};
  for (int threads : {1, 3}) {
    ShrinkSettings s;
    s.t_end = 1.0;
    s.h = 0.01;
    s.threads = threads;
    const Shrunk r = shrink(unit_range(), start, threshold(start, 1.0), 0, s, threshold);
    CHECK(r.values == CaseValues{0.8});  // 0 and the scenario's value hold
    CHECK(r.t_end == 0.125);             // 1 -> 1/4 -> 1/8; horizons below 10 h = 0.1 are not tried
    CHECK(r.evaluations <= s.budget);
    CHECK(!r.result["properties"][0]["holds"].get<bool>());
    CHECK(!r.interrupted);
  }
}

TEST_CASE("shrink: the budget bounds the evaluations", "[analysis]") {
  rc::prop("budget 0 to 10", [] {
    ShrinkSettings s;
    s.t_end = 1.0;
    s.h = 0.01;
    s.budget = *rc::gen::inRange(0, 11);
    std::atomic<int> calls{0};
    const CaseEvaluator counting = [&](const CaseValues& v, double t) {
      ++calls;
      return threshold(v, t);
    };
    const CaseValues start{0.7834};
    const Shrunk r = shrink(unit_range(), start, threshold(start, 1.0), 0, s, counting);
    RC_ASSERT(calls.load() == r.evaluations);
    RC_ASSERT(r.evaluations <= s.budget);
  });
}
