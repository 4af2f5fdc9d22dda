// SPDX-License-Identifier: GPL-3.0-or-later
// Equivalent-control gain adaptation (2.17)-(2.18): k(t) in [mu, k_plus], and in sliding k
// settles near ||h|| / varrho (h the part the switching term must cancel, here xi).
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/equivalent_adaptation.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

TEST_CASE("(2.17) projected gain rate never points out of [mu, k_plus]", "[eq2.17][control]") {
  rc::prop("rate at and beyond the bounds", [] {
    const double mu = *in_range(0.01, 1), kp = mu + *in_range(0.1, 10);
    const asmc::EquivalentAdaptationParams<double> p{*in_range(0.1, 5), mu, kp, 0.9, 0.01};
    const double theta = *in_range(-1, 1);
    RC_ASSERT(asmc::compute_gain_rate(p, kp, std::abs(theta) + 1e-3) == 0.0);
    RC_ASSERT(asmc::compute_gain_rate(p, kp + 1.0, std::abs(theta) + 1e-3) == 0.0);
    RC_ASSERT(asmc::compute_gain_rate(p, mu, -std::abs(theta) - 1e-3) == 0.0);
    RC_ASSERT(asmc::compute_gain_rate(p, kp, -std::abs(theta) - 1e-3) < 0.0);
    RC_ASSERT(asmc::compute_gain_rate(p, mu, std::abs(theta) + 1e-3) > 0.0);
    const double k = mu + (kp - mu) * *in_range(0.01, 0.99);
    RC_ASSERT(asmc::compute_gain_rate(p, k, theta) == p.gamma0 * k * asmc::sign(theta));
  });
}

TEST_CASE("(2.17)-(2.18) adaptive gain stays in [mu, k_plus] and settles near ||h|| / varrho",
          "[eq2.17][eq2.18][control]") {
  asmc_test::prop_cases("per-component gains, constant disturbance, continuous RK4", 12, [] {
    const int n = *rc::gen::inRange(1, 3);
    const auto plant = asmc_test::linear_plant(
        Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Identity(n, n));
    Eigen::VectorXd d = *vector_in(n, 0.5, 3);
    for (int i = 0; i < n; ++i)
      if (*rc::gen::arbitrary<bool>()) d(i) = -d(i);
    asmc::EquivalentAdaptiveConfig cfg;
    cfg.c = *vector_in(n, 0.5, 2);
    cfg.x1_target = Eigen::VectorXd::Zero(n);
    cfg.gamma0 = *in_range(1, 3);
    cfg.varrho = *in_range(0.5, 0.95);
    cfg.tau = *in_range(0.005, 0.02);
    cfg.k_min = Eigen::VectorXd::Constant(n, 0.1);
    cfg.k_max = Eigen::VectorXd::Constant(n, 10.0);
    cfg.k0 = *vector_in(n, 0.1, 10);
    const asmc::EquivalentAdaptiveSmcController ctrl(plant, cfg);
    const auto tr = asmc_test::run_continuous(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(d); },
        *vector_in(2 * n, -1, 1), 8.0, 1e-4);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    int count = 0;
    for (std::size_t j = 0; j < tr.t.size(); ++j) {
      const Eigen::VectorXd k = tr.signals[j].segment(n, n);
      RC_ASSERT((k.array() >= cfg.k_min.array()).all());
      RC_ASSERT((k.array() <= cfg.k_max.array()).all());
      if (tr.t[j] >= 6.0) {
        mean += k;
        ++count;
      }
    }
    mean /= count;
    for (int i = 0; i < n; ++i) {
      const double target = std::abs(d(i)) / cfg.varrho;
      RC_ASSERT(std::abs(mean(i) - target) <= 0.05 * target);
    }
  });
}

TEST_CASE("(2.17) sampled mode: the gain state itself stays in [mu, k_plus]",
          "[eq2.17][control][sampled]") {
  asmc_test::prop_cases("norm-mode gain, explicit and implicit switching", 10, [] {
    const int n = 2;
    const auto plant = asmc_test::linear_plant(
        Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Identity(n, n));
    const Eigen::VectorXd d = *vector_in(n, -2, 2);
    asmc::EquivalentAdaptiveConfig cfg;
    cfg.c = Eigen::VectorXd::Ones(n);
    cfg.x1_target = Eigen::VectorXd::Zero(n);
    cfg.per_component = false;
    cfg.gamma0 = *in_range(1, 20);
    cfg.k_min = Eigen::VectorXd::Constant(1, 0.5);
    cfg.k_max = Eigen::VectorXd::Constant(1, 3.0);
    cfg.k0 = Eigen::VectorXd::Constant(1, *in_range(0.5, 3));
    cfg.discretization = *rc::gen::arbitrary<bool>() ? asmc::Discretization::Implicit
                                                     : asmc::Discretization::Explicit;
    const asmc::EquivalentAdaptiveSmcController ctrl(plant, cfg);
    const auto tr = asmc_test::run_sampled(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(d); },
        *vector_in(2 * n, -1, 1), 3.0, 1e-3, 2);
    for (const auto& z : tr.z) RC_ASSERT(z(0) >= 0.5 && z(0) <= 3.0);
  });
}
