// SPDX-License-Identifier: GPL-3.0-or-later
/// The coded TSS equations of motion (4.3) against the Euler-Lagrange equations of the
/// coded Lagrangian, differentiated symbolically by GiNaC (an independent derivation: the
/// Lagrangian is evaluated from the seed's quasi-velocities, never from the expanded D, C, G).
#include <ginac/ginac.h>

#include <Eigen/Dense>
#include <numbers>

#include "asmc/model/tss.hpp"
#include "asmc_test/rc.hpp"

namespace Eigen {
/// Enough of NumTraits for fixed-size vectors of GiNaC expressions (element access only).
template <>
struct NumTraits<GiNaC::ex> : GenericNumTraits<GiNaC::ex> {
  using Real = GiNaC::ex;
  using NonInteger = GiNaC::ex;
  using Literal = GiNaC::ex;
  using Nested = GiNaC::ex;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3,
    MulCost = 3
  };
  static inline Real epsilon() { return 0; }
  static inline Real dummy_precision() { return 0; }
  static inline int digits10() { return 0; }
};
}  // namespace Eigen

namespace {

using GiNaC::ex;
using GiNaC::symbol;

/// Euler-Lagrange equations d/dt dL/dqdot - dL/dq = M(q) qddot + h(q, qdot), symbolic.
struct SymbolicEulerLagrange {
  symbol a{"alpha"}, b{"beta"}, ad{"alphadot"}, bd{"betadot"}, add{"alphaddot"}, bdd{"betaddot"};
  ex M[2][2];
  ex h[2];

  explicit SymbolicEulerLagrange(const asmc::Tss& tss) {
    const asmc::TssTpl<ex> model = tss.cast<ex>();
    asmc::TssTpl<ex>::Vec2 q, qd;
    q(0) = a;
    q(1) = b;
    qd(0) = ad;
    qd(1) = bd;
    const ex L = model.lagrangian(q, qd);
    const symbol* qs[2] = {&a, &b};
    const symbol* qds[2] = {&ad, &bd};
    const symbol* qdds[2] = {&add, &bdd};
    for (int i = 0; i < 2; ++i) {
      const ex p = L.diff(*qds[i]);
      ex dpdt = 0;
      for (int j = 0; j < 2; ++j) dpdt += p.diff(*qs[j]) * *qds[j] + p.diff(*qds[j]) * *qdds[j];
      const ex el = (dpdt - L.diff(*qs[i])).expand();
      for (int j = 0; j < 2; ++j) M[i][j] = el.diff(*qdds[j]);
      h[i] = el.subs(GiNaC::lst{add == 0, bdd == 0});
    }
  }

  double eval(const ex& e, const Eigen::Vector4d& x) const {
    const ex v = e.subs(GiNaC::lst{a == x(0), b == x(1), ad == x(2), bd == x(3)}).evalf();
    REQUIRE(GiNaC::is_a<GiNaC::numeric>(v));
    return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  }
};

}  // namespace

TEST_CASE("(4.3) TSS equations of motion equal the Euler-Lagrange equations of L",
          "[eq4.3][tss][model]") {
  const asmc::Tss tss;
  const SymbolicEulerLagrange el(tss);
  // The Euler-Lagrange equations are linear in qddot with the coefficient matrix D(q)
  // (checked numerically below), and contain no qddot in h.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      CHECK_FALSE(el.M[i][j].has(el.add));
      CHECK_FALSE(el.M[i][j].has(el.bdd));
      CHECK_FALSE(el.M[i][j].has(el.ad));
      CHECK_FALSE(el.M[i][j].has(el.bd));
    }

  int states = 0;
  const double pi = std::numbers::pi;
  rc::prop("coded qddot = M^-1 (tau - h) of the symbolic Euler-Lagrange equations", [&] {
    // Ten states per case, so that the default 100 cases check 1000 states.
    const auto xs = *rc::gen::container<std::vector<Eigen::VectorXd>>(
        10, rc::gen::apply(
                [](Eigen::VectorXd q, Eigen::VectorXd qd, Eigen::VectorXd tau) {
                  Eigen::VectorXd v(6);
                  v << q, qd, tau;
                  return v;
                },
                asmc_test::vector_in(2, -pi, pi), asmc_test::vector_in(2, -3.0, 3.0),
                asmc_test::vector_in(2, -1e4, 1e4)));
    for (const Eigen::VectorXd& v : xs) {
      const Eigen::Vector4d x = v.head<4>();
      const Eigen::Vector2d tau = v.tail<2>();
      Eigen::Matrix2d M;
      Eigen::Vector2d h;
      for (int i = 0; i < 2; ++i) {
        h(i) = el.eval(el.h[i], x);
        for (int j = 0; j < 2; ++j) M(i, j) = el.eval(el.M[i][j], x);
      }
      const Eigen::Vector2d expected = M.lu().solve(tau - h);

      asmc::VecN<double> x1(2), x2(2), u(2);
      x1 << x(0), x(1);
      x2 << x(2), x(3);
      u << tau(0), tau(1);
      const asmc::VecN<double> coded = tss.drift(x1, x2, 0.0) + tss.input_matrix(x1, 0.0) * u;
      // The terms of h reach |h| ~ 1e5 N m; round-off is relative to them.
      const double scale = (tau.cwiseAbs() + h.cwiseAbs()).maxCoeff() / M.diagonal().minCoeff();
      for (int i = 0; i < 2; ++i)
        RC_ASSERT(std::abs(coded(i) - expected(i)) <= 1e-11 * (1.0 + scale));
      // The coefficient of qddot in the Euler-Lagrange equations is the coded D(q).
      const asmc::Tss::Mat2 D = tss.mass_matrix(asmc::Tss::Vec2(x(0), x(1)));
      RC_ASSERT((D - M).cwiseAbs().maxCoeff() <= 1e-12 * D.cwiseAbs().maxCoeff());
      ++states;
    }
  });
  REQUIRE(states >= 1000);
}
