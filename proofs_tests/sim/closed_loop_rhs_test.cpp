// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17, the closed loop's right-hand side: the plant's f and g are evaluated once per call
// and shared by plant and law (Plant::affine_terms, Controller::evaluate_known), with the
// same values as evaluating them separately; a diagonal g is divided through instead of
// factorized (solve_input_matrix); the dense-output record grid (`dense_output`) and the
// Runge-Kutta-Fehlberg 7(8) stepper (`rkf78`) agree with the cut-step Dormand-Prince run.
#include <rapidcheck.h>
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/closed_loop.hpp"
#include "asmc/sim/simulate.hpp"

using namespace asmc;

namespace {

/// The TSS behind Plant, counting how often f and g are asked for.
class CountingPlant final : public Plant {
 public:
  explicit CountingPlant(const Plant& inner) : inner_(inner) {}
  int dof() const override { return inner_.dof(); }
  VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const override {
    ++drifts;
    return inner_.drift(x1, x2, t);
  }
  MatN<double> input_matrix(const VecN<double>& x1, double t) const override {
    ++input_matrices;
    return inner_.input_matrix(x1, t);
  }
  void affine_terms(const VecN<double>& x1, const VecN<double>& x2, double t, VecN<double>& f,
                    MatN<double>& g) const override {
    ++pairs;
    inner_.affine_terms(x1, x2, t, f, g);
  }
  std::vector<std::string> coordinate_names() const override { return inner_.coordinate_names(); }
  mutable int drifts = 0, input_matrices = 0, pairs = 0;

 private:
  const Plant& inner_;
};

VecN<double> two(double a, double b) {
  return Eigen::Vector2d(a, b);
}

ConventionalSmcLaw boundary_layer_smc() {
  ConventionalSmcLaw law;
  law.c = two(1, 1);
  law.x1_target = two(0, 0);
  law.gain_mode = SmcGainMode::Bound;
  law.rho = 1.0;
  law.bound_L = std::sqrt(2.0);
  law.boundary_layer = 0.05;
  return law;
}

rc::Gen<double> angle() {
  return rc::gen::map(rc::gen::inRange(-3000, 3000), [](int i) { return i * 1e-3; });
}

}  // namespace

TEST_CASE("TSS affine_terms: f and g of (4.3) bit for bit as drift and input_matrix",
          "[sim][speed][4.3]") {
  const auto plant = make_tss_plant(Tss{});
  rc::prop("affine_terms(x1, x2) == (drift(x1, x2), input_matrix(x1))", [&] {
    const VecN<double> x1 = two(*angle(), *angle()), x2 = two(*angle(), *angle());
    VecN<double> f;
    MatN<double> g;
    plant->affine_terms(x1, x2, 0.0, f, g);
    RC_ASSERT((f.array() == plant->drift(x1, x2, 0.0).array()).all());
    RC_ASSERT((g.array() == plant->input_matrix(x1, 0.0).array()).all());
  });
}

TEST_CASE("hexapod affine_terms: f and G of (4.9) bit for bit as drift and input_matrix",
          "[sim][speed][4.9]") {
  for (const HexapodOrientation o :
       {HexapodOrientation::TaitBryanXYZ, HexapodOrientation::EulerZXZ}) {
    HexapodParameters p;
    p.orientation = o;
    const auto plant = make_hexapod_plant(p);
    rc::prop("affine_terms(q, q') == (drift(q, q'), input_matrix(q)), " + to_string(o), [&] {
      VecN<double> q(6), dq(6);
      for (int i = 0; i < 6; ++i) {
        q(i) = *angle() * (i < 3 ? 0.01 : 0.1);
        dq(i) = *angle();
      }
      q(2) += 0.41;                                             // near the working height
      q(4) += (o == HexapodOrientation::EulerZXZ ? 0.5 : 0.0);  // away from phi2 = 0 (z-x-z)
      VecN<double> f;
      MatN<double> g;
      plant->affine_terms(q, dq, 0.0, f, g);
      RC_ASSERT((f.array() == plant->drift(q, dq, 0.0).array()).all());
      RC_ASSERT((g.array() == plant->input_matrix(q, 0.0).array()).all());
    });
  }
}

TEST_CASE("solve_input_matrix: a diagonal g divides, a full g is solved, both g^{-1} v",
          "[control][speed]") {
  rc::prop("g solve_input_matrix(g, v) = v", [] {
    const int n = *rc::gen::inRange(1, 7);
    const bool diagonal = *rc::gen::arbitrary<bool>();
    MatN<double> g(n, n);
    VecN<double> v(n);
    for (int i = 0; i < n; ++i) {
      v(i) = *rc::gen::inRange(-1000, 1000) * 1e-2;
      for (int j = 0; j < n; ++j)
        g(i, j) = i == j ? *rc::gen::inRange(100, 1000) * 1e-2
                         : (diagonal ? 0.0 : *rc::gen::inRange(-10, 10) * 1e-2);
    }
    const VecN<double> x = solve_input_matrix(g, v);
    RC_ASSERT((g * x - v).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + v.cwiseAbs().maxCoeff()));
    if (diagonal) RC_ASSERT((x.array() == v.cwiseQuotient(g.diagonal()).array()).all());
  });
}

TEST_CASE("closed loop: one evaluation of f and g per right-hand-side call, shared by the law",
          "[sim][speed]") {
  const auto tss = make_tss_plant(Tss{});
  const CountingPlant plant(*tss);
  const ConventionalSmcController smc(plant, boundary_layer_smc());
  SimProblem p{&plant, &smc, SinusoidDisturbance{}, {}, Eigen::Vector4d(0.5, 0.3, 0.1, -0.2)};
  long long calls = 0;
  Eigen::VectorXd dx;
  SECTION("no noise: the law reads the plant's f and g, same u as evaluating them itself") {
    ClosedLoopRhs rhs(p, &calls);
    rhs(p.x0, dx, 0.25);
    CHECK(plant.pairs == 1);
    CHECK(plant.drifts == 0);
    CHECK(plant.input_matrices == 0);
    CHECK(calls == 1);
    // the same derivative as the plant under the u the controller computes on its own
    Eigen::VectorXd u, dz, expected;
    smc.evaluate(Measurement{0.25, p.x0}, {}, u, dz);
    compute_plant_derivative(p, p.x0, u, 0.25, expected);
    CHECK((dx.array() == expected.array()).all());
  }
  SECTION("measurement noise: the law is evaluated at another state and asks the plant there") {
    p.noise.amplitude = 1e-3;
    ClosedLoopRhs rhs(p, &calls);
    rhs(p.x0, dx, 0.25);
    CHECK(plant.pairs == 1);
    CHECK(plant.drifts == 1);
    CHECK(plant.input_matrices == 1);
  }
}

TEST_CASE("evaluate_known gives evaluate's u and dz for every law", "[sim][speed]") {
  const auto plant = make_tss_plant(Tss{});
  ObserverSmcLaw obs;
  obs.params = {two(2, 2), two(0.5, 0), 0.2, 1, 1, 20, 5, 0.4, 0.5, 2, 20, 1};
  const ObserverSmcController observer(*plant, obs);
  const ConventionalSmcController smc(*plant, boundary_layer_smc());
  const PidController pid(*plant, PidLaw{{}, two(10, 10), two(1, 1), two(5, 5), two(0.5, 0)});
  rc::prop("same u and dz", [&] {
    const Eigen::Vector4d x(*angle(), *angle(), *angle(), *angle());
    const VecN<double> x1 = x.head(2), x2 = x.tail(2);
    VecN<double> f;
    MatN<double> g;
    plant->affine_terms(x1, x2, 0.5, f, g);
    for (const Controller* c :
         {static_cast<const Controller*>(&observer), static_cast<const Controller*>(&smc),
          static_cast<const Controller*>(&pid)}) {
      Eigen::VectorXd z = c->initial_state();
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) += *angle();
      Eigen::VectorXd u1, dz1, u2, dz2;
      c->evaluate(Measurement{0.5, x}, z, u1, dz1);
      c->evaluate_known(Measurement{0.5, x}, z, PlantTerms{x1, x2, 0.5, f, g}, u2, dz2);
      RC_ASSERT((u1.array() == u2.array()).all());
      RC_ASSERT((dz1.array() == dz2.array()).all());
    }
  });
}

namespace {

SimResult tss_continuous(Stepper stepper, bool dense, double tol) {
  static const auto plant = make_tss_plant(Tss{});
  static const ConventionalSmcController smc(*plant, boundary_layer_smc());
  const SimProblem p{
      plant.get(), &smc, SinusoidDisturbance{}, {}, Eigen::Vector4d(0.5, 0.3, 0.0, 0.0)};
  SimSettings s;
  s.mode = SimMode::Continuous;
  s.stepper = stepper;
  s.dense_output = dense;
  s.t_end = 10.0;
  s.h = 0.01;
  s.abs_tol = s.rel_tol = tol;
  return simulate(p, s);
}

}  // namespace

TEST_CASE("dense output: the record grid read from Dormand-Prince's continuous extension",
          "[sim][speed][dense]") {
  const SimResult ref = tss_continuous(Stepper::Dopri5, false, 1e-12);
  for (double tol : {1e-8, 1e-10}) {
    const SimResult cut = tss_continuous(Stepper::Dopri5, false, tol);
    const SimResult dense = tss_continuous(Stepper::Dopri5, true, tol);
    INFO("tol " << tol << ": rhs calls cut " << cut.counters.rhs_calls << ", dense "
                << dense.counters.rhs_calls);
    REQUIRE_FALSE(dense.diverged);
    CHECK(dense.t_final == 10.0);
    // the same grid: 1001 rows at t = k h
    REQUIRE(dense.recording.rows() == cut.recording.rows());
    const std::size_t cols = dense.recording.columns().size();
    for (std::size_t k = 0; k < dense.recording.rows(); k += 37) {
      CHECK(dense.recording.at(k, 0) == cut.recording.at(k, 0));
      // as accurate on the grid (the extension is of order 4)
      for (std::size_t j = 1; j < cols; ++j)
        CHECK(std::abs(dense.recording.at(k, j) - ref.recording.at(k, j)) <=
              1000 * tol * (1.0 + std::abs(ref.recording.at(k, j))));
    }
    // no step cut at the 1000 record points: fewer right-hand-side calls
    CHECK(dense.counters.rhs_calls < cut.counters.rhs_calls);
    // as accurate at the end
    CHECK((dense.x_final - ref.x_final).cwiseAbs().maxCoeff() <= 100 * tol);
  }
}

TEST_CASE("rkf78: as accurate as dopri5 at a tight tolerance", "[sim][speed]") {
  const SimResult ref = tss_continuous(Stepper::Dopri5, false, 1e-12);
  const SimResult r = tss_continuous(Stepper::Rkf78, false, 1e-10);
  REQUIRE_FALSE(r.diverged);
  CHECK((r.x_final - ref.x_final).cwiseAbs().maxCoeff() <= 1e-8);
}

TEST_CASE("dense output needs continuous mode and dopri5", "[sim][speed]") {
  const auto plant = make_tss_plant(Tss{});
  const ConventionalSmcController smc(*plant, boundary_layer_smc());
  const SimProblem p{plant.get(), &smc, NoDisturbance{}, {}, Eigen::Vector4d(0.5, 0.3, 0, 0)};
  SimSettings s;
  s.dense_output = true;
  s.mode = SimMode::Sampled;
  CHECK_THROWS_WITH(simulate(p, s), Catch::Contains("dense_output needs mode continuous"));
  s.mode = SimMode::Continuous;
  s.stepper = Stepper::Rk4;
  CHECK_THROWS_WITH(simulate(p, s), Catch::Contains("rk4 given"));
}
