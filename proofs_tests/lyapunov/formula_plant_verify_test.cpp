// SPDX-License-Identifier: GPL-3.0-or-later
// The interval verifier on a formula plant (expr/formula_plant.hpp) and on the same plant in
// C++: the same verdicts of sliding existence (2.4)-(2.6) of the conventional SMC.
#include "../expr/plants.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

// the pendulum's parameters as doubles in both forms (the formula plant reads doubles)
struct CppPendulumFactory {
  template <class S>
  asmc_test::PendulumTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    asmc_test::PendulumTpl<S> p;
    p.m = S(1.0), p.l = S(0.5), p.grav = S(9.81), p.b = S(0.1);
    return p;
  }
};
struct FormulaPendulumFactory {
  std::shared_ptr<const expr::FormulaPlantProgram> program;
  template <class S>
  expr::FormulaPlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return expr::FormulaPlantTpl<S>(program);
  }
};

template <class Factory>
BnbResult sliding_existence(Factory plant, double rho, double L, double xi) {
  SmcMargins<Factory> f;
  f.n = 1;
  f.claim = SmcClaim::SlidingExistence;
  f.law.c = Eigen::VectorXd::Constant(1, 3.0);
  f.law.x1_target = Eigen::VectorXd::Constant(1, 0.5);
  f.law.gain_from_bound = true;
  f.law.cancel_known = true;
  f.law.gain_param = 0;   // rho
  f.law.bound_param = 1;  // L
  f.plant = std::move(plant);
  IntervalVector d(5);
  d << Interval(-1.0, 1.5), Interval(-2.0, 2.0), Interval(-xi, xi), Interval(rho), Interval(L);
  const MarginProperty<SmcMargins<Factory>> prop(f, "(2.4) pendulum",
                                                 smc_variable_names(1, {"rho", "L"}), d, true);
  BnbSettings s;
  s.max_boxes = 20000;
  s.threads = 1;
  return verify(prop, s);
}

}  // namespace

TEST_CASE("(2.4) sliding existence: the formula pendulum gets the C++ pendulum's verdicts",
          "[eq2.4][eq2.6][lyapunov][formula_plant]") {
  asmc_test::PendulumTpl<double> values;
  values.m = 1.0, values.l = 0.5, values.grav = 9.81, values.b = 0.1;
  const FormulaPendulumFactory formula{
      expr::compile_formula_plant(asmc_test::pendulum_formulas(values))};
  // k = rho + L with |xi| <= L: s sigma' = -(rho + L) + s xi <= -rho < 0, certified;
  // |xi| up to 1 against L = 0.1, rho = 0.2: refuted where s xi > 0.3
  for (const auto& [L, xi, expected] :
       {std::tuple{0.5, 0.5, Verdict::Certified}, std::tuple{0.1, 1.0, Verdict::Refuted}}) {
    const BnbResult a =
        sliding_existence(CppPendulumFactory{}, expected == Verdict::Certified ? 1.0 : 0.2, L, xi);
    const BnbResult b =
        sliding_existence(formula, expected == Verdict::Certified ? 1.0 : 0.2, L, xi);
    INFO("C++: " << a.boxes << " boxes, formula: " << b.boxes << " boxes");
    CHECK(a.verdict == expected);
    CHECK(b.verdict == expected);
  }
}
