// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc simulate` end to end: good runs write CSV + summary.json + figure; every kind of
// bad input is refused with file and key named, exit 2 and no output; divergence exits 3
// with a partial result marked as such.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
std::size_t visible_files(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}
}  // namespace

TEST_CASE("asmc simulate: the documented open-loop example writes its three files", "[apps][cli]") {
  const auto out = scratch_dir("sim-open");
  const auto r = run_asmc("simulate " + asmc_test::source("scenarios/tss/open_loop.toml").string() +
                          " --out " + out.string() + " --set sim.t_end=1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(out / "trajectory.csv"));
  CHECK(fs::exists(out / "trajectory.png"));
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  CHECK(j["mode"] == "sampled");
  CHECK(j["stepper"] == "dopri5");
  CHECK(j["t_final"].get<double>() == Approx(1.0));
  CHECK(j["partial"] == false);
  CHECK(j["steps"].get<long long>() > 0);
  CHECK(j["rhs_calls"].get<long long>() >= 6 * j["steps"].get<long long>());
  CHECK(j["max_abs_u"].get<double>() == 0.0);  // open loop
  const std::string header = asmc_test::read_file(out / "trajectory.csv").substr(0, 40);
  CHECK(header.rfind("t,alpha,beta,dalpha,dbeta", 0) == 0);
}

TEST_CASE("asmc simulate: bad input names file and key, exits 2, writes nothing", "[apps][cli]") {
  const std::string scenario = asmc_test::source("scenarios/tss/open_loop.toml").string();
  struct Bad {
    std::string set, expected;
  };
  const std::vector<Bad> cases{
      {"sim.h=-1", "open_loop.toml: sim.h: must be positive"},
      {"sim.h=0", "open_loop.toml: sim.h: must be positive"},
      {"sim.t_end=0", "open_loop.toml: sim.t_end: must be positive"},
      {"sim.h=nan", "open_loop.toml: sim.h: must be finite"},
      {"sim.t_end=inf", "open_loop.toml: sim.t_end: must be finite"},
      {"plant.M=-5", "open_loop.toml: plant.M: must be positive"},
      {"plant.I_s=0", "open_loop.toml: plant.I_s: must be positive"},
      {"plant.mass=3", "open_loop.toml: plant.mass: unknown key"},
      {"sim.mode=magic", "open_loop.toml: sim.mode: 'magic' is not one of"},
      {"initial.x1=[1,2,3]", "open_loop.toml: initial.x1: expected 2 numbers, got 3"},
      {"sim.stepper=4", "open_loop.toml: sim.stepper: expected a string"},
  };
  for (const auto& c : cases) {
    const auto out = scratch_dir("sim-bad");
    const auto r = run_asmc("simulate " + scenario + " --out " + out.string() + " --set " + c.set);
    INFO(c.set << " -> " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.expected) != std::string::npos);
    CHECK(visible_files(out) == 0);
  }
  const auto out = scratch_dir("sim-missing");
  const auto r = run_asmc("simulate /nonexistent/s.toml --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("/nonexistent/s.toml: no such file") != std::string::npos);
  CHECK(run_asmc("simulate").exit_code == 2);
  CHECK(run_asmc("simulate --help").exit_code == 0);
}

TEST_CASE("asmc simulate: divergence exits 3 with a partial result marked partial", "[apps][cli]") {
  const auto dir = scratch_dir("sim-diverge");
  {
    std::ofstream(dir / "unstable.toml")
        << "[plant]\ntype = 'linear'\ndof = 1\nstiffness = [[-100.0]]\n"
           "[initial]\nx1 = [1.0]\n[controller]\ntype = 'none'\n"
           "[sim]\nt_end = 10.0\nh = 1e-3\ndivergence_bound = 1e6\n";
  }
  const auto out = dir / "out";
  const auto r =
      run_asmc("simulate " + (dir / "unstable.toml").string() + " --out " + out.string());
  INFO(r.output);
  CHECK(r.exit_code == 3);
  CHECK(r.output.find("diverged at t = ") != std::string::npos);
  CHECK(r.output.find("q1 = ") != std::string::npos);  // q1 or its rate dq1, named
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
  CHECK(j["partial"] == true);
  CHECK(j["t_final"].get<double>() < 10.0);
}
