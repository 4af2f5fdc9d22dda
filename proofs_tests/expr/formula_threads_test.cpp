// SPDX-License-Identifier: GPL-3.0-or-later
// Formulas are parsed, differentiated, compiled and dropped on several threads at once (check
// and sweep load each case's scenario on a worker): GiNaC's shared, non-atomically counted
// nodes are touched under one lock (expr/src/formula.cpp), so the results equal a
// single-threaded run's and nothing is corrupted. Without the lock this crashed `asmc check`
// on a formula plant about one run in ten.
#include <catch2/catch.hpp>
#include <cmath>
#include <thread>
#include <vector>

#include "asmc/expr/formula.hpp"

using asmc::expr::Expression;

namespace {
// d/dq of the pendulum's drift at one point, from text each time.
double parse_diff_eval(int i) {
  const Expression e =
      Expression::parse("-(grav/l)*sin(q1) - b*v1/(m*l^2) + " + std::to_string(i % 7) + "*q1^2",
                        {"q1", "v1", "grav", "l", "b", "m"}, "test");
  const std::vector<double> x{0.3, -0.2, 9.81, 0.5, 0.1, 1.0};
  return e.diff("q1").compile().eval<double>(x);
}
}  // namespace

TEST_CASE("expr: formulas parse, differentiate and compile on several threads at once",
          "[expr][threads]") {
  constexpr int kThreads = 4, kRounds = 400;
  std::vector<std::vector<double>> got(kThreads);
  std::vector<std::thread> workers;
  for (int t = 0; t < kThreads; ++t)
    workers.emplace_back([t, &got] {
      for (int i = 0; i < kRounds; ++i) got[t].push_back(parse_diff_eval(t + i));
    });
  for (auto& w : workers) w.join();
  for (int t = 0; t < kThreads; ++t) {
    REQUIRE(got[t].size() == static_cast<std::size_t>(kRounds));
    for (int i = 0; i < kRounds; ++i) {
      // d/dq1 = -(grav/l) cos(q1) + 2 a q1, a = (t + i) mod 7
      const double a = (t + i) % 7;
      CHECK(got[t][i] == Approx(-19.62 * std::cos(0.3) + 2 * a * 0.3).epsilon(1e-12));
    }
  }
}
