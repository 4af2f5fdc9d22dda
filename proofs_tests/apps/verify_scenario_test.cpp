// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify` on a formula plant (scenarios/verify/pendulum_formula_sliding.toml) and on a
// simulate scenario as it is (docs/verification.md, "A simulate scenario, as it is").
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
using asmc_test::source;
namespace fs = std::filesystem;

namespace {
nlohmann::json report(const fs::path& out) {
  return nlohmann::json::parse(asmc_test::read_file(out / "report.json"));
}
const std::string kPendulumProblem = source("scenarios/verify/pendulum_formula_sliding.toml");
const std::string kPendulumScenario = source("scenarios/examples/pendulum_formula.toml");
}  // namespace

// The pure law slides on the box exactly where k > max |c x2 + f| + L; by hand that maximum
// is (c - b/(m l^2)) 2 + (grav/l) sin(1) + L = 1.6 * 2 + 19.62 sin(1) + 1 = 20.7097.
TEST_CASE("asmc verify: (2.4) on a formula pendulum, certified above the hand-derived 20.71",
          "[eq2.4][eq2.6][apps][cli][formula_plant]") {
  const auto dir = scratch_dir("verify-formula");
  for (const double k : {22.0, 20.8}) {
    const auto out = dir / ("k" + std::to_string(k));
    const auto r = run_asmc("verify " + kPendulumProblem + " --out " + out.string() +
                            " --set law.k=" + std::to_string(k));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto j = report(out);
    CHECK(j["verdict"] == "certified");
    CHECK(j["variables"][0]["name"] == "q1");
  }
}

TEST_CASE("asmc verify: (2.4) on a formula pendulum, refuted below 20.71, and the replay runs",
          "[eq2.4][eq2.6][apps][cli][formula_plant]") {
  const auto dir = scratch_dir("verify-formula-refuted");
  const auto out = dir / "out";
  auto r = run_asmc("verify " + kPendulumProblem + " --out " + out.string() + " --set law.k=20.6");
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = report(out);
  CHECK(j["verdict"] == "refuted");
  CHECK(j["counterexample"]["rechecked_in_double"] == true);
  // the counterexample lies where |c x2 + f| + |xi| > k: near |q| = 1, |x2| = 2, |xi| = 1
  const auto& p = j["counterexample"]["point"];
  const double q = p["q1"], v = p["dq1"], xi = p["xi_1"];
  const double h = std::abs(1.6 * v - 19.62 * std::sin(q)) + std::abs(xi);
  CHECK(h > 20.6);
  const std::string replay = asmc_test::read_file(out / "replay.toml");
  CHECK(replay.find("type = \"formula\"") != std::string::npos);
  CHECK(replay.find("\"-(grav/l)*sin(q1) - b*v1/(m*l^2)\"") != std::string::npos);
  r = run_asmc("simulate " + (out / "replay.toml").string() + " --out " +
               (dir / "replay").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("asmc verify: a simulate scenario as it is, on a default box around its initial state",
          "[eq2.4][apps][cli][formula_plant]") {
  const auto out = scratch_dir("verify-scenario") / "out";
  const auto r = run_asmc("verify " + kPendulumScenario + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = report(out);
  CHECK(j["verdict"] == "certified");
  CHECK(j["property"] == "sliding_existence");
  CHECK(j["scenario"]["controller"] == "smc");
  CHECK(j["scenario"]["plant"] == "formula");
  // x1(0) = 1.2, x2(0) = 0, radius 0.1
  CHECK(j["variables"][0]["lo"].get<double>() == Approx(1.1));
  CHECK(j["variables"][0]["hi"].get<double>() == Approx(1.3));
  CHECK(j["variables"][1]["lo"].get<double>() == Approx(-0.1));
}

// The box's disturbances are the scenario's bound, not the law's L: a law designed for
// L = 0.5 against a constant xi = 2 has k = L + rho = 1.5 < 2, and sigma' = xi - k Sign(sigma)
// keeps its sign on one side of the surface.
TEST_CASE("asmc verify: a scenario whose law underestimates its disturbance is refuted",
          "[eq2.4][apps][cli][formula_plant]") {
  const auto out = scratch_dir("verify-scenario-L") / "out";
  const auto r = run_asmc("verify " + kPendulumScenario + " --out " + out.string() +
                          " --set controller.L=0.5 --set controller.rho=1.0"
                          " --set disturbance.type=constant --set 'disturbance.value=[2.0]'");
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = report(out);
  CHECK(j["verdict"] == "refuted");
  CHECK(j["scenario"]["disturbance_bound"].get<double>() == Approx(2.0));
}

TEST_CASE("asmc verify: a scenario's [verify] table chooses; simulate ignores it",
          "[eq2.5][apps][cli][formula_plant]") {
  const auto dir = scratch_dir("verify-scenario-table");
  const auto scenario = dir / "pendulum.toml";
  {
    std::ofstream f(scenario);
    f << asmc_test::read_file(kPendulumScenario)
      << "\n[verify]\nproperty = \"reaching_time\"\nradius = 0.05\nrate = 1.9\n";
  }
  auto r = run_asmc("verify " + scenario.string() + " --out " + (dir / "v").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = report(dir / "v");
  CHECK(j["property"] == "reaching_time");
  CHECK(j["variables"][0]["hi"].get<double>() == Approx(1.25));
  // (2.5) with the claimed rate: ||sigma(0)|| / rate = |x2(0) + c (x1(0) - x1*)| / 1.9 =
  // 3 * 0.7 / 1.9 s (the law's own rho = 2 is attained everywhere without disturbance:
  // V' = -2 |sigma| exactly, which no interval enclosure certifies strictly)
  CHECK(j["reaching_time"]["bound_upper"].get<double>() == Approx(2.1 / 1.9).epsilon(1e-6));
  CHECK(j["reaching_time"]["t_max"].get<double>() == Approx(3.0));
  r = run_asmc("simulate " + scenario.string() + " --out " + (dir / "s").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("asmc verify: a scenario's bad [verify] keys and unverifiable laws exit 2 by key",
          "[apps][cli][formula_plant]") {
  const auto dir = scratch_dir("verify-scenario-bad");
  struct Case {
    std::string set, key;
  };
  for (const Case& c :
       {Case{"verify.bogus=1", "verify.bogus"}, Case{"verify.radius=-1", "verify.radius"},
        Case{"verify.property=formula", "verify.property"},
        Case{"controller.gain=state_norm", "controller.gain"},
        Case{"controller.type=smc_boundary_layer", "controller.type"}}) {
    const auto out = dir / "out";
    const auto r =
        run_asmc("verify " + kPendulumScenario + " --out " + out.string() + " --set " + c.set);
    INFO(c.set << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.key) != std::string::npos);
    CHECK(!fs::exists(out));
  }
}

// (2.3)-(2.4) written literally: sigma sigma' + rho |sigma| <= 0 with sigma' = -k Sign + xi
// holds exactly where k >= rho + |xi|; the normal form |sigma| (rho - k + sign(sigma) xi)
// certifies it at k = 2 (rho = 0.5, |xi| <= 1) and refutes k = 1.4 with a point.
TEST_CASE("asmc verify: the literal sliding claim is decided through the sign/abs normal form",
          "[eq2.3][eq2.4][apps][cli]") {
  const std::string problem = source("scenarios/verify/literal_sliding_claim.toml");
  const auto dir = scratch_dir("verify-literal");
  auto r = run_asmc("verify " + problem + " --out " + (dir / "k2").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(report(dir / "k2")["verdict"] == "certified");
  r = run_asmc("verify " + problem + " --out " + (dir / "k14").string() +
               " --set 'formula.box=[[-1.0, 1.0], [-1.0, 1.0], [1.4, 1.4]]'");
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = report(dir / "k14");
  CHECK(j["verdict"] == "refuted");
  const double s = j["counterexample"]["point"]["sigma"], xi = j["counterexample"]["point"]["xi"];
  CHECK(s * (-1.4 * (s > 0 ? 1 : -1) + xi) + 0.5 * std::abs(s) > 0);
}

// x^2 - x over x in [0, 1]: natural [0,1] - [0,1] = [-1, 1]; mean value at c = 1/2 with
// f'([0, 1]) = 2 [0, 1] - 1 = [-1, 1]: -1/4 + [-1, 1] [-1/2, 1/2] = [-3/4, 1/4]; best is their
// intersection [-3/4, 1/4]. The literal sliding claim shows its normal form.
TEST_CASE("asmc verify --enclose: natural, mean-value and best enclosures, derived by hand",
          "[apps][cli][lyapunov]") {
  auto r = run_asmc("verify --enclose 'x^2 - x' --var x=0,1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("natural     [-1, 1]") != std::string::npos);
  CHECK(r.output.find("mean_value  [-0.75, 0.25]") != std::string::npos);
  CHECK(r.output.find("best        [-0.75, 0.25]") != std::string::npos);
  r = run_asmc(
      "verify --enclose 'sigma*(-2*sign(sigma) + xi) + 0.5*abs(sigma)' --var sigma=-1,1 "
      "--var xi=-1,1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // the normal form |sigma| (-1.5 + sign(sigma) xi) is enclosed in [-2.5, 0]
  CHECK(r.output.find("natural     [-2.5, 0]") != std::string::npos);
  for (const std::string bad : {"--var x=1,0", "--var x=a", "--var =1", "--var y=0,1"}) {
    r = run_asmc("verify --enclose 'x^2' " + bad);
    INFO(bad << ": " << r.output);
    CHECK(r.exit_code == 2);
  }
  r = run_asmc("verify --enclose 'x' --var x=0,1 " + kPendulumProblem);
  CHECK(r.exit_code == 2);
}
