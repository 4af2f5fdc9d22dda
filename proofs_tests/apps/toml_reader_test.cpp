// SPDX-License-Identifier: GPL-3.0-or-later
// Scenario validation: every bad key gets one message naming the file and the key.
#include <catch2/catch.hpp>

#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"

using asmc::InputError;
using asmc::app::TomlDocument;

namespace {
std::string message_of(const std::string& text, const std::function<void(const TomlDocument&)>& use,
                       const std::vector<std::string>& overrides = {}) {
  try {
    auto doc = TomlDocument::parse(text, "s.toml", overrides);
    use(doc);
    doc.finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("TOML reader names file and key for every kind of bad input", "[apps][toml]") {
  auto read_h = [](const TomlDocument& d) { d.root().section("sim").positive("h"); };
  CHECK(message_of("[sim]\nh = -1\n", read_h) == "s.toml: sim.h: must be positive (got -1.000000)");
  CHECK(message_of("[sim]\nh = nan\n", read_h).find("sim.h: must be finite") != std::string::npos);
  CHECK(message_of("[sim]\nh = 'x'\n", read_h) == "s.toml: sim.h: expected a number, got a string");
  CHECK(message_of("[sim]\n", read_h) == "s.toml: sim.h: missing (a number is required)");
  CHECK(message_of("[sim]\nh = 1\nhh = 2\n", read_h) ==
        "s.toml: sim.hh: unknown key (see docs/scenarios.md)");
  CHECK(message_of("[sim\nh = 1\n", read_h).rfind("s.toml:1:", 0) == 0);
  CHECK(message_of("[sim]\nh = 1\n", read_h).empty());
}

TEST_CASE("TOML reader applies --set overrides before validation", "[apps][toml]") {
  double h = 0;
  auto read_h = [&](const TomlDocument& d) { h = d.root().section("sim").positive("h"); };
  CHECK(message_of("[sim]\nh = 1\n", read_h, {"sim.h=0.25"}).empty());
  CHECK(h == 0.25);
  CHECK(message_of("[sim]\nh = 1\n", read_h, {"sim.typo=3"}) ==
        "s.toml: sim.typo: unknown key (see docs/scenarios.md)");
  CHECK(message_of("[sim]\nh = 1\n", read_h, {"sim.h=-2"}).find("must be positive") !=
        std::string::npos);
}

TEST_CASE("TOML reader checks vector lengths and choices", "[apps][toml]") {
  auto use = [](const TomlDocument& d) {
    auto s = d.root().section("plant");
    s.vector("x0", 4);
    s.choice("kind", {"tss", "hexapod"}, "tss");
  };
  CHECK(message_of("[plant]\nx0 = [1, 2, 3]\n", use) ==
        "s.toml: plant.x0: expected 4 numbers, got 3");
  CHECK(message_of("[plant]\nx0 = [1, 2, 3, 4]\nkind = 'boat'\n", use) ==
        "s.toml: plant.kind: 'boat' is not one of: tss, hexapod");
}
