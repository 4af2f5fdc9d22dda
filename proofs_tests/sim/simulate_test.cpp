// SPDX-License-Identifier: GPL-3.0-or-later
// The shared simulator against closed forms: harmonic oscillator (free motion), double
// integrator under a held constant input (zero-order hold is exact), divergence detection.
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/sim/simulate.hpp"

using namespace asmc;

namespace {

/// u = constant, sampled or continuous: a static law with one internal state that
/// integrates 1 (dz/dt = 1), so the recorded z must equal t.
class ConstantInput final : public Controller {
 public:
  ConstantInput(int n, double value) : n_(n), value_(value) {}
  std::string name() const override { return "constant"; }
  int dof() const override { return n_; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Zero(1); }
  std::vector<std::string> state_names() const override { return {"clock"}; }
  void evaluate(const Measurement&, const Eigen::VectorXd&, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override {
    u = Eigen::VectorXd::Constant(n_, value_);
    dz = Eigen::VectorXd::Ones(1);
  }

 private:
  int n_;
  double value_;
};

PlantAdapter<LinearAffinePlant> oscillator(double w2) {
  MatN<double> K(1, 1), B(1, 1), g(1, 1);
  K << w2;
  B << 0;
  g << 1;
  return {LinearAffinePlant(K, B, g), {"q"}};
}

}  // namespace

TEST_CASE("simulator: free harmonic oscillator matches cos(w t) for every stepper and mode",
          "[sim]") {
  const auto plant = oscillator(4.0);  // w = 2
  ZeroController zero(1);
  SimProblem p{&plant, &zero, NoDisturbance{}, {}, Eigen::Vector2d(1.0, 0.0)};
  for (auto mode : {SimMode::Sampled, SimMode::Continuous}) {
    for (auto stepper : {Stepper::Rk4, Stepper::Dopri5, Stepper::Rosenbrock4}) {
      SimSettings s;
      s.mode = mode;
      s.stepper = stepper;
      s.t_end = 5.0;
      s.h = 1e-3;
      s.abs_tol = s.rel_tol = 1e-11;
      const SimResult r = simulate(p, s);
      INFO(to_string(mode) << " " << to_string(stepper));
      REQUIRE_FALSE(r.diverged);
      CHECK(r.t_final == Approx(5.0));
      CHECK(r.x_final(0) == Approx(std::cos(10.0)).margin(1e-7));
      CHECK(r.x_final(1) == Approx(-2.0 * std::sin(10.0)).margin(1e-7));
      CHECK(r.counters.rhs_calls > 0);
      CHECK(r.recording.rows() == 5001);
    }
  }
}

TEST_CASE("simulator: zero-order hold of a constant input is exact on a double integrator",
          "[sim]") {
  const auto plant = oscillator(0.0);
  ConstantInput c(1, 2.0);
  SimProblem p{&plant, &c, NoDisturbance{}, {}, Eigen::Vector2d(0.5, -1.0)};
  SimSettings s;
  s.t_end = 3.0;
  s.h = 0.01;
  s.record_every = 10;
  const SimResult r = simulate(p, s);
  // q = q0 + v0 t + u t^2 / 2
  CHECK(r.x_final(0) == Approx(0.5 - 3.0 + 9.0).epsilon(1e-10));
  CHECK(r.x_final(1) == Approx(-1.0 + 6.0).epsilon(1e-10));
  // decimation: one row in 10 samples, plus the final row
  CHECK(r.recording.rows() == 31);
  const auto clock = r.recording.column("clock"), t = r.recording.column("t");
  CHECK((clock - t).cwiseAbs().maxCoeff() < 1e-9);  // sampled Euler of dz/dt = 1 is exact
}

TEST_CASE("simulator: divergence stops the run with t and the state named", "[sim]") {
  const auto plant = oscillator(-100.0);  // unstable: q'' = 100 q
  ZeroController zero(1);
  SimProblem p{&plant, &zero, NoDisturbance{}, {}, Eigen::Vector2d(1.0, 0.0)};
  SimSettings s;
  s.t_end = 10.0;
  s.h = 1e-3;
  s.divergence_bound = 1e6;
  const SimResult r = simulate(p, s);
  REQUIRE(r.diverged);
  CHECK(r.t_final < 2.0);  // e^{10 t} > 1e6 near t = 1.4
  CHECK(r.t_final > 1.0);
  CHECK(r.message.find("diverged at t = ") == 0);
  CHECK(r.message.find("exceeds the divergence bound") != std::string::npos);
}

TEST_CASE("simulator: inconsistent problems are refused", "[sim]") {
  const auto plant = oscillator(1.0);
  ZeroController two(2);
  SimProblem p{&plant, &two, NoDisturbance{}, {}, Eigen::Vector2d(1.0, 0.0)};
  CHECK_THROWS_AS(simulate(p, SimSettings{}), std::invalid_argument);
  ZeroController one(1);
  p.controller = &one;
  p.x0 = Eigen::Vector3d(1, 2, 3);
  CHECK_THROWS_AS(simulate(p, SimSettings{}), std::invalid_argument);
}
