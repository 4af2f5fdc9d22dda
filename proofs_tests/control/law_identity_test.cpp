// SPDX-License-Identifier: GPL-3.0-or-later
// SPEC 2 "One law, one source": for every law, the double controller the simulator runs
// (LawController<Law>) returns exactly law<double> (bit for bit, u and dz, continuous and
// sampled), and law<Interval> (the verifier's instantiation of the same struct) encloses it
// on the point box [x, x] and on small boxes around x (with every point of the box).
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/scalar/interval.hpp"
#include "closed_loop.hpp"

using asmc::Interval;
using asmc::VecN;
using asmc::VecZ;
using asmc_test::in_range;
using asmc_test::vector_in;

namespace {

/// A nonlinear test plant in any scalar: f_i = -k_i x1_i - b_i x2_i + x1_i x2_{i+1},
/// g(x1) = G + diag(x1_i^2) / 4 (G diagonally dominant: g stays invertible on the boxes).
template <class S>
struct TestPlantTpl {
  using Scalar = S;
  VecN<S> k, b;
  asmc::MatN<S> G;
  int dof() const { return static_cast<int>(k.size()); }
  VecN<S> drift(const VecN<S>& x1, const VecN<S>& x2, const S&) const {
    VecN<S> f(dof());
    for (int i = 0; i < dof(); ++i)
      f(i) = -k(i) * x1(i) - b(i) * x2(i) + x1(i) * x2((i + 1) % dof());
    return f;
  }
  asmc::MatN<S> input_matrix(const VecN<S>& x1, const S&) const {
    asmc::MatN<S> g = G;
    for (int i = 0; i < dof(); ++i) g(i, i) += x1(i) * x1(i) / S(4);
    return g;
  }
  template <class T>
  TestPlantTpl<T> cast() const {
    return {k.template cast<T>(), b.template cast<T>(), G.template cast<T>()};
  }
};

TestPlantTpl<double> random_plant(int n) {
  TestPlantTpl<double> p{*vector_in(n, 0.0, 3.0), *vector_in(n, 0.0, 2.0), {}};
  p.G = asmc_test::matrix_in(n, -0.3, 0.3);
  for (int i = 0; i < n; ++i) p.G(i, i) = *in_range(1.5, 3.0);
  return p;
}

VecZ<Interval> around(const Eigen::VectorXd& v, double r) {
  VecZ<Interval> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out(i) = asmc::make_interval(v(i) - r, v(i) + r);
  return out;
}
/// A point of the box around v of radius r.
Eigen::VectorXd inside(const Eigen::VectorXd& v, double r) {
  return v + r * *vector_in(static_cast<int>(v.size()), -1.0, 1.0);
}
bool encloses(const VecZ<Interval>& box, const Eigen::VectorXd& v) {
  if (box.size() != v.size()) return false;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!asmc::contains(box(i), v(i))) return false;
  return true;
}

/// The law's (u, dz) at Sign(sigma) (its continuous-time switching value).
template <class Law, class PlantModel, class S>
std::pair<VecZ<S>, VecZ<S>> law_at(const Law& law, const PlantModel& plant, const VecZ<S>& x,
                                   const VecZ<S>& z, const S& t) {
  const int n = plant.dof();
  const asmc::LawPoint<S> p =
      asmc::make_law_point(law, plant, VecN<S>(x.head(n)), VecN<S>(x.segment(n, n)), z, t);
  const VecN<S> s = law.switching(p);
  const VecN<S> u = law.control(p, s);
  return {u, law.rate(p, s, u)};
}

/// The identity and enclosure properties for one law at (x, z, t). `interval_law` is the
/// law in Interval (law.cast<Interval>() plus whatever does not cast, e.g. an eps policy);
/// `radius` the half-width of the small box (0: only the point box).
template <class Law, class LawI>
void check_law(const Law& law, const LawI& interval_law, const TestPlantTpl<double>& model,
               const Eigen::VectorXd& x, const Eigen::VectorXd& z, double t, double radius) {
  const asmc::PlantAdapter<TestPlantTpl<double>> plant(model,
                                                       asmc::numbered_names("q", model.dof()));
  const asmc::LawController<Law> ctrl(plant, law);
  Eigen::VectorXd u, dz;
  ctrl.evaluate(asmc::Measurement{t, x}, z, u, dz);
  const auto [ul, dzl] = law_at(ctrl.law(), model, VecZ<double>(x), VecZ<double>(z), t);
  RC_ASSERT(u == ul);  // bit for bit
  RC_ASSERT(dz == dzl);

  const auto modelI = model.cast<Interval>();
  const auto [uI, dzI] = law_at(interval_law, modelI, around(x, 0), around(z, 0), Interval(t));
  RC_ASSERT(encloses(uI, u));
  RC_ASSERT(encloses(dzI, dz));
  if (radius <= 0) return;
  const auto [uB, dzB] =
      law_at(interval_law, modelI, around(x, radius), around(z, radius), Interval(t));
  RC_ASSERT(encloses(uB, u));
  RC_ASSERT(encloses(dzB, dz));
  for (int j = 0; j < 5; ++j) {
    const Eigen::VectorXd xj = inside(x, radius), zj = inside(z, radius);
    const auto [uj, dzj] = law_at(ctrl.law(), model, VecZ<double>(xj), VecZ<double>(zj), t);
    RC_ASSERT(encloses(uB, uj));
    RC_ASSERT(encloses(dzB, dzj));
  }
}

/// sample(): u_k and z_{k+1} of the controller equal the law's sampled switching value,
/// control, explicit Euler step of its rate and projection (where it has one).
template <class Law>
void check_sampled(const Law& law, const TestPlantTpl<double>& model, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& z, double t, double h) {
  const asmc::PlantAdapter<TestPlantTpl<double>> plant(model,
                                                       asmc::numbered_names("q", model.dof()));
  const asmc::LawController<Law> ctrl(plant, law);
  Eigen::VectorXd zc = z, u;
  ctrl.sample(asmc::Measurement{t, x}, h, zc, u);
  const int n = model.dof();
  const asmc::LawPoint<double> p = asmc::make_law_point(
      law, model, VecN<double>(x.head(n)), VecN<double>(x.segment(n, n)), VecZ<double>(z), t);
  VecN<double> s;
  if constexpr (requires { law.sampled_switching(p, h); })
    s = law.sampled_switching(p, h);
  else
    s = law.switching(p);  // explicit Sign(sigma_k)
  const VecN<double> ul = law.control(p, s);
  VecZ<double> zl = z;
  if (zl.size() > 0) zl += h * law.rate(p, s, ul);
  if constexpr (requires { law.project(zl); }) law.project(zl);
  RC_ASSERT(u == ul);
  RC_ASSERT(zc == zl);
}

/// Draws n, the plant, the state x (2n) and t.
struct Draw {
  int n;
  TestPlantTpl<double> model;
  Eigen::VectorXd x;
  double t;
};
Draw draw() {
  const int n = *rc::gen::inRange(1, 4);
  return {n, random_plant(n), *vector_in(2 * n, -1.5, 1.5), *in_range(0.0, 10.0)};
}

asmc::ConventionalSmcLaw random_smc(int n) {
  asmc::ConventionalSmcLaw law;
  law.c = *vector_in(n, 0.2, 3.0);
  law.x1_target = *vector_in(n, -1.0, 1.0);
  law.gain_mode = *rc::gen::element(asmc::SmcGainMode::Fixed, asmc::SmcGainMode::Bound,
                                    asmc::SmcGainMode::StateNorm);
  law.k = *in_range(0.1, 5.0);
  law.rho = *in_range(0.1, 5.0);
  law.bound_L = *in_range(0.0, 2.0);
  law.cancel_known = *rc::gen::arbitrary<bool>();
  law.discretization =
      *rc::gen::element(asmc::Discretization::Explicit, asmc::Discretization::Implicit);
  return law;
}

}  // namespace

TEST_CASE(
    "(2.4)-(2.6) conventional SMC and its boundary layer: controller == law<double>, in "
    "law<Interval>",
    "[eq2.4][eq2.6][control][interval][law_identity]") {
  rc::prop("random laws, plants and states", [] {
    const Draw d = draw();
    asmc::ConventionalSmcLaw law = random_smc(d.n);
    if (*rc::gen::arbitrary<bool>()) law.boundary_layer = *in_range(0.01, 0.5);
    const Eigen::VectorXd z(0);
    check_law(law, law.cast<Interval>(), d.model, d.x, z, d.t, *in_range(1e-9, 1e-3));
    check_sampled(law, d.model, d.x, z, d.t, *in_range(1e-4, 1e-1));
  });
}

TEST_CASE(
    "(2.8), (2.17)-(2.18) equivalent-control adaptation: controller == law<double>, in "
    "law<Interval>",
    "[eq2.8][eq2.17][eq2.18][control][interval][law_identity]") {
  rc::prop("random laws, plants, states and gains", [] {
    const Draw d = draw();
    asmc::EquivalentAdaptiveSmcLaw law;
    law.c = *vector_in(d.n, 0.2, 3.0);
    law.x1_target = *vector_in(d.n, -1.0, 1.0);
    law.per_component = *rc::gen::arbitrary<bool>();
    const int m = law.per_component ? d.n : 1;
    law.gamma0 = *in_range(0.1, 5.0);
    law.k_min = *vector_in(m, 0.05, 1.0);
    law.k_max = law.k_min + *vector_in(m, 0.1, 5.0);
    law.k0 = law.k_min;
    law.varrho = *in_range(0.5, 0.99);
    law.tau = *in_range(0.01, 0.5);
    law.lambda = *in_range(0.0, 1.0);
    law.varsigma = *in_range(0.1, 2.0);
    law.cancel_known = *rc::gen::arbitrary<bool>();
    law.discretization =
        *rc::gen::element(asmc::Discretization::Explicit, asmc::Discretization::Implicit);
    Eigen::VectorXd z(m + d.n);
    for (int j = 0; j < m; ++j)
      z(j) = law.k_min(j) + *in_range(-0.2, 1.2) * (law.k_max(j) - law.k_min(j));
    z.tail(d.n) = *vector_in(d.n, -1.0, 1.0);
    check_law(law, law.cast<Interval>(), d.model, d.x, z, d.t, *in_range(1e-9, 1e-3));
    check_sampled(law, d.model, d.x, z, d.t, *in_range(1e-4, 1e-1));
  });
}

TEST_CASE("(2.23)-(2.26) regularized SMC: controller == law<double>, in law<Interval>",
          "[eq2.23][eq2.26][control][interval][law_identity]") {
  rc::prop("random laws, plants and states", [] {
    const Draw d = draw();
    asmc::RegularizedSmcLaw law;
    law.c = *vector_in(d.n, 0.2, 3.0);
    law.x1_target = *vector_in(d.n, -1.0, 1.0);
    law.xi_plus = *in_range(0.0, 2.0);
    law.rho = *in_range(0.1, 2.0);
    const double eps = *in_range(0.0, 0.5);
    law.epsilon = asmc::constant_epsilon(eps);
    law.fixed_gain = *rc::gen::arbitrary<bool>();
    law.k = *in_range(0.1, 5.0);
    auto lawI = law.cast<Interval>();
    lawI.epsilon = asmc::constant_epsilon(Interval(eps));
    const Eigen::VectorXd z(0);
    if (law.fixed_gain) {
      check_law(law, lawI, d.model, d.x, z, d.t, *in_range(1e-9, 1e-3));
    } else {
      // (2.26) reads the spectrum of g g^T (double): the interval law gets the point's gain,
      // so only the point box is claimed
      const int n = d.n;
      const auto p = asmc::make_law_point(law, d.model, VecN<double>(d.x.head(n)),
                                          VecN<double>(d.x.segment(n, n)), VecZ<double>(z), d.t);
      lawI.fixed_gain = true;
      lawI.k = Interval(law.gain(p, eps));
      check_law(law, lawI, d.model, d.x, z, d.t, 0.0);
    }
  });
}

TEST_CASE(
    "PID and single-neuron adaptive PID baselines: controller == law<double>, in "
    "law<Interval>",
    "[control][interval][law_identity]") {
  rc::prop("random gains, plants and states", [] {
    const Draw d = draw();
    asmc::PidLaw pid{{},
                     *vector_in(d.n, 0.0, 20.0),
                     *vector_in(d.n, 0.0, 5.0),
                     *vector_in(d.n, 0.0, 10.0),
                     *vector_in(d.n, -1.0, 1.0),
                     *rc::gen::arbitrary<bool>()};
    check_law(pid, pid.cast<Interval>(), d.model, d.x, *vector_in(d.n, -1.0, 1.0), d.t,
              *in_range(1e-9, 1e-3));
    asmc::AdaptivePidLaw apid;
    apid.x1_target = *vector_in(d.n, -1.0, 1.0);
    apid.K = *in_range(0.5, 20.0);
    apid.invert_g = *rc::gen::arbitrary<bool>();
    Eigen::VectorXd z(4 * d.n);
    z.head(d.n) = *vector_in(d.n, -1.0, 1.0);
    z.tail(3 * d.n) = *vector_in(3 * d.n, 0.1, 2.0);  // weights away from sum |w| = 0
    check_law(apid, apid.cast<Interval>(), d.model, d.x, z, d.t, *in_range(1e-9, 1e-3));
  });
}

TEST_CASE("5.1.2 low-pass / dirty-derivative SMC: controller == law<double>, in law<Interval>",
          "[control][interval][law_identity]") {
  rc::prop("random laws, plants, states and filter states", [] {
    const Draw d = draw();
    asmc::LowpassDifferentiatorSmcLaw law;
    law.smc = random_smc(d.n);
    law.smc.gain_mode = *rc::gen::element(asmc::SmcGainMode::Fixed, asmc::SmcGainMode::Bound);
    law.tau_prefilter = *in_range(0.005, 0.1);
    law.tau_derivative = *in_range(0.005, 0.1);
    asmc::LowpassDifferentiatorSmcLaw prepared = law;
    prepared.prepare(d.n);  // what the controller checks and completes
    const Eigen::VectorXd z = *vector_in(2 * d.n, -1.0, 1.0);
    check_law(prepared, prepared.cast<Interval>(), d.model, d.x, z, d.t, *in_range(1e-9, 1e-4));
  });
}

TEST_CASE(
    "(3.10)-(3.13) super-twisting observer with adaptive SMC: controller == law<double>, in "
    "law<Interval>",
    "[eq3.10][eq3.11][eq3.12][eq3.13][control][interval][law_identity]") {
  rc::prop("random laws, plants, states and observer states", [] {
    const Draw d = draw();
    asmc::ObserverSmcLaw law;
    auto& p = law.params;
    p.c = *vector_in(d.n, 0.2, 3.0);
    p.x1_target = *vector_in(d.n, -1.0, 1.0);
    p.p0 = *in_range(0.1, 2.0), p.p1 = *in_range(0.1, 2.0), p.p2 = *in_range(0.1, 2.0);
    p.alpha = *in_range(0.5, 50.0);
    p.gamma = *in_range(1.1, 20.0);
    p.rho = std::sqrt(p.p0 / 2) * *in_range(1.0, 2.0);
    p.eps = *in_range(0.05, 1.0);
    p.e2_plus = *in_range(0.0, 5.0), p.L_f = *in_range(0.0, 10.0), p.xi_plus = *in_range(0, 2.0);
    p.seed_gain = *rc::gen::arbitrary<bool>();
    // observer states around the plant state: e1 from 0 (Sign and sqrt||e1|| at their kinks)
    // to well away from it
    Eigen::VectorXd z(2 * d.n);
    z << d.x.head(d.n) + *in_range(0.0, 0.5) * *vector_in(d.n, -1.0, 1.0),
        *vector_in(d.n, -1.5, 1.5);
    check_law(law, law.cast<Interval>(), d.model, d.x, z, d.t, *in_range(1e-9, 1e-4));
    check_sampled(law, d.model, d.x, z, d.t, *in_range(1e-4, 1e-1));
  });
}
