// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc compare` on a simulate scenario as it is: the SMC closed loop of the formula pendulum
// (scenarios/examples/pendulum_formula.toml) as a discontinuous system (docs/filippov.md, "A
// simulate scenario"), against the solution derived by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
const std::string kPendulum = asmc_test::source("scenarios/examples/pendulum_formula.toml");
nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(asmc_test::read_file(p));
}
}  // namespace

// f cancelled, k = L + rho = 0 + 2, c = 3, q* = 0.5, q(0) = 1.2, v(0) = 0:
// sigma' = -2 Sign(sigma) reaches 0 at t_r = sigma(0) / 2 = 3 * 0.7 / 2 = 1.05 s; before it
// v' = -3 v - 2, so v = (2/3)(e^{-3t} - 1), q = 1.2 + (2/3)((1 - e^{-3t})/3 - t); on the
// surface q - 0.5 decays as e^{-3 (t - t_r)}. Both constructions agree (the field is affine
// in w).
TEST_CASE("asmc compare: a simulate scenario's SMC closed loop reaches and slides as derived",
          "[eq2.30][eq2.35][eq2.5][apps][cli][formula_plant]") {
  const auto out = scratch_dir("compare-scenario") / "out";
  const auto r = run_asmc("compare " + kPendulum + " --out " + out.string() + " --no-figure");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const double t_r = 1.05;
  const double q_r = 1.2 + (2.0 / 3.0) * ((1 - std::exp(-3 * t_r)) / 3 - t_r);
  const double q_end = 0.5 + (q_r - 0.5) * std::exp(-3 * (3.0 - t_r));
  const auto s = read_json(out / "summary.json");
  const auto ev = read_json(out / "events.json");
  for (const char* construction : {"filippov", "utkin"}) {
    INFO(construction);
    CHECK(s[construction]["status"] == "completed");
    CHECK(std::abs(s[construction]["x_final"][0].get<double>() - q_end) < 1e-9);
    REQUIRE(ev[construction].size() >= 1);
    CHECK(ev[construction][0]["kind"] == "sliding_entry");
    CHECK(std::abs(ev[construction][0]["t"].get<double>() - t_r) < 1e-9);
  }
}

TEST_CASE("asmc compare: a scenario's loop without a formula form is refused by key",
          "[apps][cli][formula_plant]") {
  const auto dir = scratch_dir("compare-scenario-bad");
  struct Case {
    std::string args, key;
  };
  for (const Case& c :
       {Case{kPendulum + " --set controller.type=smc_boundary_layer", "controller.type"},
        Case{kPendulum + " --set controller.gain=state_norm", "controller.gain"},
        Case{kPendulum + " --set disturbance.type=sinusoid", "disturbance.type"},
        Case{kPendulum + " --set compare.t_end=1", "compare.t_end"},
        Case{asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml"), "plant.type"}}) {
    const auto out = dir / "out";
    const auto r = run_asmc("compare " + c.args + " --out " + out.string());
    INFO(c.args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.key) != std::string::npos);
    CHECK(!fs::exists(out));
  }
}
