// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc simulate` of a TSS scenario with [flexible] (docs/flexible-tether.md, "Closed loop"):
// bad keys are one message naming file and key, exit 2, nothing written; a short run writes
// the recorder's columns plus the tether's and the summary's `flexible` object.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;

namespace {
fs::path flexible_scenario(const fs::path& dir) {
  const auto file = dir / "flexible.toml";
  std::ofstream(file) << asmc_test::read_file(
                             asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml"))
                      << "\n[flexible]\nsegments = 2\ninertia = \"matched\"\n";
  return file;
}
}  // namespace

TEST_CASE("asmc simulate [flexible]: bad input names file and key, exit 2, no output",
          "[apps][tether][flexible]") {
  const auto dir = asmc_test::scratch_dir("flexible-bad");
  const auto file = flexible_scenario(dir);
  for (const std::string set :
       {"flexible.inertia=soft", "flexible.segments=0", "flexible.tether_length=3",
        "flexible.rel_tol=-1", "flexible.colour=1", "sim.mode=continuous"}) {
    const auto out = dir / "out";
    const auto r = asmc_test::run_asmc("simulate " + file.string() + " --out " + out.string() +
                                       " --set " + set);
    INFO(set << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(file.string()) != std::string::npos);
    CHECK(r.output.find(set.substr(0, set.find('='))) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("asmc simulate [flexible]: the matched tether run writes the tether columns",
          "[apps][tether][flexible]") {
  const auto dir = asmc_test::scratch_dir("flexible-run");
  const auto out = dir / "out";
  const auto r = asmc_test::run_asmc("simulate " + flexible_scenario(dir).string() + " --out " +
                                     out.string() + " --set sim.t_end=0.05");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto header = asmc_test::read_file(out / "trajectory.csv").substr(0, 400);
  for (const char* c : {"alpha", "u1", "tension_min", "tension_max", "slack_segments", "bend"})
    CHECK(header.find(c) != std::string::npos);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  CHECK(j["stepper"] == "ros2_klu");
  CHECK(j["flexible"]["inertia"] == "matched");
  CHECK(j["flexible"]["rod_inertia"].get<double>() == Approx(5000).epsilon(1e-9));
  CHECK(j["flexible"]["inertia_ratio"].get<double>() == Approx(1).epsilon(1e-9));
  CHECK(j["flexible"]["tension_min"].get<double>() > 0);  // spinning: taut at the start
}
