// SPDX-License-Identifier: GPL-3.0-or-later
// Explicit vs implicit (Acary-Brogliato) discretization of the switching term.
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/switching.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

TEST_CASE("implicit switching reaches sigma = 0 exactly in finitely many steps, explicit chatters",
          "[eq2.4][control][implicit]") {
  rc::prop("sampled sigma-dynamics sigma+ = sigma - h k s", [] {
    const int n = *rc::gen::inRange(1, 4);
    const double h = *in_range(1e-4, 1e-2), k = *in_range(0.5, 5), hk = h * k;
    // sigma(0)/(h k) = m + phi with phi away from integers (so explicit never lands on 0)
    asmc::VecN<double> sigma0(n);
    int m_max = 0;
    for (int i = 0; i < n; ++i) {
      const int m = *rc::gen::inRange(1, 60);
      m_max = std::max(m_max, m);
      sigma0(i) = (*rc::gen::arbitrary<bool>() ? 1 : -1) * hk * (m + *in_range(0.1, 0.9));
    }
    const asmc::VecN<double> zero = asmc::VecN<double>::Zero(n);
    asmc::VecN<double> si = sigma0, se = sigma0;
    const int steps = m_max + 40;
    int explicit_flips = 0;
    asmc::VecN<double> last_se = se;
    for (int j = 0; j < steps; ++j) {
      const auto s_impl = asmc::compute_implicit_switching<double>(si, hk);
      const auto s_expl = asmc::compute_explicit_switching<double>(se);
      si = asmc::step_sampled_sigma<double>(si, zero, s_impl, h, k);
      last_se = se;
      se = asmc::step_sampled_sigma<double>(se, zero, s_expl, h, k);
      if (j > m_max + 1) {
        RC_ASSERT(si.cwiseAbs().maxCoeff() <= 1e-15 * hk);  // zero up to one rounding, and stays
        for (int i = 0; i < n; ++i) explicit_flips += (se(i) > 0) != (last_se(i) > 0);
        RC_ASSERT(se.cwiseAbs().minCoeff() > 0.05 * hk);  // never lands on 0
        RC_ASSERT(se.cwiseAbs().maxCoeff() <= hk);        // chatter band of width h k
      }
    }
    RC_ASSERT(explicit_flips == n * (steps - m_max - 2));  // a sign flip every step
  });
}

// On the real sampled plant (ZOH over [t_k, t_k + h)) the implicit law cancels sigma to first
// order: sigma_{k+1} = c u_k h^2 / 2 = O(h^2) and the control stops switching; the explicit law
// keeps an O(h k) zigzag with a switch at every sample.
TEST_CASE(
    "sampled SMC on a double integrator: implicit stops switching, explicit switches every sample",
    "[eq2.4][control][implicit][sampled]") {
  const auto plant = asmc_test::linear_plant(
      Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Identity(1, 1));
  const double h = 1e-2, k = 1.0;
  auto run = [&](asmc::Discretization d) {
    asmc::SmcConfig cfg{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1),
                        asmc::SmcGainMode::Fixed, k};
    cfg.discretization = d;
    const asmc::ConventionalSmcController ctrl(plant, cfg);
    return asmc_test::run_sampled(plant, ctrl, asmc_test::no_disturbance, Eigen::Vector2d(1.0, 0.0),
                                  4.0, h);
  };
  const auto impl = run(asmc::Discretization::Implicit), expl = run(asmc::Discretization::Explicit);
  // u = -(c x2 + k s): the switching value s = -(u + x2) (c = 1, g = 1)
  auto switching = [](const asmc_test::Trace& tr, std::size_t j) {
    return -(tr.u[j](0) + tr.x[j](1));
  };
  int flips_impl = 0, flips_expl = 0;
  const std::size_t from = impl.t.size() - 100;
  for (std::size_t j = from; j < impl.t.size(); ++j) {
    flips_impl += (switching(impl, j) > 0) != (switching(impl, j - 1) > 0) &&
                  std::abs(switching(impl, j)) >= 1 - 1e-12;
    flips_expl += (switching(expl, j) > 0) != (switching(expl, j - 1) > 0);
  }
  CHECK(flips_impl == 0);
  CHECK(flips_expl == 100);
  double impl_max = 0, expl_max = 0;
  for (std::size_t j = from; j < impl.t.size(); ++j) {
    impl_max = std::max(impl_max, std::abs(impl.signals[j](0)));
    expl_max = std::max(expl_max, std::abs(expl.signals[j](0)));
  }
  CHECK(impl_max <= h * h);
  CHECK(expl_max >= 0.1 * h * k);
}
