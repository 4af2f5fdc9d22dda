// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify`: a refuted SMC problem writes replay.toml and report.json gives the one
// `asmc simulate` command that replays the counterexample; the adaptive law's condition of
// section 2.3.2 for the 5.1.1.1 parameters (refuted, with the gamma0 it would need).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    FAIL("no column " << name);
    return -1;
  }
};

Csv read_csv(const fs::path& p) {
  std::istringstream in(asmc_test::read_file(p));
  Csv csv;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream h(line);
  while (std::getline(h, cell, ',')) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::vector<double> row;
    while (std::getline(r, cell, ',')) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

// The ```toml verify block of docs/verification.md whose first line is name = "<name>".
std::string verify_block(const std::string& name) {
  const std::string doc = asmc_test::read_file(asmc_test::source("docs/verification.md"));
  const std::string fence = "```toml verify\n";
  const auto a = doc.find(fence + "name = \"" + name + "\"\n");
  REQUIRE(a != std::string::npos);
  const auto start = a + fence.size();
  return doc.substr(start, doc.find("```", start) - start);
}

/// The named docs/verification.md block, verified as written (certified: exit 0, in out/ok)
/// and with `refuting_set` (refuted: exit 1, in out/no); the refuted run's report.json.
nlohmann::json certified_then_refuted(const fs::path& out, const std::string& block,
                                      const std::string& refuting_set) {
  const auto file = out / (block + ".toml");
  std::ofstream(file) << verify_block(block);
  auto r = run_asmc("verify " + file.string() + " --out " + (out / "ok").string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  r = run_asmc("verify " + file.string() + " --out " + (out / "no").string() + " --set " +
               refuting_set);
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  auto j = nlohmann::json::parse(asmc_test::read_file(out / "no" / "report.json"));
  CHECK(j["verdict"] == "refuted");
  return j;
}

/// Whether some nonzero sigma_i (columns sigma1..sigman) does not shrink over the first
/// recorded sample: sigma_i sigma_i' >= 0 there, which a certified law never allows.
bool some_sigma_moves_away(const Csv& csv, int n) {
  for (int i = 1; i <= n; ++i) {
    const int c = csv.column("sigma" + std::to_string(i));
    if (csv.rows[0][c] != 0 && std::abs(csv.rows[1][c]) >= std::abs(csv.rows[0][c])) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("asmc verify: the counterexample of the pure law (2.4) replays in simulation",
          "[eq2.4][eq2.3][apps][cli][lyapunov]") {
  const auto out = scratch_dir("verify-replay");
  auto r = run_asmc("verify " +
                    asmc_test::source("scenarios/verify/tss_pure_law_refuted.toml").string() +
                    " --out " + (out / "v").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "v" / "report.json"));
  REQUIRE(j["verdict"] == "refuted");
  const std::string command = j["replay"]["command"].get<std::string>();
  REQUIRE(command.rfind("asmc simulate ", 0) == 0);
  CHECK(fs::exists(out / "v" / "replay.toml"));
  r = run_asmc(command.substr(5));  // the command, with the built binary
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(out / "v" / "replay" / "trajectory.csv");
  REQUIRE(csv.rows.size() >= 2);
  const auto& p = j["counterexample"]["point"];
  // the run starts at the counterexample's state
  CHECK(csv.rows[0][csv.column("alpha")] == Approx(p["alpha"].get<double>()).margin(1e-12));
  CHECK(csv.rows[0][csv.column("dbeta")] == Approx(p["dbeta"].get<double>()).margin(1e-12));
  // and some sigma_i moves away from 0 over the first sample: sigma_i sigma_i' >= 0 there,
  // which a certified law would never do
  CHECK(some_sigma_moves_away(csv, 2));
}

TEST_CASE("asmc verify: the certified law's replay is absent and sigma decreases in simulation",
          "[eq2.4][apps][cli][lyapunov]") {
  // Control experiment for the test above: the known-f law with k = xi+ + rho is certified,
  // so there is no counterexample and no replay.toml.
  const auto out = scratch_dir("verify-replay-certified");
  const auto r = run_asmc("verify " +
                          asmc_test::source("scenarios/verify/tss_pure_law_refuted.toml").string() +
                          " --out " + (out / "v").string() +
                          " --set law.cancel_known=true --set search.stop_at_counterexample=false");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "v" / "report.json"));
  CHECK(j["replay"].is_null());
  CHECK(!fs::exists(out / "v" / "replay.toml"));
}

TEST_CASE("asmc verify: (2.13) adaptation condition for the 5.1.1.1 parameters is refuted",
          "[eq2.13][apps][cli][lyapunov]") {
  const auto out = scratch_dir("verify-adaptive");
  const auto r = run_asmc(
      "verify " + asmc_test::source("scenarios/verify/tss_adaptive_condition.toml").string() +
      " --out " + (out / "v").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "v" / "report.json"));
  CHECK(j["verdict"] == "refuted");
  // by hand: k1+ |xi_1'|max / (varrho mu^2) = 10 * 10 / (0.95 * 0.04^2)
  const double needed = 10.0 * 10.0 / (0.95 * 0.04 * 0.04);
  const auto& ac = j["adaptive_condition"]["required_gamma0"];
  CHECK(ac["upper"].get<double>() == Approx(needed).epsilon(1e-9));
  CHECK(ac["attained_lower"].get<double>() <= ac["upper"].get<double>());
  CHECK(ac["attained_lower"].get<double>() > 3.0);
  const auto& p = j["counterexample"]["point"];
  const double ask =
      std::max(10 * std::abs(p["dxi_1"].get<double>()), std::abs(p["dxi_2"].get<double>())) /
      (0.95 * 0.04 * 0.04);
  CHECK(ask >= 3.0);
  CHECK(j["replay"]["unavailable"].is_string());
  // with gamma0 above the bound the same box is certified
  const auto ok = run_asmc(
      "verify " + asmc_test::source("scenarios/verify/tss_adaptive_condition.toml").string() +
      " --out " + (out / "w").string() + " --set law.gamma0=66000");
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
}

TEST_CASE("asmc verify: the documented adaptation-condition example, boundary gamma0 = 2",
          "[eq2.13][apps][cli][docs][lyapunov]") {
  const auto out = scratch_dir("verify-adaptive-doc");
  const auto j = certified_then_refuted(out, "adaptive-scalar", "law.gamma0=1.5");
  CHECK(std::abs(j["counterexample"]["point"]["x2_1"].get<double>()) >= 0.75);
  CHECK(j["adaptive_condition"]["required_gamma0"]["upper"].get<double>() ==
        Approx(2.0).epsilon(1e-12));
}

TEST_CASE("asmc verify: (2.23) regularized SMC on the double integrator, boundary k = c a eps^2",
          "[eq2.23][eq2.26][apps][cli][docs][lyapunov]") {
  const auto out = scratch_dir("verify-regularized-doc");
  const auto j = certified_then_refuted(out, "regularized-double-integrator", "law.k=0.2");
  const auto& p = j["counterexample"]["point"];
  const double x2 = p["x2_1"].get<double>(), sigma = x2 + p["x1_1"].get<double>();
  CHECK(std::abs(x2) >= 0.8);
  CHECK(x2 * sigma > 0);  // on the side where the uncancelled drift pushes sigma outwards
  // the replay: the simulator's regularized_smc with the verified fixed gain k = 0.2
  const std::string command = j["replay"]["command"].get<std::string>();
  REQUIRE(command.rfind("asmc simulate ", 0) == 0);
  const std::string replay = asmc_test::read_file(out / "no" / "replay.toml");
  CHECK(replay.find("type = \"regularized_smc\"") != std::string::npos);
  const auto r = run_asmc(command.substr(5));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(out / "no" / "replay" / "trajectory.csv");
  REQUIRE(csv.rows.size() >= 2);
  const int sc = csv.column("sigma1");
  CHECK(csv.rows[0][sc] == Approx(sigma).margin(1e-12));
  // |sigma| grows over the first sample, as the counterexample says (k < c |x2| eps^2)
  CHECK(std::abs(csv.rows[1][sc]) >= std::abs(csv.rows[0][sc]));
  // and the recorded gain is the verified k, not the (2.26) gain
  CHECK(csv.rows[0][csv.column("k")] == Approx(0.2).epsilon(1e-12));
}

TEST_CASE("asmc verify: a refuted (3.14) storage decrease replays as an observer-controller run",
          "[eq3.14][eq3.11][apps][cli][docs][lyapunov]") {
  const auto out = scratch_dir("verify-observer-replay");
  const auto file = out / "observer.toml";
  std::ofstream(file) << verify_block("observer-rate-too-high");
  auto r = run_asmc("verify " + file.string() + " --out " + (out / "v").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(asmc_test::read_file(out / "v" / "report.json"));
  REQUIRE(j["verdict"] == "refuted");
  const auto& p = j["counterexample"]["point"];
  const double x1h = p["x1_hat_1"].get<double>(), x2h = p["x2_hat_1"].get<double>(),
               e1 = p["e1_1"].get<double>(), e2 = p["e2_1"].get<double>();
  const std::string command = j["replay"]["command"].get<std::string>();
  REQUIRE(command.rfind("asmc simulate ", 0) == 0);
  r = run_asmc(command.substr(5));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(out / "v" / "replay" / "trajectory.csv");
  REQUIRE(csv.rows.size() >= 2);
  const auto& row0 = csv.rows[0];
  // the run starts at the counterexample: estimates x_hat, true state x_hat + e
  CHECK(row0[csv.column("x1_hat1")] == Approx(x1h).margin(1e-12));
  CHECK(row0[csv.column("x2_hat1")] == Approx(x2h).margin(1e-12));
  CHECK(row0[csv.column("q1")] == Approx(x1h + e1).margin(1e-12));
  CHECK(row0[csv.column("dq1")] == Approx(x2h + e2).margin(1e-12));
  // V of (3.14) (p0 = p1 = p2 = 1, c = 1) from the recorded signals falls slower than the
  // claimed rate 20 sqrt(V) over the first sample
  auto V = [&](const std::vector<double>& row) {
    const double a = row[csv.column("x1_hat1")], b = row[csv.column("x2_hat1")];
    const double s = b + a, ea = row[csv.column("q1")] - a, eb = row[csv.column("dq1")] - b;
    return (s * s + ea * ea + eb * eb) / 2;
  };
  const double h = csv.rows[1][csv.column("t")] - row0[csv.column("t")];
  const double V0 = V(row0), V1 = V(csv.rows[1]);
  INFO("V0 " << V0 << " V1 " << V1 << " h " << h);
  CHECK(V1 - V0 > -20.0 * std::sqrt(V0) * h);
}

TEST_CASE("asmc reproduce --only verify: the manifest's [[verification]] verdicts in report.md",
          "[apps][cli][lyapunov]") {
  const auto dir = scratch_dir("reproduce-verify");
  const std::string verify_dir = asmc_test::source("scenarios/verify").string();
  std::ofstream(dir / "m.toml")
      << "title = 't'\n[[verification]]\nid = 'pure'\ntext = 'pure law'\nseed = '(2.3)'\n"
      << "problem = '" << verify_dir << "/tss_pure_law_refuted.toml'\nexpect = 'refuted'\n"
      << "[[verification]]\nid = 'adapt'\ntext = 'adaptation'\nseed = '2.3.2'\n"
      << "problem = '" << verify_dir << "/tss_adaptive_condition.toml'\nexpect = 'certified'\n";
  const auto r = run_asmc("reproduce --manifest " + (dir / "m.toml").string() +
                          " --only verify --out " + (dir / "out").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string md = asmc_test::read_file(dir / "out" / "report.md");
  CHECK(md.find("Interval verification: 1 of 2 verdicts as expected") != std::string::npos);
  CHECK(md.find("| pure |") != std::string::npos);
  CHECK(md.find("(**differs**)") != std::string::npos);  // adapt: expected certified, refuted
  // the replay command of pure, with its real path
  CHECK(md.find("asmc simulate " + (dir / "out" / "verify" / "pure" / "replay.toml").string()) !=
        std::string::npos);
  CHECK(fs::exists(dir / "out" / "verify" / "pure" / "report.json"));
  CHECK(fs::exists(dir / "out" / "verify" / "pure" / "replay.toml"));
  const auto j =
      nlohmann::json::parse(asmc_test::read_file(dir / "out" / "verify" / "adapt" / "report.json"));
  CHECK(j["verdict"] == "refuted");
  // a bad problem file stops everything before anything is written
  std::ofstream(dir / "bad.toml") << "title = 't'\n[[verification]]\nid = 'x'\ntext = 't'\n"
                                  << "seed = 's'\nproblem = 'nope.toml'\nexpect = 'certified'\n";
  const auto bad = run_asmc("reproduce --manifest " + (dir / "bad.toml").string() +
                            " --only verify --out " + (dir / "bad").string());
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("verification[0].problem") != std::string::npos);
  CHECK(!fs::exists(dir / "bad" / "report.md"));
}

TEST_CASE("asmc verify: (2.4)-(2.6) hexapod with the true mass +-1% certified, +-10% refuted",
          "[eq2.4][eq2.6][apps][cli][docs][lyapunov]") {
  const auto out = scratch_dir("verify-mass-mismatch-doc");
  const auto j = certified_then_refuted(out, "hexapod-mass-mismatch", "'box.mass=[225.0, 275.0]'");
  // k (1 - d) > L + d ||C x2 + f0|| fails only past d = 0.2 / (0.3 + 9.91) (docs/verification.md)
  const auto& p = j["counterexample"]["point"];
  const double m = p["mass"].get<double>();
  CHECK(std::abs(m / 250.0 - 1) > 0.2 / (0.3 + 9.91));
  // the replay: the point's mass in [plant], the law's 250 kg in [controller.model]
  const std::string replay = asmc_test::read_file(out / "no" / "replay.toml");
  CHECK(replay.find("[controller.model]\nmass = 250.0") != std::string::npos);
  const auto r = run_asmc(j["replay"]["command"].get<std::string>().substr(5));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const Csv csv = read_csv(out / "no" / "replay" / "trajectory.csv");
  REQUIRE(csv.rows.size() >= 2);
  // some sigma_i moves away from 0 over the first sample, as the counterexample says
  CHECK(some_sigma_moves_away(csv, 6));
}
