// SPDX-License-Identifier: GPL-3.0-or-later
// The [singularity] table of simulate scenarios: bad input names file and key; a monitored
// run writes the monitor's columns and its events to summary.json.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc/app/scenario.hpp"
#include "asmc/common/errors.hpp"
#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;

namespace {

const char* hexapod_scenario = R"(name = "monitored"
[plant]
type = "hexapod"
[initial]
x1 = [0.0, 0.0, 0.4036, 0.62, 0.0, 0.0]
[controller]
type = "regularized_smc"
x1_target = [0.0, 0.0, 0.4036, 0.50, 0.0, 0.0]
c = [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
rho = 0.2
k_max = 1.0
[singularity]
thresholds = [0.3, 0.2]
[singularity.epsilon]
threshold = 0.3
eps_min = 0.0
eps_max = 1e-3
[sim]
t_end = 3.0
h = 1e-3
)";

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST_CASE("[singularity] of a scenario: bad input names file and key", "[apps][singularity]") {
  const auto dir = asmc_test::scratch_dir("singularity-setup");
  auto fails_with = [&](const std::string& text, const std::string& key) {
    const auto file = write(dir, "bad.toml", text);
    try {
      (void)asmc::app::load_scenario(file);
      FAIL("accepted: " + key);
    } catch (const asmc::InputError& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Catch::Contains("bad.toml"));
      CHECK_THAT(what, Catch::Contains(key));
    }
  };
  fails_with(replaced(hexapod_scenario, "[0.3, 0.2]", "[0.3, -0.2]"), "singularity.thresholds");
  fails_with(replaced(hexapod_scenario, "eps_max = 1e-3", "eps_max = -1.0"),
             "singularity.epsilon.eps_max");
  fails_with(replaced(hexapod_scenario, "eps_min = 0.0", "eps_min = 0.0\nfoo = 1"),
             "singularity.epsilon.foo");
  fails_with(replaced(hexapod_scenario, "rho = 0.2", "rho = 0.2\neps = 0.01"), "controller.eps");
  fails_with(replaced(hexapod_scenario, "type = \"regularized_smc\"", "type = \"smc\""),
             "singularity.epsilon");
  fails_with(replaced(replaced(hexapod_scenario, "type = \"hexapod\"", "type = \"tss\""),
                      "x1 = [0.0, 0.0, 0.4036, 0.62, 0.0, 0.0]", "x1 = [0.1, 0.1]"),
             "singularity");
}

TEST_CASE("asmc simulate with [singularity]: monitor columns and near-singularity events",
          "[apps][singularity][cli]") {
  const auto dir = asmc_test::scratch_dir("singularity-run");
  const auto file = write(dir, "run.toml", hexapod_scenario);
  const auto r = asmc_test::run_asmc("simulate " + file.string() + " --no-figure --out " +
                                     (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream csv(dir / "out" / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col :
       {"W_sigma_min", "W_condition", "W_det", "E_det", "near_singular", "path_deviation", "eps"})
    CHECK_THAT(header, Catch::Contains(col));
  const auto j = nlohmann::json::parse(asmc_test::read_file(dir / "out" / "summary.json"));
  const auto& s = j.at("singularity");
  // roll 0.62 -> 0.50: sigma_min(W) rises from ~0.14 through 0.2 and 0.3 (python/numpy
  // check of the telescope geometry: 0.22 at roll 0.60, 0.56 at 0.50)
  CHECK(s.at("sigma_min").get<double>() < 0.2);
  CHECK(s.at("t_sigma_min").get<double>() == 0.0);
  const auto& ev = s.at("events");
  REQUIRE(ev.size() == 4);
  CHECK(ev[0].at("t").get<double>() == 0.0);
  CHECK(ev[0].at("kind") == "below");
  CHECK(ev[1].at("t").get<double>() == 0.0);
  CHECK(ev[2].at("kind") == "above");
  CHECK(ev[2].at("threshold").get<double>() == 0.2);
  CHECK(ev[3].at("kind") == "above");
  CHECK(ev[3].at("threshold").get<double>() == 0.3);
  CHECK(ev[3].at("t").get<double>() > ev[2].at("t").get<double>());
}
