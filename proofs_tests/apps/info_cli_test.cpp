// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc info`: the build's type and flags, so a timing can name the build it was taken with.
#include <catch2/catch.hpp>
#include <string>

#include "asmc_test/cli.hpp"

TEST_CASE("asmc info prints the build type and the flags, rounding honoured", "[apps][cli]") {
  const auto r = asmc_test::run_asmc("info");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("asmc 0.1.0") != std::string::npos);
  const auto type = r.output.find("build type: ");
  REQUIRE(type != std::string::npos);
  CHECK(r.output.substr(type + 12, 1) != "\n");  // a build type is named
  const auto flags = r.output.find("flags: ");
  REQUIRE(flags != std::string::npos);
  const std::string line = r.output.substr(flags, r.output.find('\n', flags) - flags);
  CHECK(line.find("-frounding-math") != std::string::npos);  // SPEC 6
  CHECK(line.find("-ffast-math") == std::string::npos);
}
