// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify` on a formula plant (scenarios/verify/pendulum_formula_sliding.toml) and on a
// simulate scenario as it is (docs/verification.md, "A simulate scenario, as it is").
#include <catch2/catch.hpp>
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
