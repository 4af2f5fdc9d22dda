// SPDX-License-Identifier: GPL-3.0-or-later
// Baselines and the near-singularity claim of 5.2.1: the regularized law's control stays
// below ||k s + C d2 + f|| / (2 eps) however close g is to singular, the inverse-based
// conventional law's does not; the single-neuron PID output is bounded by K max|q|.
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/pid.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

TEST_CASE(
    "(2.23) near singularity: ||u_reg|| <= ||k s + known|| / (2 eps) while u_smc ~ 1/sigma_min",
    "[eq2.23][control][singularity]") {
  rc::prop("g = diag(1, ..., sigma_min)", [] {
    const int n = *rc::gen::inRange(2, 7);
    const double smin = std::pow(10.0, *in_range(-8, -3)), eps = std::pow(10.0, *in_range(-3, -1));
    Eigen::MatrixXd g = Eigen::MatrixXd::Identity(n, n);
    g(n - 1, n - 1) = smin;
    const auto plant =
        asmc_test::linear_plant(Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), g);
    const Eigen::VectorXd c = Eigen::VectorXd::Ones(n), t = Eigen::VectorXd::Zero(n);
    asmc::RegularizedConfig rc_cfg{c, t, 1.0, 1.0, 1e12, asmc::constant_epsilon(eps)};
    const asmc::RegularizedSmcController reg(plant, rc_cfg);
    const asmc::ConventionalSmcController smc(
        plant, asmc::SmcConfig{c, t, asmc::SmcGainMode::Bound, 1.0, 1.0, 1.0});
    Eigen::VectorXd x = *vector_in(2 * n, -1, 1);
    RC_PRE(std::abs(x(2 * n - 1) + x(n - 1)) > 1e-3);  // sigma_n away from 0
    const asmc::Measurement m{0.0, x};
    Eigen::VectorXd u_reg, u_smc, dz;
    reg.evaluate(m, {}, u_reg, dz);
    smc.evaluate(m, {}, u_smc, dz);
    const Eigen::VectorXd sig = reg.signals(m, {});
    const double k = sig(n);
    const Eigen::VectorXd known = c.cwiseProduct(x.tail(n));  // f = 0 here
    asmc::VecN<double> sigma = sig.head(n);
    const Eigen::VectorXd w = k * Eigen::VectorXd(asmc::compute_sign(sigma)) + known;
    RC_ASSERT(u_reg.norm() <= w.norm() / (2 * eps) * (1 + 1e-9));
    RC_ASSERT(u_smc.norm() >= 0.5 / smin);  // the inverse explodes: |u_n| >= k / sigma_min - ...
  });
}

TEST_CASE("single-neuron adaptive PID: |u_i| <= K max_j |q_ij| whatever the weights",
          "[control][pid][adaptive_pid]") {
  rc::prop("random weights and inputs", [] {
    const double K = *in_range(0.1, 100);
    const Eigen::Vector3d w = *vector_in(3, -10, 10), q = *vector_in(3, -5, 5),
                          eta = *vector_in(3, 0, 1);
    RC_PRE(w.cwiseAbs().sum() > 1e-9);
    Eigen::Vector3d dw;
    const double e = *in_range(-2, 2);
    const double u = asmc::compute_neuron_pid<double>(K, eta, w, q, e, dw);
    RC_ASSERT(std::abs(u) <= K * q.cwiseAbs().maxCoeff() * (1 + 1e-12));
    for (int j = 0; j < 3; ++j)
      RC_ASSERT(std::abs(dw(j) - eta(j) * e * u * q(j)) <=
                1e-12 * std::abs(eta(j) * e * u * q(j)));  // Hebb
  });
}

TEST_CASE("PID and adaptive PID bring a damped oscillator to the target", "[control][pid]") {
  const auto plant =
      asmc_test::linear_plant(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1),
                              Eigen::MatrixXd::Identity(1, 1));
  const asmc_test::Xi none = asmc_test::no_disturbance;
  const Eigen::VectorXd target = Eigen::VectorXd::Constant(1, 1.0);
  const asmc::PidController pid(plant, asmc::PidConfig{{},
                                                       Eigen::VectorXd::Constant(1, 20),
                                                       Eigen::VectorXd::Constant(1, 5),
                                                       Eigen::VectorXd::Constant(1, 8),
                                                       target});
  const auto a = asmc_test::run_continuous(plant, pid, none, Eigen::Vector2d(0, 0), 10.0, 1e-3);
  CHECK(std::abs(a.x.back()(0) - 1.0) < 1e-2);
  asmc::AdaptivePidConfig ac;
  ac.x1_target = target;
  ac.K = 20;
  const asmc::AdaptivePidController apid(plant, ac);
  const auto b = asmc_test::run_continuous(plant, apid, none, Eigen::Vector2d(0, 0), 20.0, 1e-3);
  CHECK(std::abs(b.x.back()(0) - 1.0) < 2e-2);
}
