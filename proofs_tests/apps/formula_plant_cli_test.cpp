// SPDX-License-Identifier: GPL-3.0-or-later
// `[plant] type = "formula"` end to end (docs/scenarios.md, "Formula plants"): the documented
// pendulum runs through `asmc simulate` in the three modes and reaches its target; bad
// formulas are refused with file and key named, exit 2 and nothing written.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
const std::string kScenario =
    asmc_test::source("scenarios/examples/pendulum_formula.toml").string();

/// The last value of column `name` of a CSV file with a header row.
double last_value(const fs::path& csv, const std::string& name) {
  std::istringstream in(asmc_test::read_file(csv));
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::istringstream h(header), l(last);
  std::string col, cell;
  while (std::getline(h, col, ',') && std::getline(l, cell, ','))
    if (col == name) return std::stod(cell);
  FAIL("no column " << name << " in " << header);
  return 0;
}
}  // namespace

TEST_CASE("asmc simulate: the formula pendulum runs in the sampled, continuous and ideal modes",
          "[apps][cli][formula_plant]") {
  for (const std::string mode : {"sampled", "continuous", "ideal"}) {
    const auto out = scratch_dir("formula-plant-" + mode);
    const std::string stepper = mode == "continuous" ? " --set sim.stepper=rk4" : "";
    const auto r = run_asmc("simulate " + kScenario + " --out " + out.string() +
                            " --no-figure --set sim.mode=" + mode + stepper);
    INFO(mode << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    const std::string csv = asmc_test::read_file(out / "trajectory.csv");
    CHECK(csv.rfind("t,q1,dq1", 0) == 0);
    // sigma = 3 (q1 - 0.5) + dq1 reaches 0 within |sigma(0)| / rho = 1.05 s (2.5); by t = 3
    // q1 - 0.5 has decayed by exp(-3 (3 - 1.05)) < 0.003 from at most 0.7
    CHECK(std::abs(last_value(out / "trajectory.csv", "q1") - 0.5) < 0.01);
    const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
    CHECK(j["mode"] == mode);
    CHECK(j["partial"] == false);
  }
}

TEST_CASE("asmc simulate: bad formula plants name file and key, exit 2, write nothing",
          "[apps][cli][formula_plant]") {
  struct Bad {
    std::string set, expected;
  };
  const std::vector<Bad> cases{
      {"'plant.f=[\"-sin(q1) - sign(v1)\"]'",
       "pendulum_formula.toml: plant.f[0]: column 12: sign() is not allowed in a plant "
       "(non-smooth)"},
      {"'plant.g=[[\"abs(q1)\"]]'",
       "pendulum_formula.toml: plant.g[0][0]: column 1: abs() is not allowed in a plant"},
      {"'plant.f=[\"min(q1, 1)\"]'",
       "pendulum_formula.toml: plant.f[0]: column 1: min() is not in the formula grammar"},
      {"'plant.f=[\"-k*q1\"]'", "pendulum_formula.toml: plant.f[0]: column 2: unknown symbol 'k'"},
      {"'plant.f=[\"q1\", \"q1\"]'", "pendulum_formula.toml: plant.f: expected 1 formulas"},
      {"'plant.g=[[\"1\", \"0\"]]'", "pendulum_formula.toml: plant.g[0]: expected 1 formulas"},
      {"plant.dof=7", "pendulum_formula.toml: plant.dof: "},
      {"plant.params.t=1", "pendulum_formula.toml: plant.params: parameter 't' has the name"},
      {"'plant.g=[[\"v1\"]]'", "pendulum_formula.toml: plant.g[0][0]: g(x1, t) of (2.1)"},
  };
  for (const auto& c : cases) {
    const auto out = scratch_dir("formula-plant-bad");
    fs::remove_all(out);
    const auto r = run_asmc("simulate " + kScenario + " --out " + out.string() + " --set " + c.set);
    INFO(c.set << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("asmc simulate: a formula parameter is set by its key plant.params.NAME",
          "[apps][cli][formula_plant]") {
  // the law cancels f and inverts g = 1/(m l^2): u = -m l^2 (k Sign(sigma) + f + c x2), so
  // the peak |u| grows with the mass m (four times the mass: more than twice the peak)
  double peak[2];
  int i = 0;
  for (const std::string m : {"1.0", "4.0"}) {
    const auto out = scratch_dir("formula-plant-param-" + std::to_string(i));
    const auto r = run_asmc("simulate " + kScenario + " --out " + out.string() +
                            " --no-figure --set sim.t_end=0.3 --set plant.params.m=" + m);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
    peak[i++] = j["max_abs_u"].get<double>();
  }
  CHECK(peak[0] > 0);
  CHECK(peak[1] > 2 * peak[0]);
}
