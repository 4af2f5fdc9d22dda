// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// simulate_flexible: a sampled controller on the flexible tether (tether_closed_loop.hpp).
#include "asmc/sim/tether_closed_loop.hpp"
#include "ideal.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "asmc/sim/sparse_implicit.hpp"

namespace asmc {

namespace {

void validate(const SimProblem& p, const SimSettings& s) {
  if (p.plant == nullptr || p.controller == nullptr)
    throw std::invalid_argument("flexible tether: plant and controller are required");
  if (p.plant->dof() != 2 || p.controller->dof() != 2 || p.x0.size() != 4)
    throw std::invalid_argument(
        "flexible tether: the design plant, the controller and x0 must "
        "have the two angles (alpha, beta) of the TSS");
  if (s.mode != SimMode::Sampled)
    throw std::invalid_argument("flexible tether: only the sampled mode is supported");
  if (!(s.t_end > 0) || !(s.h > 0) || s.record_every < 1)
    throw std::invalid_argument("flexible tether: t_end, h and record_every must be > 0");
}

/// The disturbance of (2.1), an acceleration, as the generalized force D_rod(beta) xi.
Eigen::Vector2d disturbance_torque(const SimProblem& p, double inertia, const Eigen::Vector4d& a,
                                   double t) {
  const VecN<double> x1 = a.head<2>(), x2 = a.tail<2>();
  const VecN<double> xi = evaluate(p.disturbance, x1, x2, t);
  const double cb = std::cos(a(1));
  return {inertia * cb * cb * xi(0), inertia * xi(1)};
}

/// Largest distance of a node from the end-to-end line, relative to the line's length.
double bend(const FlexibleTether& m, const Eigen::VectorXd& x) {
  const Eigen::Vector3d d = m.end_vector(x);
  const Eigen::Vector3d e = d.normalized();
  double worst = 0;
  for (int i = 1; i < m.segments(); ++i)
    worst = std::max(worst, (x.segment<3>(6 * i) - x.head<3>()).cross(e).norm());
  return worst / d.norm();
}

/// Tension and shape columns appended to the recorder's.
Eigen::Vector4d tether_columns(const FlexibleTether& m, const Eigen::VectorXd& x) {
  const Eigen::VectorXd tension = m.tensions(x);
  return {tension.minCoeff(), tension.maxCoeff(), double((tension.array() == 0.0).count()),
          bend(m, x)};
}

std::string divergence(const Eigen::Vector4d& a, double bound) {
  if (!a.allFinite()) return "the end-body angles are not finite";
  if (a.cwiseAbs().maxCoeff() > bound)
    return "an end-body angle or rate exceeds the divergence bound " + std::to_string(bound);
  return {};
}

/// The tether under the torques u + disturbance, u held between samples (the closures read
/// `u`, `angle_state` and the counter by reference).
template <class AngleState>
SparseOdeSystem held_input_system(const SimProblem& p, const FlexibleTether& model,
                                  const Eigen::VectorXd& u, const AngleState& angle_state,
                                  long long& rhs_calls) {
  SparseOdeSystem system;
  system.pattern = model.jacobian_pattern();
  system.rhs = [&p, &model, &u, &angle_state, &rhs_calls, inertia = model.rod_inertia()](
                   double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    ++rhs_calls;
    const Eigen::Vector2d tau = u + disturbance_torque(p, inertia, angle_state(x, t), t);
    const Eigen::Vector3d f = model.end_force_pair(x, tau);
    model.derivative(x, dx, -f, f);
  };
  // The force pair's dependence on x is left out of J: ROS2 keeps order 2 with any J.
  system.jacobian = [&model](double, const Eigen::VectorXd& x, SparseOdeSystem::Sparse& J) {
    model.jacobian(x, J);
  };
  return system;
}

}  // namespace

SimResult simulate_flexible(const SimProblem& p, const SimSettings& s,
                            const FlexibleLoopSettings& loop) {
  validate(p, s);
  const auto start = std::chrono::steady_clock::now();
  const FlexibleTether model(loop.tether);
  const Controller& ctrl = *p.controller;
  std::vector<std::string> columns = detail::record_columns(p);
  for (const char* c : {"tension_min", "tension_max", "slack_segments", "bend"})
    columns.emplace_back(c);
  SimResult result;
  result.recording = Recording(columns);

  Eigen::VectorXd z = ctrl.initial_state();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  Eigen::Vector4d angles = p.x0;  // at the last sampling instant, alpha unwrapped
  auto angle_state = [&](const Eigen::VectorXd& x, double t) {
    Eigen::Vector4d a = model.angles(x, t);
    a(0) = angles(0) + std::remainder(a(0) - angles(0), 2 * std::numbers::pi);
    return a;
  };
  SparseRosenbrock stepper(held_input_system(p, model, u, angle_state, result.counters.rhs_calls));
  SparseImplicitSettings interval;
  interval.abs_tol = loop.abs_tol;
  interval.rel_tol = loop.rel_tol;
  interval.record_every = s.h;
  auto record = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& zs) {
    const Measurement m{t, angles + detail::noise_of(p.noise, 4, t)};
    const Eigen::VectorXd sig = ctrl.signals(m, zs);
    Eigen::VectorXd row(Eigen::Index(columns.size()));
    row << t, angles, zs, sig, u, tether_columns(model, x);
    result.recording.append(row);
    result.max_abs_u = std::max(result.max_abs_u, u.cwiseAbs().maxCoeff());
  };

  Eigen::VectorXd x = flexible_tether_initial_state(model, p.x0);
  const long long n_samples = std::llround(s.t_end / s.h);
  double t = 0, h0 = s.h;
  for (long long k = 0; k < n_samples; ++k) {
    t = double(k) * s.h;
    const Eigen::VectorXd z_before = z;
    ctrl.sample(Measurement{t, angles + detail::noise_of(p.noise, 4, t)}, s.h, z, u);
    ++result.counters.samples;
    if (k % s.record_every == 0) record(t, x, z_before);
    interval.t_end = double(k + 1) * s.h;
    interval.h0 = h0;
    const SparseImplicitResult r =
        integrate_sparse_implicit(stepper, x, t, interval, [](double, const Eigen::VectorXd&) {});
    result.counters.steps += r.counters.steps;
    h0 = std::min(s.h, 1.5 * s.h / double(std::max(1L, r.counters.steps)));
    x = r.x;
    std::string why = r.failed ? r.message : std::string();
    if (why.empty()) {
      angles = angle_state(x, interval.t_end);
      why = divergence(angles, s.divergence_bound);
    }
    t = r.t;
    if (!why.empty()) {
      result.diverged = true;
      result.message = "diverged at t = " + std::to_string(t) + ": " + why;
      break;
    }
  }
  if (!result.diverged) record(t, x, z);
  result.t_final = t;
  result.x_final = angles;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace asmc
