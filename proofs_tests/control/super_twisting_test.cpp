// SPDX-License-Identifier: GPL-3.0-or-later
// Adaptive SMC with the super-twisting observer (3.10)-(3.13): sqrt(V) enters the mu-zone of
// (3.17) by t_f = 2 sqrt(W(0)) / gamma (3.27) while ||e2|| <= e2+ (3.18).
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/super_twisting.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

TEST_CASE("(3.15)/(3.27) observer-controller error enters the mu-zone by t_f",
          "[eq3.15][eq3.17][eq3.27][control]") {
  asmc_test::prop_cases("random weights, gains, linear plant, constant disturbance", 10, [] {
    const int n = *rc::gen::inRange(1, 3);
    const Eigen::MatrixXd K = asmc_test::matrix_in(n, -1, 1);
    const Eigen::MatrixXd B = asmc_test::matrix_in(n, -1, 1);
    const Eigen::MatrixXd g = Eigen::VectorXd(*vector_in(n, 0.5, 2)).asDiagonal();
    const auto plant = asmc_test::linear_plant(K, B, g);
    const Eigen::VectorXd xi = *vector_in(n, -1, 1);
    asmc::SuperTwistingParams<double> p;
    const Eigen::VectorXd w = *vector_in(3, 0.2, 1);
    p.p0 = w(0) / w.sum();
    p.p1 = w(1) / w.sum();
    p.p2 = w(2) / w.sum();
    p.c = *vector_in(n, 0.5, 2);
    p.x1_target = Eigen::VectorXd::Zero(n);  // set below, once mu is known
    p.alpha = *in_range(4, 10);  // above the e2-drift bound: the super-twisting converges
    p.gamma = *in_range(5, 20);
    p.rho = std::sqrt(p.p0 / 2) * *in_range(1, 2);
    p.eps = *in_range(0.2, 1);
    // ||F_e|| = ||-K e1 - B e2 + xi|| <= sqrt(2 L_f)(||e1|| + ||e2||) + sqrt(2) xi+
    const double lip = std::max(K.operatorNorm(), B.operatorNorm());
    p.L_f = lip * lip / 2;
    p.xi_plus = xi.norm() / std::sqrt(2.0);
    const Eigen::VectorXd x0 = *vector_in(2 * n, -1, 1);
    p.e2_plus = 3.0 * std::max(1.0, x0.tail(n).norm());
    asmc::ObserverSmcConfig cfg{p, x0.head(n), Eigen::VectorXd::Zero(n)};  // x2_hat(0) = 0
    // The target is placed so that sqrt(V(0)) >= sqrt(p0/2) ||sigma(0)|| = factor * mu: the
    // run starts outside the zone and the claim is not vacuous.
    const double mu = asmc::compute_mu_zone(p, n), factor = *in_range(1.2, 2);
    const double shift = factor * mu / (std::sqrt(p.p0 / 2) * p.c.norm());
    cfg.params.x1_target = p.x1_target = x0.head(n) - Eigen::VectorXd::Constant(n, shift);
    const asmc::ObserverSmcController ctrl(plant, cfg);
    RC_ASSERT(ctrl.law().mu_zone() == mu);
    auto storage = [&](const asmc_test::Trace& tr, std::size_t j) {
      const asmc::VecN<double> sig = tr.signals[j].head(n);
      const asmc::VecN<double> e1 = tr.x[j].head(n) - tr.z[j].head(n);
      const asmc::VecN<double> e2 = tr.x[j].tail(n) - tr.z[j].tail(n);
      return asmc::compute_storage(p, sig, e1, e2);
    };
    const Eigen::VectorXd z0 = ctrl.initial_state();
    const asmc::VecN<double> sig0 =
        asmc::compute_sigma<double>(z0.head(n), z0.tail(n), p.c, p.x1_target);
    const double V0 = asmc::compute_storage<double>(p, sig0, asmc::VecN<double>::Zero(n),
                                                    asmc::VecN<double>(x0.tail(n)));
    const double W0 = asmc::compute_zone_distance(V0, mu);
    const double tf = asmc::compute_zone_time(W0, p.gamma);
    const auto tr = asmc_test::run_continuous(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(xi); }, x0,
        tf + 1.0, 1e-4);
    double e2_sup = 0;
    for (std::size_t j = 0; j < tr.t.size(); ++j)
      e2_sup = std::max(e2_sup, (tr.x[j].tail(n) - tr.z[j].tail(n)).norm());
    RC_PRE(e2_sup <= p.e2_plus);  // (3.18): the theorem's standing assumption
    for (std::size_t j = 0; j < tr.t.size(); ++j)
      if (tr.t[j] >= tf) RC_ASSERT(std::sqrt(storage(tr, j)) <= mu * (1 + 1e-6));
    RC_ASSERT(std::sqrt(storage(tr, 0)) > mu);  // it started outside: the claim is not vacuous
  });
}

TEST_CASE("(3.13) adaptive lambda: capped at ||e1|| < eps^2, and (3.12) gain dominates kappa",
          "[eq3.12][eq3.13][control]") {
  rc::prop("lambda and k", [] {
    asmc::SuperTwistingParams<double> p;
    p.p0 = 0.2;
    p.p1 = *in_range(0.05, 0.7);
    p.p2 = 1 - p.p0 - p.p1;
    p.gamma = *in_range(1.5, 100);
    p.eps = *in_range(0.1, 1);
    p.e2_plus = *in_range(0, 40);
    p.L_f = 20;
    p.alpha = 50;
    p.xi_plus = 10;
    p.rho = std::sqrt(p.p0 / 2);
    const double num = asmc::compute_eta1(p) + std::sqrt(p.p1 / 2);
    asmc::VecN<double> e1(2);
    e1 << *in_range(-1, 1), *in_range(-1, 1);
    const double lam = asmc::compute_observer_lambda(p, e1);
    const double r = std::sqrt(e1.norm());
    // lambda p1 sqrt(||e1||) = eta1 + sqrt(p1/2) outside the eps-ball, below it inside
    if (r >= p.eps)
      RC_ASSERT(std::abs(lam * p.p1 * r - num) <= 1e-9 * num);
    else
      RC_ASSERT(lam * p.p1 * r <= num * (1 + 1e-12));
    RC_ASSERT(lam <= num / (p.p1 * p.eps) * (1 + 1e-12));
    const double kappa = *in_range(0, 100);
    const double k = asmc::compute_observer_smc_gain(p, kappa);
    RC_ASSERT(std::abs(-k * p.p0 + p.p0 * kappa + p.gamma * std::sqrt(p.p0 / 2) + p.rho) <=
              1e-9 * (1 + k));
    p.seed_gain = true;
    RC_ASSERT(asmc::compute_observer_smc_gain(p, kappa) >=
              k);  // the seed's form is larger (p0 < 1)
  });
}
