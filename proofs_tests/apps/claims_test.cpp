// SPDX-License-Identifier: GPL-3.0-or-later
// Claim measures and preconditions of `asmc reproduce` (docs/reproduce.md, "Preconditions and
// reasons") on constructed recordings: a failed run fails its claim, "keeps decreasing" is
// monotone within a tolerance, and the chapter-5 measures (Figs. 5.5-5.9) measure what they say.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "asmc/app/claims.hpp"
#include "asmc/common/errors.hpp"
#include "asmc_test/cli.hpp"

namespace {

using asmc::app::RunData;

/// A run of the 5.1.1 TSS scenario (x1(0) = 0, x1* = (5, 0)) with a constructed recording:
/// columns t, alpha, beta, dalpha, dbeta, x1_hat1, x1_hat2, x2_hat1, x2_hat2, k1, u1, sigma1,
/// each row from `row(t)`, 0.01 s apart on [0, 10]; x(t_end) from the last row.
RunData constructed_run(const std::function<Eigen::VectorXd(double)>& row, bool diverged = false) {
  RunData r{asmc::app::load_scenario(asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml")),
            {}};
  r.result.recording = asmc::Recording({"t", "alpha", "beta", "dalpha", "dbeta", "x1_hat1",
                                        "x1_hat2", "x2_hat1", "x2_hat2", "k1", "u1", "sigma1"});
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.01 * i;
    Eigen::VectorXd v(12);
    v(0) = t;
    v.tail(11) = row(t);
    r.result.recording.append(v);
  }
  const Eigen::VectorXd last = r.result.recording.last_row();
  r.result.x_final = last.segment(1, 4);
  r.result.t_final = 10;
  r.result.diverged = diverged;
  if (diverged) r.result.message = "non-finite state at t = 7.5";
  return r;
}

/// A tracking run: alpha -> 5 like 5 (1 - exp(-3 t)), estimates off by `est` (x1) and 2 est
/// (x2), k1 = `k(t)`, u1 = `u(t)`, sigma1 = 5 exp(-3 t) (min 1e-3 for t > 4).
RunData tracking_run(const std::function<double(double)>& k, const std::function<double(double)>& u,
                     double est = 0.0, double final_alpha_error = 0.0) {
  return constructed_run([=](double t) {
    Eigen::VectorXd v(11);
    const double a = 5 * (1 - std::exp(-3 * t)) - (t >= 9.995 ? final_alpha_error : 0.0);
    const double da = 15 * std::exp(-3 * t);
    v << a, 0, da, 0, a + est, est, da + 2 * est, 2 * est, k(t), u(t),
        t > 4 ? 1e-3 : 5 * std::exp(-3 * t);
    return v;
  });
}

asmc::app::MeasureValue measure(const std::string& claim_toml,
                                const std::map<std::string, RunData>& runs) {
  const auto doc = asmc::app::TomlDocument::parse(claim_toml, "claim.toml");
  const auto root = doc.root();
  return asmc::app::evaluate_measure(root.string("measure"), root, runs);
}

asmc::app::RunCheck precondition(const std::string& claim_toml,
                                 const std::map<std::string, RunData>& runs) {
  const auto doc = asmc::app::TomlDocument::parse(claim_toml, "claim.toml");
  return asmc::app::check_claim_precondition(doc.root(), runs);
}

double one(double) {
  return 1.0;
}

}  // namespace

TEST_CASE("claims: a run that does not track its target fails the claim's precondition",
          "[apps][claims]") {
  std::map<std::string, RunData> runs;
  runs.emplace("good", tracking_run(one, one));
  runs.emplace("off", tracking_run(one, one, 0.0, 3.8));  // alpha ends 3.8 rad from 5
  runs.emplace("lost", constructed_run(
                           [](double t) {  // diverges, as 5.1.3's Table 2 run
                             Eigen::VectorXd v = Eigen::VectorXd::Zero(11);
                             v(0) = -7.5 * t;
                             return v;
                           },
                           true));
  const std::string claim = "measure = \"final_error\"\n";
  CHECK(precondition(claim + "run = \"good\"", runs).ok);
  const auto off = precondition(claim + "run = \"off\"", runs);
  CHECK_FALSE(off.ok);
  CHECK(off.reason.find("off does not track its target") != std::string::npos);
  CHECK(off.reason.find("3.8") != std::string::npos);
  const auto lost = precondition(claim + "run = \"lost\"", runs);
  CHECK_FALSE(lost.ok);
  CHECK(lost.reason.find("lost diverged: non-finite state") != std::string::npos);
  // a comparison needs both runs to track; run_tracks only `run`; finishes no divergence
  const std::string cmp = "measure = \"chattering_ratio\"\nrun = \"good\"\nother = \"off\"\n";
  CHECK_FALSE(precondition(cmp, runs).ok);
  CHECK(precondition(cmp + "precondition = \"run_tracks\"", runs).ok);
  CHECK(precondition(cmp + "precondition = \"finishes\"", runs).ok);
  CHECK_FALSE(precondition(claim + "run = \"lost\"\nprecondition = \"finishes\"", runs).ok);
  CHECK(precondition(claim + "run = \"lost\"\nprecondition = \"none\"", runs).ok);
  // the default tolerance is min(0.05, 0.1 ||x1(0) - x1*||) = 0.05 here; it can be stated
  runs.emplace("near", tracking_run(one, one, 0.0, 0.06));
  CHECK_FALSE(precondition(claim + "run = \"near\"", runs).ok);
  CHECK(precondition(claim + "run = \"near\"\ntrack_tolerance = 0.1", runs).ok);
  CHECK_THROWS_AS(precondition(claim + "run = \"good\"\nprecondition = \"maybe\"", runs),
                  asmc::InputError);
}

TEST_CASE("claims: 'keeps decreasing' is monotone within a tolerance on the stated interval",
          "[apps][claims]") {
  std::map<std::string, RunData> runs;
  // the case: k1 rises from 5.8 to 10 after 0.3 s, then drops just below k1(0.3)
  runs.emplace("rises", tracking_run(
                            [](double t) {
                              return t < 0.3 ? 8 - t : t < 5 ? 5.8 + 4.2 * (t - 0.3) / 4.7 : 5.7;
                            },
                            one));
  runs.emplace("falls", tracking_run([](double t) { return 2 + 8 * std::exp(-t); }, one));
  const std::string c =
      "measure = \"largest_rise\"\ncolumn = \"k1\"\nt_from = 0.3\nt_to = 10.0\nrun = ";
  const double rise = measure(c + "\"rises\"", runs).value;
  CHECK(rise == Approx(4.2).margin(0.02));  // k1(10) - k1(0.3) < 0 would have passed it
  CHECK(measure(c + "\"falls\"", runs).value == 0.0);
}

TEST_CASE("claims: Fig. 5.7 and 5.9 measures (constant level, chattering about 0, adapting)",
          "[apps][claims]") {
  std::map<std::string, RunData> runs;
  runs.emplace("level", tracking_run(one, [](double t) { return -3 + 0.1 * std::sin(50 * t); }));
  runs.emplace("chatter",
               tracking_run([](double t) { return 2 + std::exp(-t); },
                            [](double t) { return std::cos(100 * M_PI * t) > 0 ? 1.0 : -1.0; }));
  const std::string mr = "measure = \"mean_ratio\"\ncolumn = \"u1\"\nt_from = 3.0\nrun = ";
  CHECK(measure(mr + "\"level\"", runs).value > 0.99);
  CHECK(measure(mr + "\"chatter\"", runs).value < 0.05);
  const std::string rr = "measure = \"relative_range\"\ncolumn = \"k1\"\nrun = ";
  CHECK(measure(rr + "\"level\"", runs).value == 0.0);  // k1 = 1: does not adapt
  CHECK(measure(rr + "\"chatter\"", runs).value == Approx((1 - std::exp(-10.0)) / 3).epsilon(1e-3));
}

TEST_CASE(
    "claims: estimate_error measures ||x_hat - x|| (Figs. 5.5-5.6) and sliding_time says "
    "never (Fig. 5.10)",
    "[apps][claims]") {
  std::map<std::string, RunData> runs;
  runs.emplace("est", tracking_run(one, one, 0.1));
  const std::string c = "measure = \"estimate_error\"\nrun = \"est\"\nt_from = 1.0\n";
  CHECK(measure(c, runs).value == Approx(0.1 * std::sqrt(2.0)).epsilon(1e-9));
  CHECK(measure(c + "which = \"x2\"", runs).value == Approx(0.2 * std::sqrt(2.0)).epsilon(1e-9));
  CHECK_THROWS_AS(measure(c + "which = \"x3\"", runs), asmc::InputError);
  const std::string s = "measure = \"sliding_time\"\nrun = \"est\"\ntolerance = ";
  // sigma1 = 5 exp(-3 t) <= 1e-2 from t = ln(500) / 3 on (1e-3 after 4 s)
  CHECK(measure(s + "1e-2", runs).value == Approx(std::log(500.0) / 3).margin(0.01));
  CHECK(std::isinf(measure(s + "1e-4", runs).value));  // never
}
