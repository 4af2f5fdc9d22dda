// SPDX-License-Identifier: GPL-3.0-or-later
// The regression inputs of the --set fuzz target (proofs_tests/fuzz/set_override/, one
// assignment per line, fuzz/fuzz_set_override.cpp): each is refused cleanly, or accepted
// with a printed document that reads back to the same text. And the invalid UTF-8 it found
// is refused by the command with the clean exit 2.
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc_test/spawn.hpp"

namespace fs = std::filesystem;
using asmc::app::TomlDocument;

TEST_CASE("trust: every --set fuzz regression input is refused or round-trips", "[apps][trust]") {
  const std::string base = "name = \"fuzz\"\n[sim]\nh = 1e-3\n";
  int n = 0;
  for (const auto& f :
       fs::directory_iterator(asmc_test::source("proofs_tests/fuzz/set_override"))) {
    if (f.path().filename().string()[0] == '.') continue;
    INFO(f.path().string());
    std::vector<std::string> overrides;
    std::istringstream lines(asmc_test::read_file(f.path()));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
    std::string text;
    try {
      text = TomlDocument::parse(base, "fuzz.toml", overrides).text();
    } catch (const asmc::InputError& e) {
      CHECK(std::string(e.what()).rfind("fuzz.toml: ", 0) == 0);
      ++n;
      continue;
    }
    CHECK(TomlDocument::parse(text, "again.toml").text() == text);
    ++n;
  }
  CHECK(n >= 1);
}

TEST_CASE("trust: --set text that is not UTF-8 is refused (exit 2, nothing written)",
          "[apps][cli][trust]") {
  const auto base = asmc_test::scratch_dir("trust-utf8");
  for (const std::string bad :
       {"l\xa0w.k=0.2", "name=caf\xc3", "name=\xed\xa0\x80", "name=\xc0\xaf"}) {
    const auto out = base / "out";
    const auto r =
        asmc_test::run_argv({"simulate", asmc_test::source("scenarios/tss/open_loop.toml").string(),
                             "--out", out.string(), "--set", bad},
                            {}, base);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--set: the assignment is not valid UTF-8") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  // valid multi-byte text still passes
  const auto r =
      asmc_test::run_argv({"simulate", asmc_test::source("scenarios/tss/open_loop.toml").string(),
                           "--out", (base / "ok").string(), "--set", "sim.t_end=0.01", "--set",
                           "name=ünï 中文 \xf0\x9f\x99\x82"},
                          {}, base);
  INFO(r.output);
  CHECK(r.exit_code == 0);
}

TEST_CASE("trust: every scenario fuzz regression input is refused cleanly (exit 2, the key named)",
          "[apps][trust]") {
  // proofs_tests/fuzz/scenario/<name>.toml: its comment says "now exit 2 naming <key>."
  const auto base = asmc_test::scratch_dir("trust-fuzz-scenario");
  int n = 0;
  for (const auto& f : fs::directory_iterator(asmc_test::source("proofs_tests/fuzz/scenario"))) {
    if (f.path().filename().string()[0] == '.') continue;
    const auto out = base / f.path().stem();
    const auto r = asmc_test::run_argv(
        {"simulate", f.path().string(), "--out", out.string(), "--no-figure"}, {}, base);
    INFO(f.path().string() << "\n" << r.output);
    CHECK(r.exit_code == 2);
    const std::string text = asmc_test::read_file(f.path()), tag = "now exit 2 naming ";
    const auto at = text.find(tag);
    REQUIRE(at != std::string::npos);
    std::string key = text.substr(at + tag.size(),
                                  text.find_first_of(" \n", at + tag.size()) - (at + tag.size()));
    if (!key.empty() && key.back() == '.') key.pop_back();
    CHECK(r.output.find(f.path().string() + ": " + key + ":") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    ++n;
  }
  CHECK(n >= 1);
}
