// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc check` on a simulate scenario as it is (docs/check.md, "A simulate scenario, as it is").
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
const std::string kPendulum = asmc_test::source("scenarios/examples/pendulum_formula.toml");
nlohmann::json report(const fs::path& out) {
  return nlohmann::json::parse(asmc_test::read_file(out / "report.json"));
}
}  // namespace

// k = L + rho with f cancelled: |sigma| falls at rate rho = 2 until the surface, so (2.5)
// holds for every initial state of the default box, and the sampled law keeps |sigma| ~ k h.
TEST_CASE("asmc check: a simulate scenario is checked around its initial state by default",
          "[eq2.5][apps][cli][formula_plant]") {
  const auto out = scratch_dir("check-scenario") / "out";
  const auto r = run_asmc("check " + kPendulum + " --out " + out.string() + " --set check.cases=6");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = report(out);
  CHECK(j["status"] == "passed");
  CHECK(j["cases"] == 6);
  REQUIRE(j["properties"].size() == 2);
  CHECK(j["properties"][0]["name"] == "reaching_time");
  CHECK(j["properties"][1]["name"] == "sigma_zone");
  // the default parameters: the initial state +- 0.1
  const std::string csv = asmc_test::read_file(out / "cases.csv");
  CHECK(csv.find("initial.x1") != std::string::npos);
  CHECK(csv.find("initial.x2") != std::string::npos);
}

TEST_CASE("asmc check: a scenario's [check] zone too tight gives a replayable counterexample",
          "[eq2.5][apps][cli][formula_plant]") {
  const auto dir = scratch_dir("check-scenario-fail");
  const auto out = dir / "out";
  auto r = run_asmc("check " + kPendulum + " --out " + out.string() +
                    " --set check.cases=4 --set check.zone=1e-7 --set check.shrink_budget=4");
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  CHECK(report(out)["counterexample"]["property"] == "sigma_zone");
  REQUIRE(fs::exists(out / "counterexample.toml"));
  r = run_asmc("simulate " + (out / "counterexample.toml").string() + " --out " +
               (dir / "replay").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("asmc check: a scenario's bad [check] keys exit 2 by key, nothing written",
          "[apps][cli][formula_plant]") {
  const auto dir = scratch_dir("check-scenario-bad");
  struct Case {
    std::string set, key;
  };
  for (const Case& c :
       {Case{"check.bogus=1", "check.bogus"}, Case{"check.radius=0", "check.radius"},
        Case{"controller.type=smc_boundary_layer", "check"}}) {
    const auto out = dir / "out";
    const auto r = run_asmc("check " + kPendulum + " --out " + out.string() + " --set " + c.set);
    INFO(c.set << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.key) != std::string::npos);
    CHECK(!fs::exists(out));
  }
}
