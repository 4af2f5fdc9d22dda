// SPDX-License-Identifier: GPL-3.0-or-later
// The claim measures of `asmc reproduce` (analysis/measures.hpp, read from TOML by
// apps/support's claims.hpp; docs/reproduce.md) on recordings built by hand, whose values are known
// in closed form: a run that does what the claim says lands in the claim's `expect` range, a run
// that fails (sigma or the error coming back, a larger peak) lands outside it, so the claim fails
// with it.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "asmc/app/claims.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/names.hpp"
#include "asmc_test/cli.hpp"

using asmc::app::RunData;

namespace {

constexpr double kDt = 0.01;
constexpr int kRows = 1001;  // t in [0, 10]

/// How the constructed run behaves: sigma_i = exp(-2t), error x1 - x1* = exp(-t) e0,
/// u_i = 1 with a peak `peak` at t = 1; `relapse` from t = 9 on: sigma = 0.5, error = e0.
struct Shape {
  double peak = 4.0;
  double u_scale = 1.0;
  bool relapse = false;
};

RunData constructed_run(const Shape& shape) {
  RunData run{asmc::app::load_scenario(asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml")),
              {}};
  const auto coords = run.scenario.plant->coordinate_names();
  const int n = run.scenario.plant->dof();
  std::vector<std::string> cols{"t"};
  for (const auto& c : coords) cols.push_back(c);
  for (const auto& c : coords) cols.push_back("d" + c);
  for (const auto& s : asmc::numbered_names("sigma", n)) cols.push_back(s);
  for (const auto& u : asmc::numbered_names("u", n)) cols.push_back(u);
  cols.push_back("ramp");  // t - 5
  asmc::Recording rec(cols);
  const Eigen::VectorXd target = run.scenario.x1_target, e0 = Eigen::VectorXd::Ones(n);
  for (int k = 0; k < kRows; ++k) {
    const double t = k * kDt;
    const bool back = shape.relapse && t >= 9.0;
    const Eigen::VectorXd err = back ? e0 : Eigen::VectorXd(std::exp(-t) * e0);
    const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, back ? 0.5 : std::exp(-2 * t));
    const Eigen::VectorXd u =
        shape.u_scale * Eigen::VectorXd::Constant(n, k == 100 ? shape.peak : 1);
    Eigen::VectorXd row(static_cast<Eigen::Index>(cols.size()));
    row << t, target + err, -err, sigma, u, t - 5;
    rec.append(row);
  }
  run.result.recording = rec;
  run.result.t_final = (kRows - 1) * kDt;
  run.result.x_final = Eigen::VectorXd::Zero(2 * n);
  run.result.x_final.head(n) = target;
  run.result.x_final(0) += 0.3;
  if (n > 1) run.result.x_final(1) += 0.4;
  return run;
}

std::map<std::string, RunData> runs_of(const Shape& a, const Shape& b = {}) {
  std::map<std::string, RunData> runs;
  runs.emplace("a", constructed_run(a));
  runs.emplace("b", constructed_run(b));
  return runs;
}

/// The measure of a claim written as TOML (run = "a" unless the text says otherwise).
double measure(const std::string& claim, const std::map<std::string, RunData>& runs) {
  const auto doc = asmc::app::TomlDocument::parse(claim, "claim.toml");
  const auto c = doc.root();
  return asmc::app::evaluate_measure(c.string("measure"), c, runs).value;
}

bool in(double v, double lo, double hi) {
  return v >= lo && v <= hi;  // as reproduce decides "reproduced" (NaN: not)
}

}  // namespace

TEST_CASE("claims: sliding_time is ln(100)/2 for sigma = exp(-2t); a relapse fails the claim",
          "[apps][claims][eq2.5]") {
  const std::string claim = "measure = 'sliding_time'\nrun = 'a'\ntolerance = 0.01\n";
  const double good = measure(claim, runs_of({}));
  CHECK(good >= std::log(100.0) / 2);
  CHECK(good < std::log(100.0) / 2 + kDt);
  CHECK(in(good, 0.0, 3.0));
  CHECK_FALSE(in(measure(claim, runs_of({.relapse = true})), 0.0, 3.0));
}

TEST_CASE("claims: settling_time is ln(50) for error = exp(-t) e0; a relapse fails the claim",
          "[apps][claims]") {
  const std::string claim = "measure = 'settling_time'\nrun = 'a'\ntolerance = 0.02\n";
  const double good = measure(claim, runs_of({}));
  CHECK(good == Approx(std::log(50.0)).margin(kDt));
  CHECK(in(good, 0.0, 5.0));
  CHECK_FALSE(in(measure(claim, runs_of({.relapse = true})), 0.0, 5.0));
}

TEST_CASE("claims: max_abs_u sees the peak only inside its window", "[apps][claims]") {
  const auto runs = runs_of({.peak = 4.0});
  CHECK(measure("measure = 'max_abs_u'\nrun = 'a'\n", runs) == 4.0);
  CHECK(measure("measure = 'max_abs_u'\nrun = 'a'\nt_from = 2.0\n", runs) == 1.0);
  CHECK(measure("measure = 'max_abs_u'\nrun = 'a'\nt_from = 0.5\nt_to = 0.9\n", runs) == 1.0);
  // a larger peak fails a claim "peak below 5"
  CHECK_FALSE(in(measure("measure = 'max_abs_u'\nrun = 'a'\n", runs_of({.peak = 6.0})), 0, 5));
}

TEST_CASE("claims: ratio measures divide other by run", "[apps][claims]") {
  const auto runs = runs_of({.u_scale = 1.0}, {.u_scale = 3.0});
  CHECK(measure("measure = 'ratio_max_abs_u'\nrun = 'a'\nother = 'b'\n", runs) ==
        Approx(3.0).epsilon(1e-15));
  CHECK(measure("measure = 'ratio_column_max'\nrun = 'a'\nother = 'b'\ncolumn = 'u1'\n", runs) ==
        Approx(3.0).epsilon(1e-15));
  CHECK(measure("measure = 'ratio_final_error'\nrun = 'a'\nother = 'b'\n", runs) ==
        Approx(1.0).epsilon(1e-15));
}

TEST_CASE("claims: final_error is ||x1(t_end) - x1*||", "[apps][claims]") {
  const auto runs = runs_of({});
  const bool planar = runs.at("a").scenario.plant->dof() > 1;
  CHECK(measure("measure = 'final_error'\nrun = 'a'\n", runs) ==
        Approx(planar ? 0.5 : 0.3).epsilon(1e-12));
}

TEST_CASE("claims: column measures on a ramp t - 5 over [0, 10]", "[apps][claims]") {
  const auto runs = runs_of({});
  const std::string ramp = "run = 'a'\ncolumn = 'ramp'\n";
  CHECK(measure("measure = 'column_change'\n" + ramp, runs) == Approx(10.0).epsilon(1e-12));
  CHECK(measure("measure = 'column_change'\nt_from = 2.0\nt_to = 3.0\n" + ramp, runs) ==
        Approx(1.0).epsilon(1e-9));
  CHECK(measure("measure = 'column_mean'\n" + ramp, runs) == Approx(0.0).margin(1e-12));
  // mean |t - 5| over the grid: 2 kDt (1 + ... + 500) / 1001
  CHECK(measure("measure = 'column_abs_mean'\n" + ramp, runs) ==
        Approx(kDt * 500 * 501 / 1001.0).epsilon(1e-12));
  CHECK(measure("measure = 'column_max'\n" + ramp, runs) == Approx(5.0).epsilon(1e-12));
  CHECK(measure("measure = 'column_min'\n" + ramp, runs) == Approx(-5.0).epsilon(1e-12));
  CHECK(measure("measure = 'column_max'\nt_to = 4.0\n" + ramp, runs) == Approx(-1.0).epsilon(1e-9));
}

TEST_CASE("claims: unknown measure, run or column is refused naming the key", "[apps][claims]") {
  const auto runs = runs_of({});
  auto message = [&](const std::string& claim) {
    try {
      (void)measure(claim, runs);
    } catch (const asmc::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("measure = 'fastest'\nrun = 'a'\n"), Catch::Contains("measure"));
  CHECK_THAT(message("measure = 'final_error'\nrun = 'c'\n"), Catch::Contains("no run named 'c'"));
  CHECK_THAT(message("measure = 'column_max'\nrun = 'a'\ncolumn = 'nope'\n"),
             Catch::Contains("no column 'nope'"));
}
