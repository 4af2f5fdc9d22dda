// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc check` and `asmc sweep` end to end: a property that must fail is found, shrunk and
// replayed by `asmc simulate`; properties that hold report margins; outputs do not depend on
// the number of threads; bad suites name file and key and write nothing.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc_test/cli.hpp"
#include "asmc_test/suites.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {

// The first ```toml block of a doc that follows `marker`.
std::string doc_block(const std::string& doc, const std::string& marker) {
  const std::string text = asmc_test::read_file(asmc_test::source(doc));
  const auto m = text.find(marker);
  REQUIRE(m != std::string::npos);
  const auto a = text.find("```toml\n", m);
  const auto b = text.find("```", a + 8);
  REQUIRE(a != std::string::npos);
  return text.substr(a + 8, b - a - 8);
}

using asmc_test::write_text;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  }
};

Csv read_csv(const fs::path& file) {
  std::istringstream in(asmc_test::read_file(file));
  Csv csv;
  std::string line, cell;
  std::getline(in, line);
  for (std::istringstream h(line); std::getline(h, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::istringstream r(line); std::getline(r, cell, ',');)
      row.push_back(cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace

TEST_CASE("asmc check: a too-tight (2.5) bound is falsified, shrunk, and the replay reproduces it",
          "[eq2.5][apps][cli][check]") {
  const auto dir = scratch_dir("check-fail");
  const auto suite =
      write_text(dir, "tight.toml",
                 asmc_test::tss_suite_head(6, 3, "2.0") + "name = \"tight\"\n" +
                     asmc_test::parameter("disturbance.amplitude", "0.0", "2.0") +
                     asmc_test::parameter("initial.x1", "[-0.5, -0.5]", "[0.5, 0.5]") + R"(
[[property]]
name = "reaching"
type = "reaching_time"
bound = "2.5"
factor = 0.5      # half of ||sigma(0)|| / rho: no run can reach that fast
)");
  const auto out = dir / "out";
  const auto r = run_asmc("check " + suite.string() + " --out " + out.string() + " --threads 2");
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "report.json"));
  CHECK(j["status"] == "failed");
  CHECK(j["properties"][0]["failures"] == 6);
  const auto& c = j["counterexample"];
  REQUIRE(c.is_object());
  CHECK(c["case"] == 0);
  // shrunk: fewer non-default parameters and a shorter horizon than the original case
  CHECK(c["original"].size() == 2);
  CHECK(c["shrunk"].size() < c["original"].size());
  const double t_end = c["t_end"], limit = c["limit"];
  CHECK(t_end < 2.0);
  CHECK(t_end > limit);
  // the printed command replays it; the test measures the reaching time itself
  CHECK(r.output.find("asmc simulate " + (out / "counterexample.toml").string()) !=
        std::string::npos);
  const auto replay = run_asmc("simulate " + (out / "counterexample.toml").string() + " --out " +
                               (out / "replay").string() + " --no-figure");
  INFO(replay.output);
  REQUIRE(replay.exit_code == 0);
  const Csv csv = read_csv(out / "replay" / "trajectory.csv");
  const auto t = csv.col("t"), s1 = csv.col("sigma1"), s2 = csv.col("sigma2");
  const double s0 = std::hypot(csv.rows[0][s1], csv.rows[0][s2]);
  double reached = std::nan("");
  for (const auto& row : csv.rows)
    if (std::hypot(row[s1], row[s2]) <= 1e-2 * s0) {
      reached = row[t];
      break;
    }
  CHECK(csv.rows.back()[t] == Approx(t_end));
  CHECK((std::isnan(reached) || reached > limit));
  // the limit is half of (2.5) for the replayed case: ||sigma(0)|| / rho with rho = 5
  CHECK(limit == Approx(0.5 * s0 / 5.0).epsilon(1e-9));
}

TEST_CASE("asmc check: the documented suite holds, reports margins, same files with 1 or 2 threads",
          "[eq2.5][apps][cli][check]") {
  const auto dir = scratch_dir("check-pass");
  const auto suite = asmc_test::source("scenarios/suites/tss_smc_reaching.toml");
  const auto a = dir / "a", b = dir / "b";
  auto r = run_asmc("check " + suite.string() + " --out " + a.string() + " --threads 1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = run_asmc("check " + suite.string() + " --out " + b.string() + " --threads 2");
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"report.json", "cases.csv", "report.md"})
    CHECK(asmc_test::read_file(a / f) == asmc_test::read_file(b / f));
  const auto j = nlohmann::json::parse(asmc_test::read_file(a / "report.json"));
  CHECK(j["status"] == "passed");
  CHECK(j["counterexample"].is_null());
  CHECK_FALSE(fs::exists(a / "counterexample.toml"));
  for (const auto& p : j["properties"]) {
    INFO(p.dump());
    CHECK(p["failures"] == 0);
    CHECK(p["worst_margin"].get<double>() >= 0.0);
  }
  // the reaching margin is the smallest over the cases of bound - reaching time
  const Csv csv = read_csv(a / "cases.csv");
  REQUIRE(csv.rows.size() == 12);
  double worst = 1e300;
  for (const auto& row : csv.rows) worst = std::min(worst, row[csv.col("reaching_margin")]);
  CHECK(j["properties"][0]["worst_margin"].get<double>() == Approx(worst).epsilon(1e-9));
  CHECK(worst < 1.0);  // the bound is nearly tight: a margin, not a vacuous pass
}

TEST_CASE("asmc check: bad suites name file and key, exit 2, write nothing", "[apps][cli][check]") {
  const auto dir = scratch_dir("check-bad");
  const std::string base = asmc_test::tss_scenario_line() + "cases = 2\n";
  const std::string prop = "[[property]]\ntype = \"final_error\"\nmax = 1.0\n";
  const std::vector<std::pair<std::string, std::string>> bad{
      {base + "typo = 1\n" + prop, "typo"},
      {base + prop + "[[parameter]]\nkey = \"disturbance.amplitude\"\nlow = 2.0\nhigh = 1.0\n",
       "parameter[0].high"},
      {base + "[[property]]\ntype = \"reachng_time\"\n", "property[0].type"},
      {base + prop + "[[parameter]]\nkey = \"disturbance.amplitud\"\nlow = 0.0\nhigh = 1.0\n",
       "disturbance.amplitud"},
      {base, "property"},
      {"scenario = \"nope.toml\"\n" + prop, "scenario"},
  };
  int i = 0;
  for (const auto& [text, key] : bad) {
    const auto suite = write_text(dir, "bad" + std::to_string(i) + ".toml", text);
    const auto out = dir / ("out" + std::to_string(i++));
    const auto r = run_asmc("check " + suite.string() + " --out " + out.string());
    INFO(text);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(suite.string()) != std::string::npos);
    CHECK(r.output.find(key) != std::string::npos);
    CHECK_FALSE(fs::exists(out / "report.json"));
  }
}

TEST_CASE("asmc check/sweep: the documented examples are the files the tests run",
          "[apps][docs][check]") {
  CHECK(doc_block("docs/check.md", "## Example") ==
        asmc_test::read_file(asmc_test::source("scenarios/suites/tss_smc_reaching.toml")));
  CHECK(doc_block("docs/sweep.md", "## Example") ==
        asmc_test::read_file(asmc_test::source("scenarios/suites/tss_chattering_vs_h.toml")));
}

TEST_CASE("asmc sweep: explicit vs implicit chattering against h, same files with 1 or 2 threads",
          "[apps][cli][sweep]") {
  const auto dir = scratch_dir("sweep-doc");
  const auto file = asmc_test::source("scenarios/suites/tss_chattering_vs_h.toml");
  auto r = run_asmc("sweep " + file.string() + " --out " + (dir / "a").string() + " --threads 2");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = run_asmc("sweep " + file.string() + " --out " + (dir / "b").string() + " --threads 1");
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"metrics.csv", "report.json", "report.md"})
    CHECK(asmc_test::read_file(dir / "a" / f) == asmc_test::read_file(dir / "b" / f));
  CHECK(fs::file_size(dir / "a" / "sweep.png") > 1000);
  const Csv csv = read_csv(dir / "a" / "metrics.csv");
  REQUIRE(csv.rows.size() == 8);  // 4 values of h x 2 series
  // h on the log grid 1e-3 .. 1e-2
  CHECK(csv.rows[0][csv.col("sim.h")] == Approx(1e-3));
  CHECK(csv.rows[3][csv.col("sim.h")] == Approx(1e-2));
  CHECK(csv.rows[1][csv.col("sim.h")] == Approx(std::pow(10.0, -3.0 + 1.0 / 3.0)).epsilon(1e-9));
  // the implicit switching term chatters less than the explicit one at every h
  const auto tv = csv.col("total_variation_per_second");
  for (int i = 0; i < 4; ++i) CHECK(csv.rows[4 + i][tv] < csv.rows[i][tv]);
}

TEST_CASE("asmc sweep: a two-parameter Latin hypercube covers every stratum once",
          "[apps][cli][sweep]") {
  const auto dir = scratch_dir("sweep-lhs");
  const auto file = write_text(dir, "lhs.toml",
                               asmc_test::tss_scenario_line() + R"(
method = "lhs"
samples = 5
seed = 11
set = ["sim.t_end=0.5"]
metrics = ["peak_u", "final_error"]
)" + asmc_test::parameter("disturbance.amplitude", "0.0", "1.0") +
                                   asmc_test::parameter("controller.rho", "2.0", "7.0"));
  const auto r = run_asmc("sweep " + file.string() + " --out " + (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(dir / "out" / "metrics.csv");
  REQUIRE(csv.rows.size() == 5);
  std::vector<int> a(5, 0), b(5, 0);
  for (const auto& row : csv.rows) {
    ++a[static_cast<std::size_t>(row[csv.col("disturbance.amplitude")] * 5)];
    ++b[static_cast<std::size_t>((row[csv.col("controller.rho")] - 2.0))];
  }
  CHECK(a == std::vector<int>(5, 1));
  CHECK(b == std::vector<int>(5, 1));
  CHECK(fs::exists(dir / "out" / "sweep.png"));
  const auto bad =
      run_asmc("sweep " + file.string() + " --out " + (dir / "bad").string() + " --set samples=0");
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("samples") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "bad" / "report.json"));
}

TEST_CASE("asmc check: properties handed to asmc verify show falsified / certified / only tested",
          "[apps][cli][check][lyapunov]") {
  // plumbing: the interval problems are the double integrator of docs/verification.md, with
  // a gain range that certifies (k >= 2 > c + 1/2) and one that is refuted (k = 0.5)
  const auto dir = scratch_dir("check-verify");
  const std::string problem =
      asmc_test::source("scenarios/verify/double_integrator_gain.toml").string();
  auto property = [&](const std::string& name, const std::string& max, const std::string& k) {
    std::string t =
        "[[property]]\nname = \"" + name + "\"\ntype = \"max_abs_u\"\nmax = " + max + "\n";
    if (!k.empty()) t += "verify = \"" + problem + "\"\nverify_set = [\"law.k=" + k + "\"]\n";
    return t;
  };
  const auto suite = write_text(
      dir, "s.toml",
      asmc_test::tss_scenario_line() + "cases = 2\nset = [\"sim.t_end=0.3\"]\n" +
          property("certified", "1e6", "[2.0, 3.0]") + property("refuted", "1e6", "[0.4, 0.5]") +
          property("tested", "1e6", "") + property("falsified", "1.0", ""));
  const auto out = dir / "out";
  const auto r = run_asmc("check " + suite.string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "report.json"));
  CHECK(j["properties"][0]["verdict"] == "certified");
  CHECK(j["properties"][0]["interval"]["verdict"] == "certified");
  CHECK(j["properties"][1]["interval"]["verdict"] == "refuted");
  CHECK(j["properties"][2]["verdict"] == "only tested");
  CHECK(j["properties"][3]["verdict"] == "falsified");
  CHECK(fs::exists(out / "verify" / "certified" / "report.json"));
  const std::string md = asmc_test::read_file(out / "report.md");
  CHECK(md.find("**certified**") != std::string::npos);
  CHECK(md.find("**falsified**") != std::string::npos);
}

TEST_CASE("asmc reproduce: the manifest's property suites appear in the report",
          "[apps][cli][check]") {
  const auto dir = scratch_dir("reproduce-suites");
  const auto suite = write_text(dir, "mini.toml", asmc_test::tss_scenario_line() + R"(
name = "mini"
cases = 2
set = ["sim.t_end=0.5"]
[[property]]
name = "bounded"
type = "max_abs_u"
max = 1e6
)");
  std::ofstream(dir / "m.toml")
      << "suites = [\"mini.toml\"]\n[[study]]\nid = \"s\"\ntitle = \"t\"\n"
      << "[[study.run]]\nname = \"smc\"\n"
      << asmc_test::tss_scenario_line();
  const auto out = dir / "out";
  const auto r = run_asmc("reproduce --quick --manifest " + (dir / "m.toml").string() + " --out " +
                          out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string md = asmc_test::read_file(out / "report.md");
  CHECK(md.find("Property suites") != std::string::npos);
  CHECK(md.find("| [mini](suites/mini/report.md) | bounded | max_abs_u | 0/2 |") !=
        std::string::npos);
  CHECK(fs::exists(out / "suites" / "mini" / "report.json"));
}
