// SPDX-License-Identifier: GPL-3.0-or-later
// Chattering and performance metrics on signals whose values are known in closed form.
#include <cmath>
#include <cstdint>
#include <random>

#include "asmc/common/errors.hpp"
#include "asmc/control/metrics.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;

namespace {
Eigen::VectorXd grid(double T, double dt) {
  return Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(std::llround(T / dt)) + 1, 0.0, T);
}
}  // namespace

TEST_CASE("metrics: square wave switches 2 f0 times per second, total variation 4 A f0",
          "[control][metrics]") {
  rc::prop("square wave of amplitude A, frequency f0", [] {
    const double f0 = *in_range(2, 40), A = *in_range(0.1, 5), dt = 1e-4;
    const Eigen::VectorXd t = grid(2.0, dt);
    Eigen::MatrixXd u(t.size(), 1), sigma = Eigen::MatrixXd::Zero(t.size(), 1);
    for (Eigen::Index j = 0; j < t.size(); ++j)
      u(j, 0) = A * (std::sin(2 * M_PI * f0 * t(j) + 0.3) >= 0 ? 1 : -1);
    asmc::MetricsOptions o;
    o.sampling_period = dt;
    o.window_start = 0.0;
    const auto m = asmc::compute_metrics(t, u, sigma, o);
    RC_ASSERT(std::abs(m.switches_per_second - 2 * f0) <= 1.0 / 2.0 + 1e-9);  // +-1 switch in 2 s
    RC_ASSERT(std::abs(m.total_variation_per_second - 4 * A * f0) <= 2 * A / 2.0 + 1e-9);
    RC_ASSERT(m.peak_u == A);
    RC_ASSERT(std::abs(m.energy - A * A * 2.0) <= 1e-3 * A * A * 2.0);
  });
}

TEST_CASE("metrics: high-frequency RMS sees a sinusoid above the cutoff and not one below",
          "[control][metrics]") {
  rc::prop("A sin(2 pi f t) + B sin(2 pi f_low t)", [] {
    const double h = 1e-3, dt = 1e-4;  // cutoff = 0.1 / h = 100 Hz
    const double A = *in_range(0.1, 2), B = *in_range(0.1, 2);
    const int cycles_hi = *rc::gen::inRange(150, 400), cycles_lo = *rc::gen::inRange(1, 50);
    const double T = 1.0;  // integer cycles over the window: no leakage
    const Eigen::VectorXd t = grid(T, dt);
    Eigen::MatrixXd u(t.size(), 1), sigma = Eigen::MatrixXd::Zero(t.size(), 1);
    for (Eigen::Index j = 0; j < t.size(); ++j)
      u(j, 0) =
          A * std::sin(2 * M_PI * cycles_hi * t(j)) + B * std::sin(2 * M_PI * cycles_lo * t(j));
    asmc::MetricsOptions o;
    o.sampling_period = h;
    o.window_start = 0.0;
    const auto m = asmc::compute_metrics(t, u, sigma, o);
    RC_ASSERT(m.cutoff_frequency == Approx(100.0));
    RC_ASSERT(std::abs(m.high_frequency_rms - A / std::sqrt(2.0)) <= 0.01 * A + 1e-3 * B);
  });
}

TEST_CASE("metrics: with no cutoff the high-frequency RMS is the RMS (Parseval), any length",
          "[control][metrics]") {
  // f_c = 0 keeps every DFT bin, so by Parseval sum_k |X_k|^2 = M sum_j x_j^2 and the
  // high-frequency RMS equals the plain RMS of u: pins the half-spectrum weights (k = 0 and, for
  // even M, k = M/2 once; the others twice) for odd, even and prime lengths.
  rc::prop("random samples, random length", [] {
    const int M = *rc::gen::inRange(8, 20000);
    std::mt19937 random(*rc::gen::arbitrary<std::uint32_t>());
    std::uniform_real_distribution<double> sample(-3.0, 3.0);
    const double dt = std::ldexp(1.0, -10);  // exact grid: the resampling is the identity
    Eigen::VectorXd t(M);
    Eigen::MatrixXd u(M, 1), sigma = Eigen::MatrixXd::Zero(M, 1);
    for (int j = 0; j < M; ++j) {
      t(j) = j * dt;
      u(j, 0) = sample(random);
    }
    asmc::MetricsOptions o;
    o.sampling_period = dt;
    o.cutoff_fraction = 0.0;
    o.window_start = 0.0;
    const auto m = asmc::compute_metrics(t, u, sigma, o);
    const double rms = std::sqrt(u.squaredNorm() / M);
    RC_ASSERT(std::abs(m.high_frequency_rms - rms) <= 1e-9 * rms);
  });
}

TEST_CASE("metrics: reaching time, settling time, sliding accuracy", "[control][metrics]") {
  const double dt = 1e-3;
  const Eigen::VectorXd t = grid(3.0, dt);
  Eigen::MatrixXd u = Eigen::MatrixXd::Ones(t.size(), 2), sigma(t.size(), 1), e(t.size(), 1);
  for (Eigen::Index j = 0; j < t.size(); ++j) {
    sigma(j, 0) = t(j) < 1.0 ? 1.0 - t(j) : 0.01 * std::sin(200 * M_PI * t(j));  // RMS 0.01/sqrt2
    e(j, 0) = std::exp(-2.0 * t(j));
  }
  asmc::MetricsOptions o;
  o.sampling_period = dt;
  o.sigma_tolerance = 0.05;
  const auto m = asmc::compute_metrics(t, u, sigma, o, e);
  CHECK(m.reached);
  CHECK(m.reaching_time == Approx(0.95).margin(dt));
  CHECK(m.window_start == Approx(1.05).margin(dt));
  CHECK(m.sigma_rms == Approx(0.01 / std::sqrt(2.0)).epsilon(0.02));
  CHECK(m.settling_time == Approx(std::log(50.0) / 2.0).margin(dt));  // e^{-2t} <= 0.02
  CHECK(m.switches_per_second == 0.0);
  CHECK(m.energy == Approx(2.0 * 3.0));
  CHECK_THROWS_AS(asmc::compute_metrics(t, u.topRows(5), sigma, o), asmc::InputError);
  o.sampling_period = 0;
  CHECK_THROWS_AS(asmc::compute_metrics(t, u, sigma, o), asmc::InputError);
}
