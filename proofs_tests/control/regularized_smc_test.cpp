// SPDX-License-Identifier: GPL-3.0-or-later
// Regularized SMC (2.23)-(2.26): the algebra of (2.24)-(2.25) and the Lyapunov decrease that
// the gain of (2.26) (with sqrt(n), not 6) guarantees, for random near-singular g.
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/control/switching.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

namespace {

/// g = U diag(s) V^T with singular values in [s_min, 1]: as near-singular as asked.
rc::Gen<Eigen::MatrixXd> near_singular(int n) {
  return rc::gen::exec([n] {
    const Eigen::MatrixXd A = asmc_test::matrix_in(n, -1, 1);
    const Eigen::MatrixXd Bm = asmc_test::matrix_in(n, -1, 1);
    const Eigen::MatrixXd U = A.householderQr().householderQ(),
                          V = Bm.householderQr().householderQ();
    Eigen::VectorXd s = *vector_in(n, 0, 1);
    s(0) = std::pow(10.0, *in_range(-4, 0));  // smallest one spans four decades
    return Eigen::MatrixXd(U * s.asDiagonal() * V.transpose());
  });
}

}  // namespace

TEST_CASE("(2.24)-(2.25) g g^T (g g^T + eps I)^-1 = I - Xi(eps) and ||Xi(eps)|| <= m(eps)",
          "[eq2.24][eq2.25][control]") {
  rc::prop("random near-singular g, eps", [] {
    const int n = *rc::gen::inRange(1, 7);
    const Eigen::MatrixXd g = *near_singular(n);
    const double e = std::pow(10.0, *in_range(-6, 0));
    const Eigen::MatrixXd G = g * g.transpose(), I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd lhs = G * (G + e * I).inverse();
    const auto sp = asmc::compute_gram_spectrum(g);
    const Eigen::MatrixXd Xi = asmc::compute_xi_matrix(sp, e);
    RC_ASSERT((lhs - (I - Xi)).norm() <= 1e-9);
    const double xi_norm = Eigen::JacobiSVD<Eigen::MatrixXd>(Xi).singularValues()(0);
    const double m = asmc::compute_m_eps(sp, e);
    RC_ASSERT(xi_norm <= m + 1e-12);
    RC_ASSERT(xi_norm >= m - 1e-9);  // the bound is attained: m(eps) is the exact norm
    // m(eps) from the smallest singular value of g directly
    const double smin = Eigen::JacobiSVD<Eigen::MatrixXd>(g).singularValues()(n - 1);
    RC_ASSERT(std::abs(m - e / (smin * smin + e)) <= 1e-9);
  });
}

TEST_CASE(
    "(2.26) with the gain k = (m ||C d2 + f|| + xi+ + rho) / (1 - sqrt(n) m): V' <= -rho ||sigma||",
    "[eq2.26][eq2.23][control]") {
  rc::prop("random g, sigma, known part and disturbance", [] {
    const int n = *rc::gen::inRange(1, 7);
    const Eigen::MatrixXd g = *near_singular(n);
    const auto sp = asmc::compute_gram_spectrum(g);
    const double eps = std::pow(10.0, *in_range(-4, -1)), e = eps * eps;
    const double m = asmc::compute_m_eps(sp, e);
    RC_PRE(std::sqrt(double(n)) * m < 0.95);
    const Eigen::VectorXd sigma = *vector_in(n, -1, 1), known = *vector_in(n, -5, 5);
    RC_PRE(sigma.norm() > 1e-6);
    const double xi_plus = *in_range(0, 3), rho = *in_range(0.1, 2);
    Eigen::VectorXd xi = *vector_in(n, -1, 1);
    if (xi.norm() > 0) xi *= xi_plus * *in_range(0, 1) / xi.norm();
    const double k = asmc::compute_regularized_gain(m, known.norm(), xi_plus, rho, n);
    const asmc::VecN<double> s = asmc::compute_sign(asmc::VecN<double>(sigma));
    const Eigen::VectorXd u = asmc::compute_regularized_smc<double>(g, e, k, s, known);
    const Eigen::VectorXd sigma_dot = known + g * u + xi;  // sigma' = C d2 + f + g u + xi
    RC_ASSERT(sigma.dot(sigma_dot) <= -rho * sigma.norm() + 1e-9 * (1 + k));
  });
}

TEST_CASE("(2.23) the regularized law is the same template for double and AutoDiff",
          "[eq2.23][control][autodiff]") {
  // d u / d known = -g^T (g g^T + e I)^-1, checked by AutoDiff against the closed form.
  const int n = 3;
  Eigen::MatrixXd g(n, n);
  g << 1, 0.2, 0, 0, 1e-2, 0.1, 0.3, 0, 0.5;
  const double e = 1e-3;
  const Eigen::VectorXd known0(Eigen::Vector3d(0.3, -1.0, 2.0));
  using AD = asmc::AutoDiff;
  const auto known = asmc::make_independent(known0);
  const asmc::MatN<AD> gad = g.cast<AD>();
  asmc::VecN<AD> s(n);
  for (int i = 0; i < n; ++i) s(i) = AD(i == 1 ? -1.0 : 1.0);
  const asmc::VecN<AD> u =
      asmc::compute_regularized_smc<AD>(gad, AD(e), AD(2.0), s, asmc::VecN<AD>(known));
  const Eigen::MatrixXd J = asmc::jacobian_of(Eigen::Matrix<AD, Eigen::Dynamic, 1>(u), n);
  const Eigen::MatrixXd expected =
      -g.transpose() * (g * g.transpose() + e * Eigen::MatrixXd::Identity(n, n)).inverse();
  CHECK((J - expected).norm() <= 1e-9 * expected.norm());
  const Eigen::VectorXd ud = asmc::compute_regularized_smc<double>(
      g, e, 2.0, s.unaryExpr([](const AD& a) { return a.value(); }), known0);
  for (int i = 0; i < n; ++i) CHECK(u(i).value() == Approx(ud(i)).epsilon(1e-12));
}

TEST_CASE("(2.23)-(2.25) implicit switching through W = h k (I - Xi): s in Sign(sigma_tilde - W s)",
          "[eq2.23][eq2.25][control][implicit]") {
  rc::prop("random near-singular g, eps, h k, sigma_tilde", [] {
    const int n = *rc::gen::inRange(1, 7);
    const Eigen::MatrixXd g = *near_singular(n);
    const double e = std::pow(10.0, *in_range(-6, -1)), hk = *in_range(1e-4, 1e-1);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd W = hk * (I - asmc::compute_xi_matrix(asmc::compute_gram_spectrum(g), e));
    const Eigen::VectorXd b = *vector_in(n, -3 * hk, 3 * hk);
    const auto r = asmc::compute_implicit_switching_coupled(b, W);
    const Eigen::VectorXd y = b - W * r.s;  // sigma_{j+1}
    const double tol = 1e-10 * (b.cwiseAbs().maxCoeff() + hk);
    for (int i = 0; i < n; ++i) {
      RC_ASSERT(std::abs(r.s(i)) <= 1.0);
      if (std::abs(r.s(i)) < 1.0) RC_ASSERT(std::abs(y(i)) <= tol);  // on the surface
      if (r.s(i) == 1.0) RC_ASSERT(y(i) >= -tol);                    // s_i in Sign(y_i)
      if (r.s(i) == -1.0) RC_ASSERT(y(i) <= tol);
    }
    // Where the unconstrained step W^{-1} b is admissible, sigma lands exactly on 0.
    const Eigen::VectorXd s_free = W.ldlt().solve(b);
    if (s_free.cwiseAbs().maxCoeff() < 1.0 - 1e-9) RC_ASSERT(y.norm() <= tol);
  });
}

TEST_CASE("implicit switching with a diagonal W is the componentwise sat() of switching.hpp",
          "[eq2.4][control][implicit]") {
  rc::prop("random diagonal W and sigma_tilde", [] {
    const int n = *rc::gen::inRange(1, 7);
    const Eigen::VectorXd hk = *vector_in(n, 1e-3, 1), b = *vector_in(n, -2, 2);
    const auto coupled = asmc::compute_implicit_switching_coupled(b, hk.asDiagonal());
    const auto sat = asmc::compute_implicit_switching<double>(b, hk);
    RC_ASSERT((coupled.s - sat).cwiseAbs().maxCoeff() <= 1e-14);
  });
}

// A near-singular constant input matrix (smallest singular value 1e-2, eps = 5e-3: m = 0.2, so Xi
// is far from 0): the implicit regularized law with the coupled W lands sigma on 0 and stops
// switching; the explicit one keeps switching at the sampling rate.
TEST_CASE("sampled regularized SMC near singularity: implicit (with Xi) stops switching",
          "[eq2.23][eq2.25][control][implicit][sampled]") {
  Eigen::Matrix2d g;
  g << 1.0, 0.0, 0.0, 1e-2;
  const auto plant = asmc_test::linear_plant(Eigen::MatrixXd::Zero(2, 2),
                                             Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd(g));
  const double h = 1e-3;
  auto run = [&](asmc::Discretization d) {
    asmc::RegularizedConfig cfg;
    cfg.c = Eigen::Vector2d(1.0, 1.0);
    cfg.x1_target = Eigen::Vector2d::Zero();
    cfg.xi_plus = 0.0;
    cfg.rho = 0.5;
    cfg.epsilon = asmc::constant_epsilon(5e-3);
    cfg.discretization = d;
    const asmc::RegularizedSmcController ctrl(plant, cfg);
    return asmc_test::run_sampled(plant, ctrl, asmc_test::no_disturbance,
                                  Eigen::Vector4d(0.2, -0.1, 0.0, 0.0), 3.0, h);
  };
  const auto impl = run(asmc::Discretization::Implicit), expl = run(asmc::Discretization::Explicit);
  const std::size_t from = impl.t.size() - 200;
  double impl_sigma = 0, expl_sigma = 0, impl_du = 0, expl_du = 0;
  for (std::size_t j = from; j < impl.t.size(); ++j) {
    impl_sigma = std::max(impl_sigma, impl.signals[j].head(2).cwiseAbs().maxCoeff());
    expl_sigma = std::max(expl_sigma, expl.signals[j].head(2).cwiseAbs().maxCoeff());
    impl_du = std::max(impl_du, (impl.u[j] - impl.u[j - 1]).cwiseAbs().maxCoeff());
    expl_du = std::max(expl_du, (expl.u[j] - expl.u[j - 1]).cwiseAbs().maxCoeff());
  }
  CHECK(impl_sigma <= 1e-5);
  CHECK(expl_sigma >= 10 * impl_sigma);
  CHECK(expl_du >= 100 * impl_du);  // explicit: u jumps by about 2 k g^-1 each sample
}
