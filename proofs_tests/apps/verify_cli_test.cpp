// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify` end to end: the example of docs/verification.md (refuted, then certified with
// a smaller box), the seed's TSS scenarios, and bad input (exit 2, nothing written).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
// The first ```toml block of docs/verification.md.
std::string doc_example() {
  const std::string doc = asmc_test::read_file(asmc_test::source("docs/verification.md"));
  const auto a = doc.find("```toml\n");
  const auto b = doc.find("```", a + 8);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  return doc.substr(a + 8, b - a - 8);
}
}  // namespace

TEST_CASE("asmc verify: the documented disc example is refuted, and certified on a smaller box",
          "[eq2.3][apps][cli][lyapunov]") {
  const auto dir = scratch_dir("verify-doc");
  const auto problem = dir / "disc.toml";
  {
    std::ofstream f(problem);
    f << doc_example();
  }
  const auto out = dir / "out";
  auto r = run_asmc("verify " + problem.string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  auto j = nlohmann::json::parse(asmc_test::read_file(out / "report.json"));
  CHECK(j["verdict"] == "refuted");
  const double x = j["counterexample"]["point"]["x"], y = j["counterexample"]["point"]["y"];
  CHECK(x * x + y * y >= 1.0);
  CHECK(j["counterexample"]["rechecked_in_double"] == true);
  CHECK(j["fractions"]["refuted"].get<double>() > 0.0);
  CHECK(fs::exists(out / "paving.png"));
  const auto out2 = dir / "out2";
  r = run_asmc("verify " + problem.string() + " --out " + out2.string() +
               " --set 'formula.box=[[0.1,0.7],[0.1,0.7]]'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(asmc_test::read_file(out2 / "report.json"));
  CHECK(j["verdict"] == "certified");
  CHECK(j["fractions"]["certified"].get<double>() == Approx(1.0));
  CHECK(j["counterexample"].is_null());
}

TEST_CASE("asmc verify: TSS with Table 1 parameters, (2.4)-(2.6) certified, the pure law refuted",
          "[eq2.4][eq2.6][apps][cli][lyapunov]") {
  const auto out = scratch_dir("verify-tss");
  auto r = run_asmc("verify " +
                    asmc_test::source("scenarios/verify/tss_sliding_existence.toml").string() +
                    " --out " + (out / "a").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  r = run_asmc("verify " +
               asmc_test::source("scenarios/verify/tss_pure_law_refuted.toml").string() +
               " --out " + (out / "b").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "b" / "report.json"));
  CHECK(j["verdict"] == "refuted");
  // the counterexample is where the drift c2 beta' beats the margin k - xi+ = 1
  const auto p = j["counterexample"]["point"];
  const double sigma2 = p["dbeta"].get<double>() + 6.0 * p["beta"].get<double>();
  CHECK(sigma2 != 0.0);
  CHECK(j["counterexample"]["rechecked_in_double"] == true);
}

TEST_CASE("asmc verify: (2.5) hexapod reaching time from the certified decrease, within t_max",
          "[eq2.5][eq2.3][apps][cli][lyapunov]") {
  const auto out = scratch_dir("verify-hexapod-reaching");
  const std::string problem =
      asmc_test::source("scenarios/verify/hexapod_reaching_time.toml").string();
  auto r = run_asmc("verify " + problem + " --out " + (out / "a").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(asmc_test::read_file(out / "a" / "report.json"));
  CHECK(j["verdict"] == "certified");
  // by hand: sup ||sigma(0)|| over the initial box is at the corner where every
  // |c (x1 - x1_target) + x2| is largest: 2 * 0.001 + 0.005 (X, Y, Z), 2 * 0.002 + 0.005
  const double bound = std::sqrt(3 * 0.007 * 0.007 + 3 * 0.009 * 0.009) / 0.1;
  CHECK(j["reaching_time"]["bound_upper"].get<double>() == Approx(bound).epsilon(1e-9));
  CHECK(j["reaching_time"]["within_t_max"] == true);
  CHECK(j["reason"].is_null());
  // a t_max below the bound is not proved, but (2.5) is only an upper bound: undecided with
  // the reason, never refuted without a counterexample
  r = run_asmc("verify " + problem + " --out " + (out / "b").string() +
               " --set reaching.t_max=0.15");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  j = nlohmann::json::parse(asmc_test::read_file(out / "b" / "report.json"));
  CHECK(j["reaching_time"]["within_t_max"] == false);
  CHECK(j["verdict"] == "undecided");
  CHECK(j["counterexample"].is_null());
  CHECK(j["reason"].get<std::string>().find("exceeds t_max = 0.15 s") != std::string::npos);
  // t_max is optional, as documented: without it the certified bound is the answer
  const auto no_t_max = out / "no_t_max.toml";
  {
    std::string text = asmc_test::read_file(problem);
    const auto at = text.find("\nt_max") + 1;  // the key, not the comment
    REQUIRE(at != 0);
    text.erase(at, text.find('\n', at) - at);
    std::ofstream(no_t_max) << text;
  }
  r = run_asmc("verify " + no_t_max.string() + " --out " + (out / "d").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  j = nlohmann::json::parse(asmc_test::read_file(out / "d" / "report.json"));
  CHECK(j["reaching_time"]["t_max"].is_null());
  CHECK(j["reaching_time"]["bound_upper"].get<double>() == Approx(bound).epsilon(1e-9));
  r = run_asmc("verify " + problem + " --out " + (out / "c").string() + " --set law.rate=0.6");
  INFO(r.output);
  CHECK(r.exit_code == 1);
}

TEST_CASE("asmc verify: bad input names file and key, exits 2, writes nothing",
          "[apps][cli][lyapunov]") {
  const std::string problem =
      asmc_test::source("scenarios/verify/tss_sliding_existence.toml").string();
  const std::vector<std::pair<std::string, std::string>> cases{
      {"law.rho=-1", "law.rho: must be positive"},
      {"law.c=[1]", "law.c"},
      {"box.x1=[[5.5,4.5],[-0.5,0.5]]", "box.x1"},
      {"search.split=random", "search.split"},
      {"law.typo=1", "law.typo"},
      {"property=stability", "property"},
  };
  for (const auto& [set, expected] : cases) {
    const auto out = scratch_dir("verify-bad");
    const auto r =
        run_asmc("verify " + problem + " --out " + (out / "o").string() + " --set '" + set + "'");
    INFO(set << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(expected) != std::string::npos);
    CHECK(r.output.find("tss_sliding_existence.toml") != std::string::npos);
    CHECK(!fs::exists(out / "o" / "report.json"));
  }
}
