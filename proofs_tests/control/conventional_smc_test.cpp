// SPDX-License-Identifier: GPL-3.0-or-later
// Conventional SMC (2.4)/(2.6): the reaching-time bound (2.5) in the fine-step limit, and the
// boundary-layer baseline's ultimate bound.
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/conventional_smc.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

namespace {

Eigen::MatrixXd well_conditioned(int n, const Eigen::VectorXd& entries) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) += 0.3 * entries(i * n + j);
  return g;
}

double first_time_below(const asmc_test::Trace& tr, int n, const Eigen::VectorXd& c,
                        const Eigen::VectorXd& target, double delta) {
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const Eigen::VectorXd x1 = tr.x[i].head(n), x2 = tr.x[i].tail(n);
    if ((x2 + c.cwiseProduct(x1 - target)).norm() <= delta) return tr.t[i];
  }
  return INFINITY;
}

}  // namespace

TEST_CASE("(2.5) conventional SMC reaches sigma = 0 no later than ||sigma(0)|| / rho",
          "[eq2.5][eq2.4][eq2.6][control]") {
  asmc_test::prop_cases("random plant, gain, disturbance and initial state", 25, [] {
    const int n = *rc::gen::inRange(1, 4);
    const Eigen::MatrixXd g = well_conditioned(n, *vector_in(n * n, -1, 1));
    const Eigen::MatrixXd K = asmc_test::matrix_in(n, -2, 2);
    const Eigen::MatrixXd B = asmc_test::matrix_in(n, -2, 2);
    const auto plant = asmc_test::linear_plant(K, B, g);
    const Eigen::VectorXd c = *vector_in(n, 0.5, 2), target = *vector_in(n, -1, 1);
    const double L = *in_range(0, 2), rho = *in_range(0.5, 2);
    Eigen::VectorXd x0 = *vector_in(2 * n, -1, 1);
    const Eigen::VectorXd sigma0 = x0.tail(n) + c.cwiseProduct(x0.head(n) - target);
    RC_PRE(sigma0.norm() > 0.1);
    // A constant disturbance of norm L: along sigma(0) (the worst case, tight for n = 1) or
    // along a random direction.
    const bool worst = *rc::gen::arbitrary<bool>();
    Eigen::VectorXd dir = worst ? Eigen::VectorXd(sigma0) : *vector_in(n, -1, 1);
    RC_PRE(dir.norm() > 1e-3);
    const Eigen::VectorXd xi = L * dir.normalized();

    asmc::SmcConfig cfg{c, target, asmc::SmcGainMode::Bound, 0.0, rho, L};
    const asmc::ConventionalSmcController ctrl(plant, cfg);
    const double bound = asmc::compute_reaching_time_bound<double>(sigma0, rho);
    const double h = 2e-4;
    const auto tr = asmc_test::run_continuous(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(xi); }, x0,
        bound + 0.05, h);
    // Fine-step accounting: RK4 with sign() inside moves sigma by at most ~ (k + L) h per step
    // and component once it chatters, so "sigma = 0" is read as ||sigma|| <= delta.
    const double delta = 4.0 * (rho + 2 * L) * std::sqrt(double(n)) * h;
    const double t_hit = first_time_below(tr, n, c, target, delta);
    RC_ASSERT(t_hit <= bound + 2 * h);
    if (worst && n == 1) RC_ASSERT(t_hit >= (sigma0.norm() - delta) / rho - 2 * h);  // tight
  });
}

TEST_CASE("(2.6) state-norm gain k = ||f + C x2|| + L + rho, nothing cancelled, also meets (2.5)",
          "[eq2.6][eq2.5][control]") {
  asmc_test::prop_cases("random linear plant", 15, [] {
    const int n = *rc::gen::inRange(1, 3);
    const Eigen::MatrixXd g = well_conditioned(n, *vector_in(n * n, -1, 1));
    const Eigen::MatrixXd K = asmc_test::matrix_in(n, -2, 2);
    const Eigen::MatrixXd B = asmc_test::matrix_in(n, -2, 2);
    const auto plant = asmc_test::linear_plant(K, B, g);
    const Eigen::VectorXd c = *vector_in(n, 0.5, 2), target = Eigen::VectorXd::Zero(n);
    const double L = *in_range(0, 1), rho = *in_range(0.5, 2);
    const Eigen::VectorXd x0 = *vector_in(2 * n, -1, 1), d = *vector_in(n, -1, 1);
    const Eigen::VectorXd sigma0 = x0.tail(n) + c.cwiseProduct(x0.head(n));
    RC_PRE(sigma0.norm() > 0.1 && d.norm() > 1e-3);
    const Eigen::VectorXd xi = L * d.normalized();
    asmc::SmcConfig cfg{c, target, asmc::SmcGainMode::StateNorm, 0.0, rho, L};
    const asmc::ConventionalSmcController ctrl(plant, cfg);
    const double bound = asmc::compute_reaching_time_bound<double>(sigma0, rho), h = 2e-4;
    const auto tr = asmc_test::run_continuous(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(xi); }, x0,
        bound + 0.05, h);
    double kmax = 0;
    for (const auto& s : tr.signals) kmax = std::max(kmax, s(n));
    const double delta = 4.0 * (kmax + L) * std::sqrt(double(n)) * h;
    RC_ASSERT(first_time_below(tr, n, c, target, delta) <= bound + 2 * h);
  });
}

TEST_CASE("boundary layer: |sigma_i| settles below phi L / k (no sliding, no switching)",
          "[eq2.4][control][boundary_layer]") {
  asmc_test::prop_cases("double integrator, constant disturbance", 10, [] {
    const int n = *rc::gen::inRange(1, 3);
    const auto plant = asmc_test::linear_plant(
        Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Identity(n, n));
    const double k = *in_range(1, 3), phi = *in_range(0.01, 0.2);
    // |xi_i| <= k/2: the layer is reached at rate >= k/2 from |sigma_i(0)| <= 3, i.e. by 6 s
    const Eigen::VectorXd xi = *vector_in(n, -0.5, 0.5) * k, c = *vector_in(n, 0.5, 2);
    asmc::SmcConfig cfg{c, Eigen::VectorXd::Zero(n), asmc::SmcGainMode::Fixed, k, 1.0, 0.0, phi};
    const asmc::ConventionalSmcController ctrl(plant, cfg);
    const auto tr = asmc_test::run_continuous(
        plant, ctrl, [&](const auto&, const auto&, double) { return asmc::VecN<double>(xi); },
        *vector_in(2 * n, -1, 1), 8.0, 1e-3);
    const Eigen::VectorXd sigma_end = tr.signals.back().head(n);
    for (int i = 0; i < n; ++i)
      RC_ASSERT(std::abs(sigma_end(i)) <= phi * std::abs(xi(i)) / k + 1e-6);
    // inside the layer the control is continuous: it never jumps by more than O(h) per step
    for (std::size_t j = tr.u.size() - 1000; j < tr.u.size(); ++j)
      RC_ASSERT((tr.u[j] - tr.u[j - 1]).norm() <= 0.01 * k);
  });
}
