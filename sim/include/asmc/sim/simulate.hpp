// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The shared simulator (SPEC 3): plant (2.1) + controller + disturbance + measurement
/// noise, integrated with Boost.Odeint on Eigen states.
///
/// Modes:
/// - `Sampled`: digital control. At t_k = k h the controller sees the (noisy) measured
///   state, returns u_k (zero-order hold) and advances its internal state; the plant is
///   integrated accurately over [t_k, t_k + h) with u_k held.
/// - `Continuous`: plant and controller state in one ODE, sign() inside the right-hand
///   side, fixed step h: shows numerical chattering at the step scale.
/// - `Ideal`: event-driven sliding through filippov/ (not in this header yet).
///
/// Divergence (non-finite state or |x_i| beyond `divergence_bound`) stops the run; the
/// result is flagged partial with a message naming t and the state component.
#include <Eigen/Dense>
#include <string>

#include "asmc/control/controller.hpp"
#include "asmc/model/disturbance.hpp"
#include "asmc/model/plant.hpp"
#include "asmc/sim/recorder.hpp"

namespace asmc {

enum class SimMode { Sampled, Continuous };
/// rk4: fixed step. dopri5: controlled Dormand-Prince 5(4) with dense output.
/// rosenbrock4: controlled stiff Rosenbrock (Jacobian by central differences of the RHS).
enum class Stepper { Rk4, Dopri5, Rosenbrock4 };

std::string to_string(SimMode m);
std::string to_string(Stepper s);

/// Bounded measurement noise on the measured state (x1 and x2), piecewise constant.
struct MeasurementNoise {
  double amplitude = 0.0;
  double hold_period = 1e-3;
  std::uint64_t seed = 7;
};

struct SimSettings {
  SimMode mode = SimMode::Sampled;
  Stepper stepper = Stepper::Dopri5;
  double t_end = 10.0;
  double h = 1e-3;         // sampling period (sampled) or fixed step (continuous)
  int substeps = 4;        // rk4 steps per sample in sampled mode
  double abs_tol = 1e-10;  // controlled steppers
  double rel_tol = 1e-10;
  int record_every = 1;  // record one sample in record_every
  double divergence_bound = 1e8;
};

struct SimCounters {
  long long steps = 0;      // accepted integrator steps
  long long rhs_calls = 0;  // plant right-hand-side evaluations
  long long samples = 0;    // controller updates (sampled mode)
};

struct SimResult {
  Recording recording;
  SimCounters counters;
  double wall_time_s = 0;
  bool diverged = false;
  std::string message;  // why the run stopped early, if it did
  double t_final = 0;
  Eigen::VectorXd x_final;  // plant state (x1, x2)
  double max_abs_u = 0;
};

struct SimProblem {
  const Plant* plant = nullptr;
  const Controller* controller = nullptr;
  Disturbance disturbance = NoDisturbance{};
  MeasurementNoise noise;
  Eigen::VectorXd x0;  // (x1(0), x2(0))
};

/// Runs one simulation. Throws std::invalid_argument on inconsistent sizes or settings.
SimResult simulate(const SimProblem& problem, const SimSettings& settings);

}  // namespace asmc
