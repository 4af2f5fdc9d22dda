// SPDX-License-Identifier: GPL-3.0-or-later
// The stiff stepper: odeint's controlled Rosenbrock 4 (uBLAS states). Compiled as C++17
// (sim/CMakeLists.txt) because Boost 1.74's uBLAS does not build as C++20.
//
// odeint's rosenbrock4 is Hairer and Wanner's RODAS4 (rodas.f, METH = 1) in transformed form;
// the coefficient d4 = gamma_4 (the weight of h df/dt in stage 4) is -0.0362 there and in
// KPP's Rodas4, but +0.0362 in Boost 1.74's default_rosenbrock_coefficients. With the wrong
// sign the method is order 4 only when f does not depend on t; with any disturbance xi(t)
// it drops to order 1 (docs/simulate.md, "Steppers"; proofs_tests/sim/stepper_order_test.cpp).
// odeint takes the coefficient table as a template argument: we pass the corrected one.
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <cmath>

#include "stepper_engine.hpp"

namespace odeint = boost::numeric::odeint;

namespace asmc::detail {
namespace {

using UVector = boost::numeric::ublas::vector<double>;
using UMatrix = boost::numeric::ublas::matrix<double>;

/// odeint's RODAS4 table with rodas.f's sign of d4 (hides the base's d4, which the stepper
/// reads as m_coef.d4); every other coefficient is odeint's.
struct Rodas4Coefficients : odeint::default_rosenbrock_coefficients<double> {
  const double d4 = -0.3620000000000023e-01;
};

class RosenbrockEngine final : public StepperEngine {
 public:
  RosenbrockEngine(const EngineSettings& s, Rhs rhs)
      : s_(s), rhs_(std::move(rhs)), stepper_(s.abs_tol, s.rel_tol) {}

  void advance(State& x, double t0, double t1, int) override {
    UVector y(static_cast<std::size_t>(x.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) y(static_cast<std::size_t>(i)) = x(i);
    auto sys = std::make_pair(
        [this](const UVector& a, UVector& da, double t) { f(a, da, t); },
        [this](const UVector& a, UMatrix& J, double t, UVector& dfdt) { jac(a, J, t, dfdt); });
    advance_controlled(stepper_, sys, y, t0, t1, dt_, s_.h, *s_.steps, odeint::success);
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = y(static_cast<std::size_t>(i));
  }

 private:
  void f(const UVector& a, UVector& da, double t) const {
    State x(static_cast<Eigen::Index>(a.size())), dx;
    for (std::size_t i = 0; i < a.size(); ++i) x(static_cast<Eigen::Index>(i)) = a(i);
    rhs_(x, dx, t);
    da.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) da(i) = dx(static_cast<Eigen::Index>(i));
  }
  // Central differences: the closed loop exists here only as a double-valued functor
  // (controllers are run-time objects). Issue 8's sparse stepper uses analytic Jacobians.
  void jac(const UVector& a, UMatrix& J, double t, UVector& dfdt) const {
    const std::size_t n = a.size();
    J.resize(n, n);
    dfdt.resize(n);
    UVector p = a, m = a, fp(n), fm(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double e = 1e-7 * std::max(1.0, std::abs(a(j)));
      p(j) = a(j) + e;
      m(j) = a(j) - e;
      f(p, fp, t);
      f(m, fm, t);
      for (std::size_t i = 0; i < n; ++i) J(i, j) = (fp(i) - fm(i)) / (2 * e);
      p(j) = m(j) = a(j);
    }
    const double e = 1e-7 * std::max(1.0, std::abs(t));
    f(a, fp, t + e);
    f(a, fm, t - e);
    for (std::size_t i = 0; i < n; ++i) dfdt(i) = (fp(i) - fm(i)) / (2 * e);
  }

  EngineSettings s_;
  Rhs rhs_;
  odeint::rosenbrock4_controller<odeint::rosenbrock4<double, Rodas4Coefficients>> stepper_;
  double dt_ = 0;
};

}  // namespace

std::unique_ptr<StepperEngine> make_rosenbrock_engine(const EngineSettings& s, Rhs rhs) {
  return std::make_unique<RosenbrockEngine>(s, std::move(rhs));
}

}  // namespace asmc::detail
