// SPDX-License-Identifier: GPL-3.0-or-later
// Formula plants (expr/formula_plant.hpp) against the same plants written in C++: the
// linear plant, a damped pendulum and an Euler-Lagrange cart-pole; interval soundness with
// the constants pi and e; refusal messages naming file and key.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "asmc/scalar/interval.hpp"
// interval.hpp before the formula headers (formula.hpp: scalars' sign overloads first)
#include "asmc/expr/formula_plant.hpp"
#include "asmc_test/rc.hpp"
#include "plants.hpp"

using asmc::Interval;
using asmc::MatN;
using asmc::VecN;
using asmc::expr::compile_formula_plant;
using asmc::expr::FormulaPlant;
using asmc::expr::FormulaPlantSpec;
using asmc::expr::FormulaPlantTpl;

namespace {

static_assert(asmc::SecondOrderAffinePlant<FormulaPlant>);
static_assert(asmc::SecondOrderAffinePlant<FormulaPlantTpl<Interval>>);
static_assert(asmc::SecondOrderAffinePlant<FormulaPlantTpl<asmc::AutoDiff>>);

/// Equal up to the rounding of a differently ordered evaluation.
bool close(double a, double b) {
  return std::abs(a - b) <= 1e-12 * (1 + std::abs(a) + std::abs(b));
}
template <class A, class B>
bool all_close(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!close(a(i, j), b(i, j))) return false;
  return true;
}

VecN<double> vec(const Eigen::VectorXd& v) {
  return VecN<double>(v);
}

/// f and g of the formula plant equal those of the C++ plant at x = (q, v, t), n = dof.
template <class Cpp>
void assert_same_plant(const FormulaPlant& formula, const Cpp& cpp, const Eigen::VectorXd& x,
                       int n) {
  const VecN<double> q = vec(x.head(n)), v = vec(x.segment(n, n));
  const double t = x(2 * n);
  RC_ASSERT(all_close(formula.drift(q, v, t), cpp.drift(q, v, t)));
  RC_ASSERT(all_close(formula.input_matrix(q, t), cpp.input_matrix(q, t)));
}

/// Fully actuated cart-pole (force on the cart, torque on the pole), pole angle q2 from
/// the downward vertical, point mass m at distance l:
///   T = (M+m)/2 x'^2 + m l x' q2' cos q2 + m l^2 q2'^2 / 2,  V = -m grav l cos q2,
///   M(q) q'' + C(q, q') + G(q) = u with M = [[M+m, m l cos q2], [m l cos q2, m l^2]],
///   C = (-m l sin q2 q2'^2, 0), G = (0, m grav l sin q2). f = -M^-1 (C + G), g = M^-1,
/// solved here by Eigen's inverse of M(q) in the scalar.
template <class Scalar_>
struct CartPoleTpl {
  using Scalar = Scalar_;
  Scalar cart = Scalar(2), m = Scalar(1) / Scalar(2), l = Scalar(3) / Scalar(4),
         grav = Scalar(981) / Scalar(100);
  int dof() const { return 2; }
  Eigen::Matrix<Scalar, 2, 2> mass(const VecN<Scalar>& q) const {
    using std::cos;
    Eigen::Matrix<Scalar, 2, 2> M;
    M << cart + m, m * l * cos(q(1)), m * l * cos(q(1)), m * l * l;
    return M;
  }
  VecN<Scalar> drift(const VecN<Scalar>& q, const VecN<Scalar>& v, const Scalar&) const {
    using std::sin;
    Eigen::Matrix<Scalar, 2, 1> h;
    h << -m * l * sin(q(1)) * v(1) * v(1), m * grav * l * sin(q(1));
    return VecN<Scalar>(-(mass(q).inverse() * h));
  }
  MatN<Scalar> input_matrix(const VecN<Scalar>& q, const Scalar&) const {
    return MatN<Scalar>(mass(q).inverse());
  }
};

/// The cart-pole's f and g in closed form, M^-1 written out by hand
/// (det M = m l^2 (M + m sin^2 q2)).
FormulaPlantSpec cart_pole_formulas(const CartPoleTpl<double>& p) {
  FormulaPlantSpec s;
  s.dof = 2;
  s.parameters = {{"M", p.cart}, {"m", p.m}, {"l", p.l}, {"grav", p.grav}};
  const std::string d = "(M + m*sin(q2)^2)";
  s.f = {
      {"(m*l*sin(q2)*v2^2 + m*grav*sin(q2)*cos(q2))/" + d, "cp.toml: plant.f[0]"},
      {"-(m*l*cos(q2)*sin(q2)*v2^2 + (M + m)*grav*sin(q2))/(l*" + d + ")", "cp.toml: plant.f[1]"}};
  s.g = {
      {{"1/" + d, "cp.toml: plant.g[0][0]"}, {"-cos(q2)/(l*" + d + ")", "cp.toml: plant.g[0][1]"}},
      {{"-cos(q2)/(l*" + d + ")", "cp.toml: plant.g[1][0]"},
       {"(M + m)/(m*l^2*" + d + ")", "cp.toml: plant.g[1][1]"}}};
  s.where_f = "cp.toml: plant.f";
  s.where_g = "cp.toml: plant.g";
  return s;
}

}  // namespace

TEST_CASE("(2.1) formula plant: the linear plant as formulas gives the same f and g",
          "[eq2.1][expr][formula_plant]") {
  rc::prop("random K, B, G and states", [] {
    const Eigen::Matrix2d K = (*asmc_test::vector_in(4, -5, 5).as("K")).reshaped(2, 2);
    const Eigen::Matrix2d B = (*asmc_test::vector_in(4, -5, 5).as("B")).reshaped(2, 2);
    const Eigen::Matrix2d G = (*asmc_test::vector_in(4, -5, 5).as("G")).reshaped(2, 2);
    const Eigen::VectorXd x = *asmc_test::vector_in(5, -10, 10).as("q, v, t");
    const asmc::LinearAffinePlant cpp{MatN<double>(K), MatN<double>(B), MatN<double>(G)};
    const FormulaPlant formula(compile_formula_plant(asmc_test::linear_formulas(K, B, G)));
    RC_ASSERT(formula.dof() == 2);
    assert_same_plant(formula, cpp, x, 2);
  });
}

TEST_CASE(
    "(2.1) formula plant: the pendulum as formulas gives the C++ pendulum's f, g and "
    "AutoDiff Jacobian",
    "[eq2.1][expr][formula_plant]") {
  rc::prop("random parameters and states", [] {
    asmc_test::PendulumTpl<double> cpp;
    cpp.m = *asmc_test::in_range(0.1, 10).as("m");
    cpp.l = *asmc_test::in_range(0.1, 3).as("l");
    cpp.b = *asmc_test::in_range(0, 2).as("b");
    const Eigen::VectorXd x = *asmc_test::vector_in(3, -10, 10).as("q, v, t");
    const FormulaPlant formula(compile_formula_plant(asmc_test::pendulum_formulas(cpp)));
    assert_same_plant(formula, cpp, x, 1);
    // d f / d (q, v) through AutoDiff of both: the closed form -(grav/l) cos q, -b/(m l^2)
    const auto ad = asmc::make_independent(Eigen::VectorXd(x.head(2)));
    const VecN<asmc::AutoDiff> qa = ad.head(1), va = ad.segment(1, 1);
    const asmc::AutoDiff ta(x(2), Eigen::VectorXd::Zero(2));
    const auto fa = formula.cast<asmc::AutoDiff>().drift(qa, va, ta);
    RC_ASSERT(close(fa(0).derivatives()(0), -(cpp.grav / cpp.l) * std::cos(x(0))));
    RC_ASSERT(close(fa(0).derivatives()(1), -cpp.b / (cpp.m * cpp.l * cpp.l)));
  });
}

TEST_CASE(
    "(2.1) formula plant: an Euler-Lagrange cart-pole in closed form equals M(q)^-1 "
    "solved in C++",
    "[eq2.1][expr][formula_plant]") {
  rc::prop("random states", [] {
    const CartPoleTpl<double> cpp;
    const FormulaPlant formula(compile_formula_plant(cart_pole_formulas(cpp)));
    assert_same_plant(formula, cpp, *asmc_test::vector_in(5, -4, 4).as("q, v, t"), 2);
  });
}

TEST_CASE(
    "formula plant: pi and e are enclosed by Interval programs (the doubles nearest "
    "them lie below them)",
    "[expr][formula_plant][interval]") {
  FormulaPlantSpec s;
  s.dof = 1;
  s.f = {{"pi", "c.toml: plant.f[0]"}};
  s.g = {{{"e", "c.toml: plant.g[0][0]"}}};
  const FormulaPlantTpl<Interval> p(compile_formula_plant(s));
  const VecN<Interval> z = VecN<Interval>::Zero(1);
  const Interval pi = p.drift(z, z, Interval(0))(0), e = p.input_matrix(z, Interval(0))(0, 0);
  // std::numbers::pi = 3.14159265358979311..., pi = 3.14159265358979323...: a point
  // interval at the double would miss pi; likewise e = 2.71828182845904523... > the double
  CHECK(pi.lower() <= std::numbers::pi);
  CHECK(pi.upper() > std::numbers::pi);
  CHECK(pi.upper() - pi.lower() < 1e-14);
  CHECK(e.lower() <= std::numbers::e);
  CHECK(e.upper() > std::numbers::e);
  CHECK(e.upper() - e.lower() < 1e-14);
  // exact symbolic constants: sin(pi) is 0 and cos(pi/3) is 1/2 before any evaluation
  s.f = {{"sin(pi) + cos(pi/3)", "c.toml: plant.f[0]"}};
  const FormulaPlantTpl<Interval> exact(compile_formula_plant(s));
  const Interval half = exact.drift(z, z, Interval(0))(0);
  CHECK(half.lower() == 0.5);
  CHECK(half.upper() == 0.5);
  const FormulaPlant d(compile_formula_plant(s));
  CHECK(d.drift(VecN<double>::Zero(1), VecN<double>::Zero(1), 0.0)(0) == 0.5);
}

TEST_CASE(
    "formula plant: FormulaPlant<Interval> on a box contains FormulaPlant<double> at "
    "points of the box (pi and e included)",
    "[expr][formula_plant][interval]") {
  FormulaPlantSpec s;
  s.dof = 2;
  s.parameters = {{"m", 1.5}, {"l", 0.7}, {"grav", 9.81}};
  s.f = {{"-(grav/l)*sin(q1 + pi/6) - v1/(m*l^2) + e^2*cos(pi*t)", "box.toml: plant.f[0]"},
         {"-q2^3 + sqrt(1 + v2^2)*exp(-q1^2/e)", "box.toml: plant.f[1]"}};
  s.g = {{{"1/(m*l^2)", "box.toml: plant.g[0][0]"}, {"sin(pi*q2)/10", "box.toml: plant.g[0][1]"}},
         {{"0", "box.toml: plant.g[1][0]"}, {"2 + cos(q1 - e)", "box.toml: plant.g[1][1]"}}};
  const FormulaPlant plant(compile_formula_plant(s));
  const FormulaPlantTpl<Interval> ip = plant.cast<Interval>();
  rc::prop("random boxes and points", [&] {
    const Eigen::VectorXd lo = *asmc_test::vector_in(5, -3, 3).as("box corner");
    const Eigen::VectorXd w = *asmc_test::vector_in(5, 0, 0.5).as("box widths");
    const Eigen::VectorXd u = *asmc_test::vector_in(5, 0, 1).as("point in the box");
    VecN<Interval> q(2), v(2);
    VecN<double> qp(2), vp(2);
    for (int i = 0; i < 2; ++i) {
      q(i) = Interval(lo(i), lo(i) + w(i));
      v(i) = Interval(lo(2 + i), lo(2 + i) + w(2 + i));
      qp(i) = std::min(lo(i) + u(i) * w(i), lo(i) + w(i));
      vp(i) = std::min(lo(2 + i) + u(2 + i) * w(2 + i), lo(2 + i) + w(2 + i));
    }
    const Interval t(lo(4), lo(4) + w(4));
    const double tp = std::min(lo(4) + u(4) * w(4), lo(4) + w(4));
    const VecN<Interval> fi = ip.drift(q, v, t);
    const VecN<double> fd = plant.drift(qp, vp, tp);
    const MatN<Interval> gi = ip.input_matrix(q, t);
    const MatN<double> gd = plant.input_matrix(qp, tp);
    for (int i = 0; i < 2; ++i) {
      RC_ASSERT(boost::numeric::in(fd(i), fi(i)));
      for (int j = 0; j < 2; ++j) RC_ASSERT(boost::numeric::in(gd(i, j), gi(i, j)));
    }
    // AutoDiff over intervals (the verifier's mean-value forms): the same value enclosure
    const auto ap = plant.cast<asmc::IntervalAutoDiff>();
    VecN<asmc::IntervalAutoDiff> qa(2), va(2);
    for (int i = 0; i < 2; ++i) {
      qa(i) = asmc::IntervalAutoDiff(q(i), asmc::IntervalVector::Unit(4, i));
      va(i) = asmc::IntervalAutoDiff(v(i), asmc::IntervalVector::Unit(4, 2 + i));
    }
    const auto fa = ap.drift(qa, va, asmc::IntervalAutoDiff(t, asmc::IntervalVector::Zero(4)));
    for (int i = 0; i < 2; ++i) RC_ASSERT(boost::numeric::in(fd(i), fa(i).value()));
  });
}

namespace {

std::string refusal(FormulaPlantSpec s) {
  try {
    (void)compile_formula_plant(s);
  } catch (const asmc::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("formula plant: refusals name file and key", "[expr][formula_plant]") {
  using Catch::Contains;
  using Catch::StartsWith;
  const FormulaPlantSpec base = asmc_test::pendulum_formulas({});
  REQUIRE(refusal(base) == "(accepted)");
  FormulaPlantSpec s = base;
  s.f[0].text = "-sin(q1) - 0.1*sign(v1)";
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.f[0]: column 16: sign() is not allowed "
                                    "in a plant (non-smooth)"));
  s = base;
  s.g[0][0].text = "1 + abs(q1)";
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.g[0][0]: column 5: abs() is not allowed "
                                    "in a plant (non-smooth)"));
  s = base;
  s.f[0].text = "max(q1, 0)";
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.f[0]: column 1: max() is not in the "
                                    "formula grammar"));
  CHECK_THAT(refusal(s), Contains("non-smooth functions are not allowed in a plant"));
  s = base;
  s.f[0].text = "-sin(q1) - k*v1";
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.f[0]: column 12: unknown symbol 'k' "
                                    "(known: q1, v1, t, m, l, grav, b)"));
  s = base;
  s.g[0][0].text = "1 + v1^2";
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.g[0][0]: g(x1, t) of (2.1) depends on "
                                    "positions and time only; 'v1' is a velocity"));
  s = base;
  s.f.push_back({"0", "pend.toml: plant.f[1]"});
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.f: expected 1 formulas"));
  s = base;
  s.g[0].push_back({"0", "pend.toml: plant.g[0][1]"});
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.g[0]: expected 1 formulas (g is dof x dof)"));
  s = base;
  s.dof = 2;
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.f: expected 2 formulas"));
  s.dof = 7;
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.dof: must be in 1..6, got 7"));
  s = base;
  s.parameters.push_back({"q1", 1.0});
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.params: parameter 'q1' has the name of a "
                                    "state or of t"));
  s = base;
  s.parameters.push_back({"pi", 3.0});
  CHECK_THAT(refusal(s), StartsWith("pend.toml: plant.params: symbol name 'pi' is a constant"));
}

TEST_CASE(
    "formula plant: evaluation reuses the compiled programs; with_parameters changes "
    "only the values",
    "[expr][formula_plant]") {
  asmc_test::PendulumTpl<double> cpp;
  const FormulaPlant p(compile_formula_plant(asmc_test::pendulum_formulas(cpp)));
  cpp.m = 2;
  const FormulaPlant heavy = p.with_parameters({2.0, cpp.l, cpp.grav, cpp.b});
  CHECK(&heavy.program() == &p.program());
  const VecN<double> q = VecN<double>::Constant(1, 0.3), v = VecN<double>::Constant(1, -1);
  CHECK(close(heavy.drift(q, v, 0)(0), cpp.drift(q, v, 0)(0)));
  CHECK(close(heavy.input_matrix(q, 0)(0, 0), 1 / (2 * 0.25)));
}

TEST_CASE("formula plant: more variables than the inline workspace holds use the heap one",
          "[expr][formula_plant]") {
  // 2 dof + 1 + 45 parameters = 48 variables > kInlineSlots: the SlotBuffer heap path
  FormulaPlantSpec s;
  s.dof = 1;
  std::string sum = "q1";
  double expected = 0.25;  // q1
  for (int k = 1; k <= 45; ++k) {
    s.parameters.push_back({"p" + std::to_string(k), k});
    sum += " + p" + std::to_string(k);
    expected += k;
  }
  REQUIRE(static_cast<std::size_t>(2 * s.dof + 1 + 45) > asmc::expr::kInlineSlots);
  s.f = {{sum, "w.toml: plant.f[0]"}};
  s.g = {{{"p45 - p44", "w.toml: plant.g[0][0]"}}};
  const FormulaPlant p(compile_formula_plant(s));
  const VecN<double> q = VecN<double>::Constant(1, 0.25), v = VecN<double>::Zero(1);
  CHECK(p.drift(q, v, 0)(0) == expected);  // integers and 1/4: exact in any order
  CHECK(p.input_matrix(q, 0)(0, 0) == 1.0);
}
