// SPDX-License-Identifier: GPL-3.0-or-later
// The case draws, grids and Latin hypercubes of asmc check and asmc sweep
// (analysis/include/asmc/analysis/sampling.hpp).
#include "asmc/analysis/sampling.hpp"

#include <algorithm>

#include "asmc_test/rc.hpp"

using namespace asmc::analysis;

namespace {

ParameterSpec scalar(double low, double high, const std::string& distribution = "uniform") {
  ParameterSpec p;
  p.key = "x";
  p.distribution = distribution;
  p.low = Eigen::VectorXd::Constant(1, low);
  p.high = Eigen::VectorXd::Constant(1, high);
  return p;
}

}  // namespace

TEST_CASE("sampling: a case depends on (seed, index) alone and stays in its range", "[analysis]") {
  rc::prop("uniform and log-uniform draws inside [low, high], the same twice", [] {
    const double low = *asmc_test::in_range(0.01, 1.0);
    const double high = low + *asmc_test::in_range(0.0, 10.0);
    const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
    const auto index = *rc::gen::inRange<std::size_t>(0, 100000);
    const std::vector<ParameterSpec> specs{scalar(low, high), scalar(low, high, "log_uniform")};
    const CaseValues v = sample_case(specs, seed, index);
    RC_ASSERT(v == sample_case(specs, seed, index));
    for (const auto& x : v) {
      RC_ASSERT(x.get<double>() >= low);
      RC_ASSERT(x.get<double>() <= high);
    }
    const double u = unit_draw(seed, index, 0, 0);
    RC_ASSERT(u >= 0.0);
    RC_ASSERT(u < 1.0);
  });
}

TEST_CASE("sampling: a Latin hypercube puts one point in each of the n strata of every range",
          "[analysis]") {
  rc::prop("n points over two parameters", [] {
    const auto n = *rc::gen::inRange<std::size_t>(1, 60);
    const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
    const std::vector<ParameterSpec> specs{scalar(0.0, 1.0), scalar(-2.0, 2.0)};
    const auto points = latin_hypercube(specs, n, seed);
    RC_ASSERT(points.size() == n);
    for (std::size_t a = 0; a < specs.size(); ++a) {
      std::vector<int> hits(n, 0);
      for (const auto& p : points) {
        const double u =
            (p[a].get<double>() - specs[a].low(0)) / (specs[a].high(0) - specs[a].low(0));
        const auto k = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
        ++hits[k];
      }
      RC_ASSERT(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
    }
  });
}

TEST_CASE("sampling: a grid is the product of its axes, the first axis slowest", "[analysis]") {
  ParameterSpec a = scalar(1.0, 100.0, "log_uniform");
  a.steps = 3;
  ParameterSpec b = scalar(0.0, 1.0);
  b.steps = 2;
  const auto axis_a = grid_axis(a);
  REQUIRE(axis_a.size() == 3);
  CHECK(axis_a[1].get<double>() == 10.0);  // the log scale's midpoint
  const auto points = grid_points({axis_a, grid_axis(b)});
  REQUIRE(points.size() == 6);
  CHECK(points[0] == CaseValues{1.0, 0.0});
  CHECK(points[1] == CaseValues{1.0, 1.0});
  CHECK(points[5] == CaseValues{100.0, 1.0});
  CHECK(number_text(0.1 + 0.2) == "0.3");
}
