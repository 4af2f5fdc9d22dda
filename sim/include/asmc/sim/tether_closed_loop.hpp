// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A chapter-5 controller, designed on the rigid model (4.3), closing the loop around the
/// flexible lumped-mass tether (issue 8, docs/flexible-tether.md "Closed loop"):
/// - sampled at period h: the controller sees the end-body angles (alpha unwrapped
///   continuously, beta, alpha', beta') of FlexibleTetherTpl::angles, plus the scenario's
///   measurement noise, and returns the torques u_k, held over [t_k, t_k + h);
/// - the held torque plus the disturbance torque D_rod(beta) xi (the acceleration xi of (2.1)
///   times the rod's mass matrix diag(I cos^2 beta, I)) acts as the force pair
///   FlexibleTetherTpl::end_force_pair, whose direction follows the end bodies inside the
///   interval;
/// - the tether is integrated over each interval by ROS2 on SuiteSparse KLU
///   (sparse_implicit.hpp) with one symbolic analysis for the whole run.
/// The result has the recorder columns of simulate() (t, alpha, beta, dalpha, dbeta,
/// controller states, signals, u1, u2), then tension_min, tension_max, slack_segments and
/// bend (the largest distance of a bead from the end-to-end line, divided by |d|).
#include <string>

#include "asmc/model/flexible_tether.hpp"
#include "asmc/sim/simulate.hpp"

namespace asmc {

struct FlexibleLoopSettings {
  /// The tether (lengths, masses, stiffness); see with_rod_inertia for the matched one.
  FlexibleTetherParameters tether;
  /// Tolerances of the ROS2 step control inside each sampling interval.
  double abs_tol = 1e-8;
  double rel_tol = 1e-6;
  /// Reported only: the inertia the controller was designed for (I_s of (4.3)) and whether
  /// the tether was matched to it ("matched") or is the physical one ("physical").
  double design_inertia = 0;
  std::string inertia = "physical";
};

/// Runs the sampled closed loop. `problem.plant` is the design model (its coordinate names
/// label the columns); problem.x0 = (alpha, beta, alpha', beta') at t = 0 starts the tether
/// with flexible_tether_initial_state. Only SimMode::Sampled; counters.steps are accepted
/// ROS2 steps, rhs_calls tether right-hand sides. Divergence (non-finite angles, |x_i| above
/// settings.divergence_bound, or ROS2 step-size underflow) stops the run, flagged partial.
/// \throws std::invalid_argument on sizes or settings simulate() would refuse, a plant of
///   dof != 2, or a mode other than sampled.
SimResult simulate_flexible(const SimProblem& problem, const SimSettings& settings,
                            const FlexibleLoopSettings& loop);

}  // namespace asmc
