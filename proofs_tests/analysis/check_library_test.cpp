// SPDX-License-Identifier: GPL-3.0-or-later
// What `asmc check` and the claims of `asmc reproduce` compute, called as a library
// (analysis/properties.hpp, check_suite.hpp, measures.hpp) on hand-built runs whose answers
// follow from the recorded formulas: no scenario file, no simulator.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "asmc/analysis/check_suite.hpp"
#include "asmc/analysis/measures.hpp"
#include "asmc/common/errors.hpp"

using namespace asmc::analysis;
using nlohmann::json;

namespace {

/// A 1-dof run on t = 0, 0.01, ..., t_end: q = 1 - exp(-t) towards q* = 1, u1 = `early`
/// for t < 1 and `late` after, sigma1 = exp(-t), k1 = 1 + t.
Run hand_run(double early, double late, double t_end = 5) {
  Run r;
  r.setup.dof = 1;
  r.setup.coordinates = {"q"};
  r.setup.x0 = Eigen::Vector2d(0, 1);
  r.setup.x1_target = Eigen::VectorXd::Ones(1);
  r.setup.h = 0.01;
  r.result.recording = asmc::Recording({"t", "q", "dq", "u1", "sigma1", "k1"});
  const int rows = static_cast<int>(std::lround(t_end / 0.01));
  for (int i = 0; i <= rows; ++i) {
    const double t = 0.01 * i;
    Eigen::VectorXd v(6);
    v << t, 1 - std::exp(-t), std::exp(-t), i < 100 ? early : late, std::exp(-t), 1 + t;
    r.result.recording.append(v);
  }
  r.result.t_final = 0.01 * rows;
  r.result.x_final = r.result.recording.last_row().segment(1, 2);
  return r;
}

Property property(const std::string& type, double max) {
  Property p;
  p.name = p.type = type;
  p.where = "suite.toml: property[0]";
  p.max = max;
  return p;
}

}  // namespace

TEST_CASE("check library: trajectory properties on a hand-built run", "[analysis]") {
  const Run run = hand_run(3, 1);

  Property u = property("max_abs_u", 2);  // |u| = 3 on [0, 1): fails at t = 0 by 1
  Verdict v = evaluate(u, run, std::nan(""));
  CHECK_FALSE(v.holds);
  CHECK(v.value == 3);
  CHECK(v.margin == -1);
  CHECK(v.witness == 0);
  u.t_from = 1;  // from t = 1 on, |u| = 1: holds by 1
  v = evaluate(u, run, std::nan(""));
  CHECK(v.holds);
  CHECK(v.value == 1);
  CHECK(v.margin == 1);
  CHECK(std::isnan(v.witness));

  Property zone = property("sigma_zone", 0.1);
  zone.by = 2;  // max |sigma| for t >= 2 is exp(-2) = 0.135 > 0.1, first at t = 2
  v = evaluate(zone, run, std::nan(""));
  CHECK_FALSE(v.holds);
  CHECK(v.value == Approx(std::exp(-2)));
  CHECK(v.witness == Approx(2));
  zone.by = 3;  // exp(-3) = 0.0498
  v = evaluate(zone, run, std::nan(""));
  CHECK(v.holds);
  CHECK(v.margin == Approx(0.1 - std::exp(-3)));

  // ||sigma|| <= 1e-2 ||sigma(0)|| first at the grid point after ln(100) = 4.605
  v = evaluate(property("reaching_time", 5), run, std::nan(""));
  CHECK(v.holds);
  CHECK(v.value == Approx(4.61));
  CHECK_FALSE(evaluate(property("reaching_time", 4.6), run, std::nan("")).holds);

  Property gain = property("gain_range", std::nan(""));
  gain.column = "k";
  gain.lower = 0;
  gain.upper = 5;  // k = 1 + t reaches 6: one above the range
  v = evaluate(gain, run, std::nan(""));
  CHECK_FALSE(v.holds);
  CHECK(v.margin == Approx(-1));
  CHECK(v.witness == Approx(4.01));

  v = evaluate(property("final_error", 0.01), run, std::nan(""));  // |q(5) - 1| = exp(-5)
  CHECK(v.holds);
  CHECK(v.value == Approx(std::exp(-5)));

  CHECK_THROWS_AS(validate(property("observer_error", 1), run.result.recording, 1, 1),
                  asmc::InputError);  // no x1_hat column
  Property bound = property("reaching_time", std::nan(""));
  bound.bound_2_5 = true;
  CHECK_THROWS_AS(validate(bound, run.result.recording, 1, std::nan("")), asmc::InputError);
}

TEST_CASE("check library: a diverged run fails every property of its case", "[analysis]") {
  Run run = hand_run(0, 0);
  run.result.diverged = true;
  run.result.message = "non-finite state";
  const json j = evaluate_case({property("max_abs_u", 2), property("final_error", 1)}, {json(1.5)},
                               run, std::nan(""));
  CHECK(j["status"] == "diverged");
  CHECK(first_failure(j) == 0);
  for (const auto& p : j["properties"]) CHECK_FALSE(p["holds"].get<bool>());
}

TEST_CASE("check library: the suite driver counts failures, finds the worst margin and shrinks",
          "[analysis]") {
  // A case draws the late amplitude a in [0, 4] (null: 1); max_abs_u <= 2 fails iff a > 2.
  CheckPlan plan;
  ParameterSpec a;
  a.key = "amplitude";
  a.distribution = "uniform";
  a.low = Eigen::VectorXd::Zero(1);
  a.high = Eigen::VectorXd::Constant(1, 4);
  plan.parameters = {a};
  Property u = property("max_abs_u", 2);
  u.t_from = 1;
  plan.properties = {u};
  plan.cases = 24;
  plan.seed = 7;
  plan.t_end = 5;
  plan.h = 0.01;
  const CaseEvaluator evaluate = [&plan](const CaseValues& v, double t_end) {
    const double amp = v[0].is_null() ? 1.0 : v[0].get<double>();
    return evaluate_case(plan.properties, v, hand_run(0, amp, t_end > 0 ? t_end : 5), std::nan(""));
  };
  std::vector<json> results(plan.cases);
  bool complete = run_cases(plan, evaluate, 2, results, {}, "suite.toml: parameter");
  REQUIRE(complete);

  std::size_t failures = 0;
  int first = -1;
  double largest = 0;
  for (std::size_t i = 0; i < plan.cases; ++i) {
    const double x = sample_case(plan.parameters, plan.seed, i)[0].get<double>();
    largest = std::max(largest, x);
    if (x > 2) {
      ++failures;
      if (first < 0) first = static_cast<int>(i);
    }
  }
  REQUIRE(failures > 0);  // seed 7 draws amplitudes on both sides of 2
  REQUIRE(failures < plan.cases);
  const PropertySummary sum = summarize_property(0, results);
  CHECK(sum.failures == failures);
  CHECK(sum.worst_margin == Approx(2 - largest));
  CHECK(property_verdict(sum.failures, "") == "falsified");
  CHECK(property_verdict(0, "certified") == "certified");

  const Failure f = shrink_first_failure(plan, results, 2, evaluate, complete);
  REQUIRE(f.found());
  CHECK(f.case_index == first);
  const double original = results[static_cast<std::size_t>(first)]["values"][0].get<double>();
  const double shrunk = f.shrunk.values[0].get<double>();
  CHECK(shrunk > 2);  // still a counterexample ...
  CHECK(shrunk <= original);
  CHECK(first_failure(f.shrunk.result) == 0);
  CHECK(f.shrunk.t_end <= plan.t_end);  // ... and no longer a horizon than needed
}

TEST_CASE("check library: claim measures on hand-built runs", "[analysis]") {
  const Run a = hand_run(3, 1), b = hand_run(6, 2);
  CHECK(peak_abs_u(a, 0, 1e300) == 3);
  CHECK(peak_abs_u(a, 1, 1e300) == 1);
  CHECK(peak_abs_u(a, 0, 0.5) == 3);
  CHECK(final_tracking_error(a) == Approx(std::exp(-5)));
  const NamedRuns runs{{"a", &a}, {"b", &b}};

  const KeyValues late({{"run", std::string("a")}, {"t_from", 1.0}});
  CHECK(evaluate_measure("max_abs_u", late, runs).value == 1);
  const KeyValues ratio({{"run", std::string("a")}, {"other", std::string("b")}});
  CHECK(evaluate_measure("ratio_max_abs_u", ratio, runs).value == 2);  // 6 / 3

  const KeyValues missing({{"run", std::string("c")}});
  CHECK_THROWS_WITH(evaluate_measure("max_abs_u", missing, runs),
                    "claim.run: no run named 'c' in this study");
  CHECK_THROWS_WITH(evaluate_measure("max_abs_u", KeyValues({{"run", 1.0}}), runs),
                    "claim.run: expected a string, got a number");
  CHECK_THROWS_AS(evaluate_measure("no_such_measure", late, runs), asmc::InputError);

  // ||q(5) - 1|| = exp(-5) = 0.0067 <= min(0.05, 0.1 ||q(0) - 1||) = 0.05: a tracks
  CHECK(default_track_tolerance(a) == Approx(0.05));
  CHECK(check_claim_precondition(late, runs).ok);
  const KeyValues strict({{"run", std::string("a")}, {"track_tolerance", 1e-3}});
  const RunCheck ck = check_claim_precondition(strict, runs);
  CHECK_FALSE(ck.ok);
  CHECK(ck.reason.rfind("a does not track its target", 0) == 0);
}

TEST_CASE("check library: a scenario's default suite varies x(0) and checks (2.5) and the zone",
          "[analysis][eq2.5]") {
  const auto box = initial_state_box(Eigen::Vector4d(1, 2, 3, 4), 0.5, "s.toml: check.radius");
  REQUIRE(box.size() == 2);
  CHECK(box[0].key == "initial.x1");
  CHECK(box[0].low == Eigen::Vector2d(0.5, 1.5));
  CHECK(box[1].key == "initial.x2");
  CHECK(box[1].high == Eigen::Vector2d(3.5, 4.5));
  CHECK(box[1].vector);

  const auto with_bound = default_smc_properties(true, 0.05, 8, "r", "z");
  REQUIRE(with_bound.size() == 2);
  CHECK(with_bound[0].type == "reaching_time");
  CHECK(with_bound[0].bound_2_5);
  const auto zone_only = default_smc_properties(false, 0.05, 8, "r", "z");
  REQUIRE(zone_only.size() == 1);
  CHECK(zone_only[0].type == "sigma_zone");
  CHECK(zone_only[0].by == 6);  // 3/4 of the horizon
  CHECK(zone_only[0].max == 0.05);
}
