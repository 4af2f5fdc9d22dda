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
/// - `Ideal`: the exact (Filippov) solution, no chattering. The controller must have the
///   switching form of Controller::has_switching_form (u affine in Sign(sigma)); the closed
///   loop becomes a filippov::DiscontinuousSystem with the surfaces sigma_i(x) and one
///   switching input s_i in {-1, +1} per surface, integrated by
///   filippov::integrate_event_driven (dense Dormand-Prince, TOMS 748 event location,
///   sliding on the intersection of the surfaces with the equivalent control). `h` is the
///   recording grid; `stepper`/`substeps` are not used; noise must be 0 (sim/ideal.cpp).
///
/// Divergence (non-finite state or |x_i| beyond `divergence_bound`) stops the run; the
/// result is flagged partial with a message naming t and the state component.
#include <Eigen/Dense>
#include <string>

#include "asmc/control/controller.hpp"
#include "asmc/filippov/event_driven.hpp"
#include "asmc/model/disturbance.hpp"
#include "asmc/model/plant.hpp"
#include "asmc/sim/recorder.hpp"

namespace asmc {

enum class SimMode { Sampled, Continuous, Ideal };
/// rk4: fixed step. dopri5: controlled Dormand-Prince 5(4) (with `dense_output`, its
/// continuous extension gives the record grid). rosenbrock4: controlled stiff Rosenbrock
/// (Jacobian by central differences of the RHS). rkf78: controlled Runge-Kutta-Fehlberg
/// 7(8), for tight tolerances.
enum class Stepper { Rk4, Dopri5, Rosenbrock4, Rkf78 };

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
  long max_events = 100000;  // ideal mode: the event guard
  /// Continuous mode with dopri5 only: steps as the error control chooses (not cut at every
  /// t_k = k h), the recorded rows read from the stepper's dense output, the last step
  /// landing on t_end.
  bool dense_output = false;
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
  /// Ideal mode only: the event-driven run's report.
  struct IdealReport {
    std::string status;  // completed, zeno, max_events
    filippov::Counters counters;
    std::vector<filippov::Event> events;
    double max_surface_drift = 0;  // largest |sigma_i| on a sliding surface at a step end
    double reaching_time = -1;     // first time every surface is in the sliding set (-1: never)
    double zeno_time = -1;         // extrapolated accumulation time (-1: no Zeno)
  } ideal;
};

struct SimProblem {
  const Plant* plant = nullptr;
  const Controller* controller = nullptr;
  Disturbance disturbance = NoDisturbance{};
  MeasurementNoise noise;
  Eigen::VectorXd x0;  // (x1(0), x2(0))
};

/// Runs one simulation. Throws std::invalid_argument on inconsistent sizes or settings (in
/// ideal mode also for a controller without switching form or nonzero noise).
SimResult simulate(const SimProblem& problem, const SimSettings& settings);

}  // namespace asmc
