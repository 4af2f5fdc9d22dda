// SPDX-License-Identifier: GPL-3.0-or-later
// The SMC closed loop as a formula system (smc_closed_loop.hpp) and the Filippov/Utkin
// comparison helpers (comparison.hpp), against values worked out by hand.
#include "asmc/filippov/smc_closed_loop.hpp"
#include "asmc/filippov/comparison.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc::filippov;

namespace {

/// n = 1: c = 2, q* = 0.5, k = 1.5, xi = 0.5, drift f = -q1.
SmcClosedLoopConfig loop(bool cancel_known) {
  SmcClosedLoopConfig c;
  c.drift = {"-q1"};
  c.c = Vec::Constant(1, 2.0);
  c.x1_target = Vec::Constant(1, 0.5);
  c.xi = Vec::Constant(1, 0.5);
  c.k = 1.5;
  c.cancel_known = cancel_known;
  return c;
}

Vec at(double q, double v) {
  return (Vec(2) << q, v).finished();
}

}  // namespace

TEST_CASE("(2.4) the SMC closed loop: v' = -c v - k sign(sigma) + xi, sliding for k > |xi|",
          "[eq2.4][filippov]") {
  const FormulaSystemSpec spec = smc_closed_loop(loop(true));
  CHECK(spec.states == std::vector<std::string>{"q1", "v1"});
  REQUIRE(spec.inputs.size() == 1);
  CHECK(spec.inputs[0].minus.text == "1.5");  // w = k below the surface
  CHECK(spec.inputs[0].plus.text == "-1.5");
  const auto sys = make_formula_system(spec);
  REQUIRE(sys->surface_count() == 1);
  Vec h, dx;
  sys->surfaces(0, at(1.0, 0.3), h);
  CHECK(h(0) == Approx(0.3 + 2 * (1.0 - 0.5)));
  sys->field(0, at(1.0, 0.3), 1u, dx);  // sigma > 0: w = -k
  CHECK(dx(0) == Approx(0.3));
  CHECK(dx(1) == Approx(-2 * 0.3 - 1.5 + 0.5));
  sys->field(0, at(1.0, 0.3), 0u, dx);  // sigma < 0: w = k
  CHECK(dx(1) == Approx(-2 * 0.3 + 1.5 + 0.5));
  // sigma' = grad h . f = -k + xi < 0 above, k + xi > 0 below: both push onto sigma = 0
  Mat G;
  sys->surface_gradients(0, at(1.0, 0.3), G);
  sys->field(0, at(1.0, 0.3), 1u, dx);
  CHECK(G.row(0).dot(dx) == Approx(-1.5 + 0.5));
  sys->field(0, at(1.0, 0.3), 0u, dx);
  CHECK(G.row(0).dot(dx) == Approx(1.5 + 0.5));
}

TEST_CASE("the SMC closed loop keeps the plant's drift when the known part is not cancelled",
          "[eq2.4][filippov]") {
  const auto sys = make_formula_system(smc_closed_loop(loop(false)));
  Vec dx;
  sys->field(0, at(1.0, 0.3), 1u, dx);
  CHECK(dx(1) == Approx(-1.0 - 1.5 + 0.5));  // f + w + xi
  CHECK(linear_drift(Mat::Constant(1, 1, 2.0), Mat::Constant(1, 1, 3.0)) ==
        std::vector<std::string>{"0 - (2.0)*q1 - (3.0)*v1"});
}

TEST_CASE("Filippov against Utkin: the common grid, the largest difference, the relay's tail",
          "[filippov]") {
  EventDrivenResult F, U;
  F.t = {0.0, 0.1, 0.2, 0.3};
  U.t = {0.0, 0.1, 0.25};
  F.x = {at(0, 0), at(1, 0), at(5, 0), at(9, 9)};
  U.x = {at(0, 0), at(1, 2), at(0, 0)};
  CHECK(common_samples(F, U) == 2);  // the grids part at the third sample
  const RunDifference d = max_difference(F, U, -1.0);
  CHECK(d.max_norm == 2.0);  // |(1, 0) - (1, 2)|, not the later samples off the common grid
  CHECK(d.at == 0.1);
  CHECK(max_difference(F, F, -1.0).at == -1.0);  // equal runs: t0
  DiscreteRelayResult r;
  r.t = {0, 1, 2, 3, 4};
  r.surface = {9, -8, 1, -3, 2};
  CHECK(max_abs_surface_second_half(r) == 3.0);  // steps k = 3, 4 (2k >= 5)
  F.events.resize(3);
  F.events[0].filippov_set = FilippovSet{false, 0, {}, {}, {}};
  F.events[2].filippov_set = FilippovSet{false, 1, {}, {}, {}};
  const IntersectionEntries n = intersection_entries(F);
  CHECK(n.entries == 2);
  CHECK(n.not_a_point == 1);
}
