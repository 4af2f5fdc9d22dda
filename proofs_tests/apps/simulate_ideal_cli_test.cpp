// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc simulate` in ideal mode: the example of docs/simulate.md ("Ideal mode") run end to
// end against its closed form (sigma(0) = 2, sigma' = -k + d = -1: sliding from t = 2), and
// the refusal of a law without a Sign(sigma) switching form (exit 2, [sim] mode named).
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
/// The ```toml scenario block of docs/simulate.md after the "Ideal mode" heading.
std::string ideal_example() {
  const std::string text = asmc_test::read_file(asmc_test::source("docs/simulate.md"));
  const auto head = text.find("## Ideal mode");
  REQUIRE(head != std::string::npos);
  const std::string open = "```toml scenario\n";
  const auto pos = text.find(open, head);
  REQUIRE(pos != std::string::npos);
  const auto begin = pos + open.size();
  return text.substr(begin, text.find("```", begin) - begin);
}
}  // namespace

TEST_CASE("asmc simulate: the documented ideal-mode example", "[apps][cli][ideal]") {
  const auto dir = scratch_dir("sim-ideal");
  const auto file = dir / "docs-ideal.toml";
  std::ofstream(file) << ideal_example();
  const auto out = dir / "out";
  const auto r = run_asmc("simulate " + file.string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(out / "trajectory.csv"));
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  CHECK(j["mode"] == "ideal");
  CHECK(j["partial"] == false);
  CHECK(j["ideal"]["status"] == "completed");
  CHECK(j["ideal"]["reaching_time"].get<double>() == Approx(2.0).margin(1e-12));
  CHECK(j["ideal"]["counters"]["crossings"] == 0);
  CHECK(j["ideal"]["counters"]["sliding_entries"] == 1);
  CHECK(j["ideal"]["counters"]["sliding_exits"] == 0);
  CHECK(j["ideal"]["max_surface_drift"].get<double>() <= 1e-12);
  // after t = 2: x1' = -x1 on sigma = 0, x1(2) from x1'' = -x1' - 1.5 + 0.5 on [0, 2]
  // x2 = -1 + 2 e^{-t}, x1 = 1 - t + 2 (1 - e^{-t}); x1(5) = x1(2) e^{-3}
  const double x1r = 1.0 - 2.0 + 2.0 * (1.0 - std::exp(-2.0));
  CHECK(j["x_final"][0].get<double>() == Approx(x1r * std::exp(-3.0)).margin(1e-9));
  const auto ev = nlohmann::json::parse(asmc_test::read_file(out / "events.json"));
  REQUIRE(ev.size() == 1);
  CHECK(ev[0]["kind"] == "sliding_entry");
  CHECK(ev[0]["t"].get<double>() == Approx(2.0).margin(1e-12));
  const std::string header = asmc_test::read_file(out / "trajectory.csv").substr(0, 40);
  CHECK(header.rfind("t,q1,dq1,sigma1,k,u1,sliding", 0) == 0);
}

TEST_CASE("asmc simulate: ideal mode refuses PID with exit 2 naming [sim] mode",
          "[apps][cli][ideal]") {
  const auto dir = scratch_dir("sim-ideal-pid");
  const auto out = dir / "out";
  const auto r =
      run_asmc("simulate " + asmc_test::source("scenarios/chapter5/hexapod_5_2_pid.toml").string() +
               " --out " + out.string() + " --set sim.mode=ideal");
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("mode") != std::string::npos);
  CHECK(r.output.find("Sign(sigma)") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("asmc simulate: ideal mode refuses the observer-based SMC and says why",
          "[apps][cli][ideal]") {
  const auto dir = scratch_dir("sim-ideal-observer");
  const auto out = dir / "out";
  const auto r = run_asmc(
      "simulate " + asmc_test::source("scenarios/chapter5/tss_5_1_2_observer.toml").string() +
      " --out " + out.string() + " --set sim.mode=ideal --set measurement.noise=0");
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("sim.mode") != std::string::npos);
  CHECK(r.output.find("second order") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("asmc simulate: the 5.1.1.1 adaptive law runs in ideal mode", "[apps][cli][ideal]") {
  const auto dir = scratch_dir("sim-ideal-adaptive");
  const auto out = dir / "out";
  const auto r = run_asmc(
      "simulate " + asmc_test::source("scenarios/chapter5/tss_5_1_1_1_equivalent.toml").string() +
      " --out " + out.string() + " --set sim.mode=ideal --set sim.t_end=2");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  CHECK(j["mode"] == "ideal");
  CHECK(j["ideal"]["status"] == "completed");
  CHECK(j["ideal"]["counters"]["sliding_entries"].get<int>() >= 2);
  const std::string header = asmc_test::read_file(out / "trajectory.csv").substr(0, 60);
  CHECK(header.rfind("t,alpha,beta,dalpha,dbeta,k1,k2,v1,v2,sigma1", 0) == 0);
}
