// SPDX-License-Identifier: GPL-3.0-or-later
// A formula plant (expr/formula_plant.hpp) and the same plant in C++ give the same closed-
// loop trajectory through the simulator's C++ API, in the three modes (SPEC 3).
#include <catch2/catch.hpp>
#include <cmath>

#include "../expr/plants.hpp"
#include "asmc/control/controllers.hpp"
#include "asmc/sim/simulate.hpp"

using namespace asmc;

namespace {

/// Largest difference between two recordings of the same columns and rows.
double max_difference(const Recording& a, const Recording& b) {
  REQUIRE(a.columns() == b.columns());
  REQUIRE(a.rows() == b.rows());
  double d = 0;
  for (std::size_t r = 0; r < a.rows(); ++r)
    for (std::size_t c = 0; c < a.columns().size(); ++c)
      d = std::max(d, std::abs(a.at(r, c) - b.at(r, c)));
  return d;
}

SimResult run(const Plant& plant, const ConventionalSmcLaw& law, SimMode mode,
              const Eigen::VectorXd& x0) {
  const ConventionalSmcController ctrl(plant, law);
  SimSettings s;
  s.mode = mode;
  s.stepper = mode == SimMode::Sampled ? Stepper::Dopri5 : Stepper::Rk4;
  s.t_end = 3;
  s.h = 1e-3;
  s.record_every = 10;
  const SimResult r = simulate({&plant, &ctrl, NoDisturbance{}, {}, x0}, s);
  REQUIRE_FALSE(r.diverged);
  return r;
}

}  // namespace

TEST_CASE("(2.1) formula plant: the pendulum as formulas and in C++ simulate alike in every mode",
          "[eq2.1][sim][formula_plant]") {
  const asmc_test::PendulumTpl<double> cpp;
  const PlantAdapter<asmc_test::PendulumTpl<double>> a(cpp, {"q1"});
  const PlantAdapter<expr::FormulaPlant> b(
      expr::FormulaPlant(expr::compile_formula_plant(asmc_test::pendulum_formulas(cpp))), {"q1"});
  ConventionalSmcLaw law;
  law.c = VecN<double>::Constant(1, 3);
  law.x1_target = VecN<double>::Constant(1, 0.5);
  law.rho = 2;
  const Eigen::Vector2d x0(1.2, 0);
  for (SimMode mode : {SimMode::Sampled, SimMode::Continuous, SimMode::Ideal}) {
    ConventionalSmcLaw l = law;
    if (mode != SimMode::Ideal) l.boundary_layer = 0.05;  // smooth: rounding cannot flip a sign
    const SimResult ra = run(a, l, mode, x0), rb = run(b, l, mode, x0);
    INFO(to_string(mode));
    CHECK(max_difference(ra.recording, rb.recording) < 1e-9);
    CHECK(std::abs(ra.x_final(0) - 0.5) < 0.06);  // reached the target's layer: not trivial
  }
}

TEST_CASE(
    "(2.1) formula plant: a 2-dof linear plant as formulas and LinearAffinePlant "
    "simulate alike",
    "[eq2.1][sim][formula_plant]") {
  Eigen::Matrix2d K, B, G;
  K << 4, -1, 0.5, 2;
  B << 0.3, 0, 0.1, 0.2;
  G << 1, 0.2, -0.1, 2;
  const PlantAdapter<LinearAffinePlant> a(
      LinearAffinePlant(MatN<double>(K), MatN<double>(B), MatN<double>(G)), {"q1", "q2"});
  const PlantAdapter<expr::FormulaPlant> b(
      expr::FormulaPlant(expr::compile_formula_plant(asmc_test::linear_formulas(K, B, G))),
      {"q1", "q2"});
  ConventionalSmcLaw law;
  law.c = VecN<double>::Constant(2, 2);
  law.x1_target = VecN<double>::Zero(2);
  law.boundary_layer = 0.05;
  const Eigen::Vector4d x0(1, -0.5, 0, 0.2);
  const SimResult ra = run(a, law, SimMode::Sampled, x0), rb = run(b, law, SimMode::Sampled, x0);
  CHECK(max_difference(ra.recording, rb.recording) < 1e-9);
}
