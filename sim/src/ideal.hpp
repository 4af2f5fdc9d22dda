// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to sim/: what the sampled/continuous loop (simulate.cpp) and the ideal mode
// (ideal.cpp) share.
#include <Eigen/Dense>

#include "asmc/sim/simulate.hpp"

namespace asmc::detail {

/// The bounded, piecewise-constant measurement noise at time t.
Eigen::VectorXd noise_of(const MeasurementNoise& n, Eigen::Index size, double t);

/// The plant (2.1) with disturbance: dx = (x2, f + g u + xi) at time t.
void plant_derivative(const SimProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      double t, Eigen::VectorXd& dx);

/// The ideal (event-driven Filippov) mode of simulate(); p and s are already validated.
SimResult simulate_ideal(const SimProblem& p, const SimSettings& s);

}  // namespace asmc::detail
