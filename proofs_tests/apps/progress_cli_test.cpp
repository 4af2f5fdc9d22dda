// SPDX-License-Identifier: GPL-3.0-or-later
// Progress on stderr for long jobs (issue 18, docs/trust.md "Progress"): shown on a
// terminal only; a pipe or a file gets none of it.
#include <catch2/catch.hpp>
#include <string>

#include "asmc_test/spawn.hpp"

namespace {

std::string src(const std::string& rel) {
  return asmc_test::source(rel).string();
}

}  // namespace

TEST_CASE("trust: simulate shows its post-processing stages on a terminal, not in a pipe",
          "[apps][cli][trust]") {
  const auto base = asmc_test::scratch_dir("progress-simulate");
  const std::vector<std::string> args = {"simulate", src("scenarios/tss/open_loop.toml"),
                                         "--out",    (base / "out").string(),
                                         "--set",    "sim.t_end=0.05"};
  const auto tty = asmc_test::run_on_terminal(args, base);
  INFO(tty.output);
  REQUIRE(tty.exit_code == 0);
  for (const char* stage : {"0/4 (0%)", "now trajectory.csv", "now metrics", "now figure",
                            "now summary.json", "4/4 (100%)"})
    CHECK(tty.output.find(stage) != std::string::npos);
  CHECK(tty.output.find("asmc simulate: post-processing: ") != std::string::npos);

  const auto pipe = asmc_test::run_argv(args, {}, base);
  INFO(pipe.output);
  REQUIRE(pipe.exit_code == 0);
  CHECK(pipe.output.find("post-processing") == std::string::npos);
  CHECK(pipe.output.find("asmc simulate: ") != std::string::npos);  // the result line
}
