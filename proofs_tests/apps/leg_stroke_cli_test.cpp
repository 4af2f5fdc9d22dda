// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc simulate` on the hexapod flags poses outside the leg stroke (docs/hexapod.md,
// "Leg strokes"; docs/simulate.md): summary.json's leg_stroke, a warning on stderr; bad
// stroke keys are refused naming the key, exit 2, no output.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
std::string pid_52() {
  return asmc_test::source("scenarios/chapter5/hexapod_5_2_pid.toml").string();
}
}  // namespace

TEST_CASE("asmc simulate: the 5.2 start pose (tilt 0.05 rad) is out of the default stroke",
          "[apps][cli][stroke]") {
  const auto out = scratch_dir("stroke-out");
  const auto r = run_asmc("simulate " + pid_52() + " --out " + out.string() +
                          " --no-figure --set sim.t_end=0.05");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("warning: leg 4 leaves its stroke") != std::string::npos);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  const auto& s = j["leg_stroke"];
  CHECK(s["out_of_stroke"] == true);
  CHECK(s["defaulted"] == true);
  CHECK(s["first_time"].get<double>() == 0.0);
  // by hand at t = 0 (z-x-z, phi2 = 0.05 rad is a rotation about x): joint i moves to
  // (bx, by cos 0.05, 0.4036 + by sin 0.05); legs 4 and 5 (by = -0.6655 m) shorten most:
  // A4 = (-0.4523, -0.524, 0) m, B4 = (-0.2072, -0.6655, 0) m in the platform frame. Stroke
  // min = shortest home leg 0.4929320 m - 14.1 mm.
  const double dy = -0.6655 * std::cos(0.05) + 0.524, dz = 0.4036 - 0.6655 * std::sin(0.05);
  const double l4 = std::sqrt(0.2451 * 0.2451 + dy * dy + dz * dz);
  const double lmin = 0.4929320 - 0.0141;
  CHECK(s["first_leg"].get<int>() == 4);  // legs 4 and 5 are equal by symmetry; 4 is named
  CHECK(s["leg_length_min"].get<double>() == Approx(lmin).epsilon(1e-7));
  CHECK(s["leg_length_range"][0].get<double>() <= l4 + 1e-9);
  CHECK(s["worst_excess"].get<double>() >= lmin - l4 - 1e-6);
  CHECK(s["out_of_stroke_samples"].get<long>() >= 1);
  CHECK(s["samples"].get<long>() == 51);  // rows at t = 0, 1e-3, ..., 0.05
}

TEST_CASE("asmc simulate: a stroke wide enough for the run flags nothing", "[apps][cli][stroke]") {
  const auto out = scratch_dir("stroke-in");
  const auto r = run_asmc("simulate " + pid_52() + " --out " + out.string() +
                          " --no-figure --set sim.t_end=0.05 --set plant.leg_length_min=0.40 "
                          "--set plant.leg_length_max=0.60");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("warning") == std::string::npos);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  const auto& s = j["leg_stroke"];
  CHECK(s["out_of_stroke"] == false);
  CHECK(s["defaulted"] == false);
  CHECK(s["leg_length_min"].get<double>() == 0.40);
  CHECK(s["first_time"].is_null());
  CHECK(s["out_of_stroke_samples"].get<long>() == 0);
  // the legs stay between 0.45 and 0.55 m over 50 ms (home legs 0.4929..0.4930 m)
  CHECK(s["leg_length_range"][0].get<double>() > 0.45);
  CHECK(s["leg_length_range"][1].get<double>() < 0.55);
}

TEST_CASE("asmc simulate: bad leg stroke keys are refused naming the key", "[apps][cli][stroke]") {
  struct Case {
    std::string set, key;
  };
  for (const Case& c : {Case{"plant.leg_length_min=0.6", "plant.leg_length_min"},
                        Case{"plant.leg_length_min=-0.1", "plant.leg_length_min"},
                        Case{"plant.leg_length_max=-1.0", "plant.leg_length_max"},
                        Case{"plant.leg_length_max=0.3", "plant.leg_length_min"}}) {
    const auto dir = scratch_dir("stroke-bad");
    const auto out = dir / "out";
    const auto r = run_asmc("simulate " + pid_52() + " --out " + out.string() + " --set " + c.set);
    INFO(c.set << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.key) != std::string::npos);
    CHECK(r.output.find("hexapod_5_2_pid.toml") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}
