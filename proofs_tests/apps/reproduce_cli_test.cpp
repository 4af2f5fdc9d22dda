// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc reproduce`: the documented quick example writes its report, figures and run data;
// a bad manifest is refused before anything runs.
#include <catch2/catch.hpp>

#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;
using asmc_test::run_asmc;

TEST_CASE("asmc reproduce --only 5.1.1 --quick writes report, figures and data", "[apps][cli]") {
  const auto out = asmc_test::scratch_dir("reproduce-quick");
  const auto r = run_asmc("reproduce --only 5.1.1 --quick --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(out / "fig-5-01.png"));
  CHECK(fs::exists(out / "fig-5-02.png"));
  CHECK(fs::exists(out / "runs/5.1.1/smc/trajectory.csv"));
  CHECK(fs::exists(out / "runs/5.1.1/smc/summary.json"));
  CHECK(fs::exists(out / "fig-5-02-ideal.png"));
  CHECK(fs::exists(out / "runs/5.1.1/ideal/events.json"));  // the ideal-mode run
  const std::string report = asmc_test::read_file(out / "report.md");
  CHECK(report.find("--quick") != std::string::npos);
  CHECK(report.find("| 5.1.1 | Finite-time convergence") != std::string::npos);
  CHECK(report.find("**reproduced**") != std::string::npos);
}

TEST_CASE("asmc reproduce refuses a bad manifest and writes nothing", "[apps][cli]") {
  const auto dir = asmc_test::scratch_dir("reproduce-bad");
  std::ofstream(dir / "m.toml") << "[[study]]\nid = 'x'\ntitle = 't'\n[[study.run]]\nname = 'a'\n"
                                   "scenario = 'missing.toml'\n";
  const auto r = run_asmc("reproduce --manifest " + (dir / "m.toml").string() + " --out " +
                          (dir / "out").string());
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("m.toml: study[0].run[0].scenario: no such file") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "report.md"));
  std::ofstream(dir / "m2.toml") << "[[study]]\nid = 'x'\ntitle = 't'\ncolour = 'red'\n";
  const auto r2 = run_asmc("reproduce --manifest " + (dir / "m2.toml").string() + " --out " +
                           (dir / "out").string());
  CHECK(r2.exit_code == 2);
}
