// SPDX-License-Identifier: GPL-3.0-or-later
// The metrics block of summary.json (control/metrics.hpp on the recorded run, docs/simulate.md):
// consistent with the run's own facts, and it shows what the implicit discretization is for.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;

namespace {
nlohmann::json simulate(const std::string& name, const std::string& scenario,
                        const std::string& sets) {
  const auto out = scratch_dir(name);
  const auto r = run_asmc("simulate " + asmc_test::source(scenario).string() + " --out " +
                          out.string() + sets);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
}
}  // namespace

TEST_CASE("summary.json metrics: sampling period, window and peak agree with the run",
          "[apps][metrics][eq2.5]") {
  const auto j =
      simulate("metrics-smc", "scenarios/chapter5/tss_5_1_1_smc.toml", " --set sim.t_end=3");
  const auto& m = j.at("metrics");
  CHECK(m["sampling_period"].get<double>() == j["h"].get<double>());
  CHECK(m["sliding_variable"] == "sigma");
  const double reach = m["reaching_time"].get<double>();
  CHECK(reach > 0.0);
  CHECK(reach <= 1.0 + 0.01);  // (2.5): ||sigma(0)|| / rho = 1 s for this scenario
  CHECK(m["window"][0].get<double>() == Approx(reach + 0.1).margin(2e-3));
  CHECK(m["peak_u"].get<double>() <= j["max_abs_u"].get<double>() * (1 + 1e-12));
  CHECK(m["peak_u"].get<double>() >= 0.5 * j["max_abs_u"].get<double>());
  CHECK(m["switches_per_second"].get<double>() > 0.0);
}

TEST_CASE("summary.json metrics: implicit switching removes the numerical chattering",
          "[apps][metrics][implicit]") {
  const std::string sets = " --set sim.t_end=3";
  const auto ex = simulate("metrics-explicit", "scenarios/chapter5/tss_5_1_1_smc.toml", sets);
  const auto im = simulate("metrics-implicit", "scenarios/chapter5/tss_5_1_1_smc.toml",
                           sets + " --set controller.discretization=implicit");
  const auto& a = ex.at("metrics");
  const auto& b = im.at("metrics");
  CHECK(b["total_variation_per_second"].get<double>() <
        0.1 * a["total_variation_per_second"].get<double>());
  CHECK(b["high_frequency_rms"].get<double>() < 0.1 * a["high_frequency_rms"].get<double>());
  CHECK(b["sigma_rms"].get<double>() < a["sigma_rms"].get<double>());
}

TEST_CASE("summary.json metrics: a controller without sigma reports no reaching time",
          "[apps][metrics]") {
  const auto j =
      simulate("metrics-pid", "scenarios/chapter5/hexapod_5_2_pid.toml", " --set sim.t_end=2");
  const auto& m = j.at("metrics");
  CHECK(m["reaching_time"].is_null());
  CHECK(m["sigma_rms"].is_null());
  CHECK(m["sliding_variable"].get<std::string>().find("tracking error") != std::string::npos);
  CHECK(m["window"][0].get<double>() == Approx(1.0).margin(0.01));
  CHECK(m["energy"].get<double>() > 0.0);
}
