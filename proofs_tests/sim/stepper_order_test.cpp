// SPDX-License-Identifier: GPL-3.0-or-later
// Convergence order of every stepper of sim/ (STYLE A.10, as odeint tests its steppers):
// the error at t_end with step h and h/2 on a smooth oscillator with a closed-form solution
// gives p = log2(e(h) / e(h/2)); rk4 4, dopri5 5, rkf78 8, rosenbrock4 4 (odeint's documented
// orders), ROS2 2 (docs/flexible-tether.md), each within +-0.3. The oscillator is forced
// (q'' = -q + sin 2t: the right-hand side depends on t, as with every time-dependent
// disturbance) and free (autonomous). With Boost 1.74's coefficient table rosenbrock4 is
// order 4 only on the free one and 0.99 on the forced one (the sign of d4, docs/simulate.md
// "Steppers"); sim/ passes the corrected RODAS4 table, and the forced case checks it.
//
// The controlled steppers run with tolerances no error reaches, so every step is accepted
// and each sample interval [k h, (k+1) h) is exactly one step of h (checked: steps ==
// samples). That makes them fixed-step methods whose order can be seen.
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/sim/simulate.hpp"
#include "asmc/sim/sparse_implicit.hpp"

using namespace asmc;

namespace {

constexpr double kTEnd = 2.0;

/// q'' = -q + a sin 2t, q(0) = 1, q'(0) = 0: q = cos t + a (2/3 sin t - 1/3 sin 2t).
Eigen::Vector2d exact(double t, double a) {
  return {std::cos(t) + a * (2.0 / 3.0 * std::sin(t) - std::sin(2 * t) / 3.0),
          -std::sin(t) + a * (2.0 / 3.0 * std::cos(t) - 2.0 / 3.0 * std::cos(2 * t))};
}

PlantAdapter<LinearAffinePlant> unit_oscillator() {
  MatN<double> K(1, 1), B(1, 1), g(1, 1);
  K << 1;
  B << 0;
  g << 1;
  return {LinearAffinePlant(K, B, g), {"q"}};
}

/// ||x(t_end) - exact|| of the simulator with `stepper` at step h (one step per sample),
/// forcing amplitude a.
double simulator_error(Stepper stepper, double h, double a = 1.0) {
  const auto plant = unit_oscillator();
  ZeroController zero(1);
  SinusoidDisturbance forcing;
  forcing.amplitude = a;
  forcing.frequency = 2.0;
  const SimProblem p{&plant, &zero, forcing, {}, Eigen::Vector2d(1.0, 0.0)};
  SimSettings s;
  s.mode = SimMode::Sampled;
  s.stepper = stepper;
  s.t_end = kTEnd;
  s.h = h;
  s.substeps = 1;
  s.abs_tol = s.rel_tol = 1e30;  // every step accepted: a fixed-step method
  const SimResult r = simulate(p, s);
  INFO(to_string(stepper) << " h = " << h);
  REQUIRE_FALSE(r.diverged);
  REQUIRE(r.counters.steps == r.counters.samples);  // one step of h per sample
  return (r.x_final - exact(kTEnd, a)).norm();
}

/// The same problem in first-order form for ROS2, fixed steps of h.
double ros2_error(double h) {
  using Sparse = SparseOdeSystem::Sparse;
  Sparse a(2, 2);
  std::vector<Eigen::Triplet<double, int>> t{{0, 0, 0.0}, {0, 1, 1.0}, {1, 0, -1.0}, {1, 1, 0.0}};
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  SparseOdeSystem sys;
  sys.pattern = a;
  sys.rhs = [a](double tt, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx = a * x;
    dx(1) += std::sin(2 * tt);
  };
  sys.jacobian = [a](double, const Eigen::VectorXd&, Sparse& J) { J = a; };
  SparseRosenbrock stepper(sys);
  const int n = static_cast<int>(std::lround(kTEnd / h));
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0), next;
  for (int i = 0; i < n; ++i) {
    stepper.step(i * h, x, h, next, 1.0, 0.0);
    x = next;
  }
  return (x - exact(kTEnd, 1.0)).norm();
}

double order(double e_h, double e_half) {
  return std::log2(e_h / e_half);
}

}  // namespace

TEST_CASE("sim steppers: rk4 converges at order 4", "[sim][order]") {
  const double p = order(simulator_error(Stepper::Rk4, 0.1), simulator_error(Stepper::Rk4, 0.05));
  CHECK(p == Approx(4.0).margin(0.3));
}

TEST_CASE("sim steppers: dopri5 converges at order 5", "[sim][order]") {
  const double p =
      order(simulator_error(Stepper::Dopri5, 0.2), simulator_error(Stepper::Dopri5, 0.1));
  CHECK(p == Approx(5.0).margin(0.3));
}

TEST_CASE("sim steppers: rkf78 converges at order 8 at least", "[sim][order]") {
  // odeint advances with the 8th-order solution; on this oscillator the error falls at
  // about 9 (errors 9.0e-9 and 1.7e-11 at h = 0.5 and 0.25; at h = 0.125, 3.5e-14, round-off
  // takes over)
  const double p =
      order(simulator_error(Stepper::Rkf78, 0.5), simulator_error(Stepper::Rkf78, 0.25));
  CHECK(p >= 7.7);
  CHECK(p <= 9.5);
}

TEST_CASE("sim steppers: rosenbrock4 converges at order 4 on an autonomous ODE", "[sim][order]") {
  const double p = order(simulator_error(Stepper::Rosenbrock4, 0.1, 0.0),
                         simulator_error(Stepper::Rosenbrock4, 0.05, 0.0));
  CHECK(p == Approx(4.0).margin(0.3));
}

TEST_CASE("sim steppers: rosenbrock4 converges at order 4 on a forced (time-dependent) ODE",
          "[sim][order]") {
  const double p = order(simulator_error(Stepper::Rosenbrock4, 0.1),
                         simulator_error(Stepper::Rosenbrock4, 0.05));
  CHECK(p == Approx(4.0).margin(0.3));
}

TEST_CASE("sim steppers: ROS2 (sparse_implicit) converges at order 2", "[sim][order][sparse]") {
  const double p = order(ros2_error(0.05), ros2_error(0.025));
  CHECK(p == Approx(2.0).margin(0.3));
}
