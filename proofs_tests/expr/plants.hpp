// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// C++ plants the formula plants are compared with (formula_plant_test.cpp, the simulate test
// of proofs_tests/sim/formula_plant_sim_test.cpp), and their formula forms.
#include <string>
#include <vector>

#include "asmc/expr/formula_plant.hpp"
#include "asmc/model/affine_plant.hpp"

namespace asmc_test {

/// Damped pendulum, angle q from the downward vertical, torque input:
///   m l^2 q'' + b q' + m grav l sin q = u  =>  f = -(grav/l) sin q - b v/(m l^2), g = 1/(m l^2).
template <class Scalar_>
struct PendulumTpl {
  using Scalar = Scalar_;
  Scalar m = Scalar(1), l = Scalar(1) / Scalar(2), grav = Scalar(981) / Scalar(100),
         b = Scalar(1) / Scalar(10);
  int dof() const { return 1; }
  asmc::VecN<Scalar> drift(const asmc::VecN<Scalar>& x1, const asmc::VecN<Scalar>& x2,
                           const Scalar&) const {
    using std::sin;
    // written as the formula is (unnamed constant sub-expressions: the verifier's in-place
    // gradients give constants their zeros, proofs_tests/lyapunov/plant_constants_test.cpp)
    asmc::VecN<Scalar> f(1);
    f(0) = -(grav / l) * sin(x1(0)) - b * x2(0) / (m * l * l);
    return f;
  }
  asmc::MatN<Scalar> input_matrix(const asmc::VecN<Scalar>&, const Scalar&) const {
    asmc::MatN<Scalar> g(1, 1);
    g(0, 0) = Scalar(1) / (m * l * l);
    return g;
  }
};

/// The pendulum as formulas, with the parameter values of `p` (doubles).
inline asmc::expr::FormulaPlantSpec pendulum_formulas(const PendulumTpl<double>& p) {
  asmc::expr::FormulaPlantSpec s;
  s.dof = 1;
  s.parameters = {{"m", p.m}, {"l", p.l}, {"grav", p.grav}, {"b", p.b}};
  s.f = {{"-(grav/l)*sin(q1) - b*v1/(m*l^2)", "pend.toml: plant.f[0]"}};
  s.g = {{{"1/(m*l^2)", "pend.toml: plant.g[0][0]"}}};
  s.where_dof = "pend.toml: plant.dof";
  s.where_parameters = "pend.toml: plant.params";
  s.where_f = "pend.toml: plant.f";
  s.where_g = "pend.toml: plant.g";
  return s;
}

/// A linear plant f = -K q - B v, g = G (n = 2) as formulas over the parameters k11..g22.
inline asmc::expr::FormulaPlantSpec linear_formulas(const Eigen::Matrix2d& K,
                                                    const Eigen::Matrix2d& B,
                                                    const Eigen::Matrix2d& G) {
  asmc::expr::FormulaPlantSpec s;
  s.dof = 2;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const std::string ij = std::to_string(i + 1) + std::to_string(j + 1);
      s.parameters.push_back({"k" + ij, K(i, j)});
      s.parameters.push_back({"b" + ij, B(i, j)});
      s.parameters.push_back({"g" + ij, G(i, j)});
    }
  s.f = {{"-(k11*q1 + k12*q2) - (b11*v1 + b12*v2)", "lin.toml: plant.f[0]"},
         {"-(k21*q1 + k22*q2) - (b21*v1 + b22*v2)", "lin.toml: plant.f[1]"}};
  s.g = {{{"g11", "lin.toml: plant.g[0][0]"}, {"g12", "lin.toml: plant.g[0][1]"}},
         {{"g21", "lin.toml: plant.g[1][0]"}, {"g22", "lin.toml: plant.g[1][1]"}}};
  s.where_dof = "lin.toml: plant.dof";
  s.where_parameters = "lin.toml: plant.params";
  s.where_f = "lin.toml: plant.f";
  s.where_g = "lin.toml: plant.g";
  return s;
}

}  // namespace asmc_test
