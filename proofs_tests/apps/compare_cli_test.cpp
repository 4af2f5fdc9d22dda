// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc compare` on the example scenario: the outputs of docs/filippov.md with the values
// derived by hand (quadratic example), and bad input -> exit 2, nothing written.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "asmc_test/cli.hpp"
#include "asmc_test/rc.hpp"

namespace fs = std::filesystem;

namespace {
int run(const std::string& args) {
  return asmc_test::run_asmc(args).exit_code;
}
nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ASMC_BINARY_DIR) / "test_out" / "filippov" / name;
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST_CASE("asmc compare: quadratic scenario, (2.33) vs (2.35) values and schema",
          "[eq2.33][eq2.35][filippov][cli]") {
  const fs::path out = fresh_dir("quadratic");
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/quadratic.toml";
  REQUIRE(run("compare " + scen + " --out " + out.string()) == 0);
  for (const char* f : {"filippov.csv", "utkin.csv", "difference.csv", "events.json",
                        "summary.json", "regularization.csv", "compare.png"})
    CHECK(fs::exists(out / f));
  const auto s = read_json(out / "summary.json");
  CHECK(s["affine_in_u"] == false);
  CHECK(s["nonaffine"] == nlohmann::json::array({"f[1] in u"}));
  // x2 = 4/3 + (t - 2/3)/2 (Filippov) and 4/3 - (t - 2/3)/4 (Utkin) at t_end = 2.1
  CHECK(std::abs(s["filippov"]["x_final"][1].get<double>() - 2.05) < 1e-9);
  CHECK(std::abs(s["utkin"]["x_final"][1].get<double>() - 0.975) < 1e-9);
  // the difference grows linearly after the entry at 2/3: 3/4 (t - 2/3), max 1.075 at t_end
  CHECK(std::abs(s["max_pointwise_difference"].get<double>() - 1.075) < 1e-9);
  CHECK(std::abs(s["max_difference_at"].get<double>() - 2.1) < 1e-12);
  CHECK(s["filippov"]["counters"]["sliding_entries"] == 1);
  CHECK(s["filippov"]["status"] == "completed");
  // no default step cap: the piecewise-linear solution takes a few steps (668 RHS calls
  // with the old cap of span/100)
  CHECK(s["filippov"]["counters"]["rhs_calls"].get<long>() < 150);
  const auto ev = read_json(out / "events.json");
  REQUIRE(ev["utkin"].size() == 1);
  CHECK(ev["utkin"][0]["kind"] == "sliding_entry");
  CHECK(std::abs(ev["utkin"][0]["t"].get<double>() - 2.0 / 3.0) < 1e-12);
  const auto reg = s["regularization"];
  REQUIRE(reg.size() == 3);
  for (const auto& r : reg) {
    const double w = r["width"].get<double>();
    // hysteresis: x2 = x1 + t/2 + 1 on the relay values, so |x - x_F| = sqrt(2)|x1(T)| <= sqrt(2) w
    CHECK(r["hysteresis_to_filippov"].get<double>() <= std::sqrt(2.0) * w * (1 + 1e-9));
    CHECK(r["boundary_layer_to_utkin"].get<double>() < w);
    CHECK(r["hysteresis_to_utkin"].get<double>() > 1.0);
    CHECK(r["boundary_layer_to_filippov"].get<double>() > 1.0);
  }
  CHECK(reg[2]["boundary_layer_to_utkin"].get<double>() <
        reg[0]["boundary_layer_to_utkin"].get<double>());
}

TEST_CASE("asmc compare: belt scenario is affine, the solutions coincide",
          "[eq2.34][filippov][cli]") {
  const fs::path out = fresh_dir("belt");
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/belt.toml";
  REQUIRE(run("compare " + scen + " --out " + out.string() + " --no-figure") == 0);
  const auto s = read_json(out / "summary.json");
  CHECK(s["affine_in_u"] == true);
  CHECK(s["max_pointwise_difference"].get<double>() < 1e-9);
  CHECK(s["filippov"]["counters"]["sliding_entries"].get<int>() >= 1);
}

TEST_CASE("asmc compare: bad formula -> exit 2, file, key and column, no output",
          "[filippov][cli][input]") {
  const fs::path out = fresh_dir("bad");
  const fs::path scen = fs::path(ASMC_BINARY_DIR) / "test_out" / "filippov" / "bad.toml";
  fs::create_directories(scen.parent_path());
  {
    std::ofstream f(scen);
    f << "[system]\nstates = [\"x\"]\nsurfaces = [\"x\"]\nfield = [\"u + y\"]\n"
      << "[[inputs]]\nname = \"u\"\nminus = \"1\"\nplus = \"-1\"\n[run]\nx0 = [1.0]\nt_end = 1.0\n";
  }
  const auto r = asmc_test::run_argv({"compare", scen.string(), "--out", out.string()});
  const std::string& msg = r.output;
  CHECK(r.exit_code == 2);
  CHECK(msg.find("bad.toml: system.field[0]: column 5: unknown symbol 'y'") != std::string::npos);
  CHECK(!fs::exists(out / "summary.json"));
  // an unknown key is refused too
  {
    std::ofstream f(scen, std::ios::app);
    f << "typo = 1\n";
  }
  fs::remove_all(out);
  CHECK(run("compare " + scen.string() + " --out " + out.string() +
            " --set system.field='[\"u\"]'") == 2);
  CHECK(!fs::exists(out / "summary.json"));
}

TEST_CASE("asmc compare: twisting scenario continues at the origin after the Zeno accumulation",
          "[zeno][filippov][cli]") {
  const fs::path out = fresh_dir("twisting");
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/twisting.toml";
  REQUIRE(run("compare " + scen + " --out " + out.string() + " --no-figure") == 0);
  const auto s = read_json(out / "summary.json");
  const double q = std::sqrt(1.0 / 3.0), t_acc = (1.0 / 3.0 + q) / (1 - q);
  for (const char* c : {"filippov", "utkin"}) {
    INFO(c);
    CHECK(s[c]["status"] == "completed");
    CHECK(s[c]["zeno_continued"] == true);
    CHECK(std::abs(s[c]["zeno_time"].get<double>() - t_acc) < 1e-12);
    CHECK(s[c]["t_final"].get<double>() == 4.0);
    CHECK(std::abs(s[c]["x_final"][0].get<double>()) < 1e-12);
    CHECK(std::abs(s[c]["x_final"][1].get<double>()) < 1e-12);
    CHECK(s[c]["sliding_final"] == 3);
  }
  const auto ev = read_json(out / "events.json");
  bool zeno = false;
  for (const auto& e : ev["filippov"])
    if (e["kind"] == "zeno") {
      zeno = true;
      // the text carries the accumulation time in full precision
      const std::string d = e["detail"];
      const auto at = d.find("time ");
      REQUIRE(at != std::string::npos);
      CHECK(std::stod(d.substr(at + 5)) == s["filippov"]["zeno_time"].get<double>());
    }
  CHECK(zeno);
  // the trajectory CSV goes on to t_end: the last row is t = 4 at the origin
  std::ifstream csv(out / "filippov.csv");
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  CHECK(last.rfind("4,", 0) == 0);
  // zeno_continue = false: the run stops at the accumulation, exit 3
  const fs::path stop = fresh_dir("twisting-stop");
  REQUIRE(run("compare " + scen + " --out " + stop.string() +
              " --no-figure --set run.zeno_continue=false") == 3);
  const auto st = read_json(stop / "summary.json");
  CHECK(st["filippov"]["status"] == "zeno");
  CHECK(st["filippov"]["t_final"].get<double>() < t_acc);
  CHECK(std::abs(st["filippov"]["zeno_time"].get<double>() - t_acc) < 1e-9);
}

TEST_CASE("asmc compare: lambda and u_eq columns, x' = -sign(x) + a slides with lambda (1+a)/2",
          "[eq2.31][eq2.36][filippov][cli]") {
  // quadratic.toml: x1' = u + a, a = 1/2, u = 1 (x1 < 0) / -1 (x1 > 0), entry at t = 2/3.
  // On x1 = 0: (1 - l)(1 + a) + l (a - 1) = 0, l = (1 + a)/2 = 3/4 (both constructions:
  // x1' is affine in u), u_eq = (1 - l) - l = -a = -1/2. Before the entry: blank cells.
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/quadratic.toml";
  const fs::path out = fresh_dir("quadratic-lambda");
  REQUIRE(run("compare " + scen + " --out " + out.string() + " --no-figure") == 0);
  for (const char* file : {"filippov.csv", "utkin.csv"}) {
    INFO(file);
    std::ifstream csv(out / file);
    std::string line;
    std::getline(csv, line);
    CHECK(line == "t,x1,x2,sliding,lambda_0,u_eq_u");
    int before = 0, on = 0;
    while (std::getline(csv, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string v; std::getline(ss, v, ',');) c.push_back(v);
      if (line.back() == ',') c.push_back("");
      REQUIRE(c.size() == 6);
      const double t = std::stod(c[0]);
      if (c[3] == "0") {
        CHECK(t < 2.0 / 3.0 + 1e-12);
        CHECK(c[4].empty());
        CHECK(c[5].empty());
        ++before;
        continue;
      }
      ++on;
      CHECK(t > 2.0 / 3.0 - 1e-12);
      CHECK(std::abs(std::stod(c[4]) - 0.75) < 1e-12);
      CHECK(std::abs(std::stod(c[5]) + 0.5) < 1e-12);
    }
    CHECK(before > 10);
    CHECK(on > 10);
  }
}

TEST_CASE("asmc compare: Filippov set on an intersection is a segment, bilinear selection",
          "[codim2][filippov_set][filippov][cli]") {
  // scenarios/compare/intersection.toml: at the origin, t = 2, tangency leaves
  // x3' = 2 s, s in [0, 1/2] (derivation in the scenario); bilinear and Utkin take 1/2
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/intersection.toml";
  const fs::path out = fresh_dir("intersection");
  REQUIRE(run("compare " + scen + " --out " + out.string() + " --no-figure") == 0);
  const auto s = read_json(out / "summary.json");
  CHECK(s["filippov"]["selection"] == "bilinear");
  CHECK(s["utkin"]["selection"] == "equivalent_control");
  CHECK(s["filippov"]["intersections"]["entries"] == 1);
  CHECK(s["filippov"]["intersections"]["filippov_set_not_a_point"] == 1);
  for (const char* c : {"filippov", "utkin"})
    CHECK(std::abs(s[c]["x_final"][2].get<double>() - 0.5) < 1e-10);
  const auto ev = read_json(out / "events.json");
  int with_set = 0;
  for (const auto& e : ev["filippov"]) {
    if (!e.contains("filippov_set")) continue;
    ++with_set;
    CHECK(e["kind"] == "sliding_entry");
    CHECK(std::abs(e["t"].get<double>() - 2.0) < 1e-12);
    const auto& f = e["filippov_set"];
    CHECK(f["dimension"] == 1);
    CHECK(std::abs(f["min"][2].get<double>()) < 1e-12);
    CHECK(std::abs(f["max"][2].get<double>() - 1.0) < 1e-12);
  }
  CHECK(with_set == 1);
}

TEST_CASE("asmc compare: [run] zeno_window, zeno_ratio, tangency_tol, touch_tol are keys",
          "[zeno][filippov][cli]") {
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/twisting.toml";
  // a shorter window detects the accumulation after fewer events: an earlier stop
  const fs::path d24 = fresh_dir("twisting-w24"), d6 = fresh_dir("twisting-w6");
  REQUIRE(run("compare " + scen + " --out " + d24.string() +
              " --no-figure --set run.zeno_continue=false") == 3);
  REQUIRE(run("compare " + scen + " --out " + d6.string() +
              " --no-figure --set run.zeno_continue=false --set run.zeno_window=6 --set "
              "run.tangency_tol=1e-8 --set "
              "run.touch_tol=1e-8 --set run.zeno_ratio=0.9") == 3);
  const auto s24 = read_json(d24 / "summary.json"), s6 = read_json(d6 / "summary.json");
  CHECK(s6["filippov"]["t_final"].get<double>() < s24["filippov"]["t_final"].get<double>());
  CHECK(s6["filippov"]["counters"]["crossings"].get<long>() <
        s24["filippov"]["counters"]["crossings"].get<long>());
  CHECK(s24["filippov"]["wall_time_s"].get<double>() > 0.0);
  for (const char* bad : {"run.zeno_ratio=1.5", "run.zeno_window=2", "run.touch_tol=0"}) {
    const fs::path out = fresh_dir("twisting-bad");
    INFO(bad);
    CHECK(run("compare " + scen + " --out " + out.string() + " --set " + bad) == 2);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("asmc compare: [discrete] relays, explicit Euler chatters, implicit Euler stays on s = 0",
          "[eq2.29][filippov][cli][relay]") {
  const std::string scen = std::string(ASMC_SOURCE_DIR) + "/scenarios/compare/relay.toml";
  const fs::path out = fresh_dir("relay");
  REQUIRE(run("compare " + scen + " --out " + out.string() + " --no-figure") == 0);
  for (const char* f : {"relay_explicit_euler.csv", "relay_implicit_euler.csv"})
    CHECK(fs::exists(out / f));
  const auto d = read_json(out / "summary.json")["discrete_relay"];
  CHECK(d["dt"] == 0.01);
  CHECK(d["explicit_euler"]["steps"] == 400);
  CHECK(d["implicit_euler"]["max_abs_h_second_half"].get<double>() < 1e-13);
  CHECK(d["explicit_euler"]["max_abs_h_second_half"].get<double>() > 1e-3);
  CHECK(d["explicit_euler"]["switches"].get<long>() > 100);
  CHECK(d["implicit_euler"]["switches"] == 0);
  // both schemes approach the continuous sliding solution x1 + x2 = 0, x1 decaying
  const auto xf = d["implicit_euler"]["x_final"];
  CHECK(std::abs(xf[0].get<double>() + xf[1].get<double>()) < 1e-13);
  const fs::path bad = fresh_dir("relay-bad");
  CHECK(run("compare " + scen + " --out " + bad.string() + " --set discrete.dt=1e-9") == 2);
  CHECK_FALSE(fs::exists(bad));
}
