// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to sim/: what the sampled/continuous loop (simulate.cpp) and the ideal mode
// (ideal.cpp) share.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "asmc/sim/simulate.hpp"

namespace asmc::detail {

/// The bounded, piecewise-constant measurement noise at time t.
Eigen::VectorXd noise_of(const MeasurementNoise& n, Eigen::Index size, double t);
/// x += the noise at time t (no allocation).
void add_noise(const MeasurementNoise& n, double t, Eigen::Ref<Eigen::VectorXd> x);

/// The plant (2.1) with disturbance: dx = (x2, f + g u + xi) at time t.
void plant_derivative(const SimProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      double t, Eigen::VectorXd& dx);

/// The plant's state names: coordinates, then "d" + coordinates.
std::vector<std::string> state_names(const Plant& plant);
/// The recorder's columns: t, states, controller states, signals, u1..un.
std::vector<std::string> record_columns(const SimProblem& p);

/// The ideal (event-driven Filippov) mode of simulate(); p and s are already validated.
SimResult simulate_ideal(const SimProblem& p, const SimSettings& s);

}  // namespace asmc::detail
