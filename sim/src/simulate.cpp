// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/simulate.hpp"
#include "asmc/common/names.hpp"
#include "ideal.hpp"
#include "stepper_engine.hpp"

#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace odeint = boost::numeric::odeint;

namespace asmc {

std::string to_string(SimMode m) {
  return m == SimMode::Sampled ? "sampled" : (m == SimMode::Continuous ? "continuous" : "ideal");
}
std::string to_string(Stepper s) {
  switch (s) {
    case Stepper::Rk4:
      return "rk4";
    case Stepper::Dopri5:
      return "dopri5";
    default:
      return "rosenbrock4";
  }
}

namespace {

using detail::Rhs;
using detail::State;

using Rk4 = odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra>;
using Dopri5 =
    odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;

/// Fixed-step RK4 and controlled Dormand-Prince 5(4).
class ExplicitEngine final : public detail::StepperEngine {
 public:
  ExplicitEngine(const SimSettings& s, Rhs rhs, SimCounters& c)
      : s_(s),
        rhs_(std::move(rhs)),
        counters_(c),
        dopri_(odeint::make_controlled(s.abs_tol, s.rel_tol, Dopri5())) {}

  void advance(State& x, double t0, double t1, int fixed_steps) override {
    if (s_.stepper == Stepper::Dopri5) {
      // by reference: odeint takes the system by value, and a copy of rhs_ copies its
      // buffers (allocations per step)
      detail::advance_controlled(dopri_, std::ref(rhs_), x, t0, t1, dt_, s_.h, counters_.steps,
                                 odeint::success);
      return;
    }
    const double dt = (t1 - t0) / fixed_steps;
    for (int i = 0; i < fixed_steps; ++i) {
      rk4_.do_step(std::ref(rhs_), x, t0 + i * dt, dt);
      ++counters_.steps;
    }
  }

 private:
  const SimSettings& s_;
  Rhs rhs_;
  SimCounters& counters_;
  Rk4 rk4_;
  odeint::controlled_runge_kutta<Dopri5> dopri_;
  double dt_ = 0;
};

std::unique_ptr<detail::StepperEngine> make_engine(const SimSettings& s, Rhs rhs, SimCounters& c) {
  if (s.stepper == Stepper::Rosenbrock4)
    return detail::make_rosenbrock_engine({s.abs_tol, s.rel_tol, s.h, &c.steps}, std::move(rhs));
  return std::make_unique<ExplicitEngine>(s, std::move(rhs), c);
}

}  // namespace

namespace detail {

Eigen::VectorXd noise_of(const MeasurementNoise& n, Eigen::Index size, double t) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(size);
  add_noise(n, t, e);
  return e;
}

void add_noise(const MeasurementNoise& n, double t, Eigen::Ref<Eigen::VectorXd> x) {
  if (n.amplitude == 0.0) return;
  const auto k = static_cast<std::int64_t>(std::floor(t / n.hold_period));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x(i) += n.amplitude *
            BoundedRandomDisturbance::unit_noise(n.seed, static_cast<std::uint64_t>(i), k);
}

/// x2' of (2.1) for the plant state x = (x1, x2) under input u at time t.
void plant_derivative(const SimProblem& p, const State& x, const Eigen::VectorXd& u, double t,
                      State& dx) {
  const int n = p.plant->dof();
  const VecN<double> x1 = x.head(n), x2 = x.segment(n, n);
  const VecN<double> xi = evaluate(p.disturbance, x1, x2, t);
  const VecN<double> un = u;
  dx.resize(2 * n);
  dx.head(n) = x2;
  dx.segment(n, n) = p.plant->drift(x1, x2, t) + p.plant->input_matrix(x1, t) * un + xi;
}

std::vector<std::string> state_names(const Plant& plant) {
  std::vector<std::string> names;
  for (const auto& c : plant.coordinate_names()) names.push_back(c);
  for (const auto& c : plant.coordinate_names()) names.push_back("d" + c);
  return names;
}

std::vector<std::string> record_columns(const SimProblem& p) {
  std::vector<std::string> columns{"t"};
  for (const auto& c : state_names(*p.plant)) columns.push_back(c);
  for (const auto& c : p.controller->state_names()) columns.push_back(c);
  for (const auto& c : p.controller->signal_names()) columns.push_back(c);
  for (const auto& c : numbered_names("u", p.plant->dof())) columns.push_back(c);
  return columns;
}

}  // namespace detail

namespace {

using detail::add_noise;
using detail::noise_of;
using detail::plant_derivative;

std::string divergence(Eigen::Ref<const State> x, double bound,
                       const std::vector<std::string>& names) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x(i)) || std::abs(x(i)) > bound) {
      std::ostringstream os;
      os << "state " << names[static_cast<std::size_t>(i)] << " = " << x(i)
         << (std::isfinite(x(i)) ? " exceeds the divergence bound " + std::to_string(bound)
                                 : " is not finite");
      return os.str();
    }
  }
  return {};
}

void validate(const SimProblem& p, const SimSettings& s) {
  if (p.plant == nullptr || p.controller == nullptr)
    throw std::invalid_argument("simulate: plant and controller are required");
  const int n = p.plant->dof();
  if (p.controller->dof() != n)
    throw std::invalid_argument("simulate: controller dof " + std::to_string(p.controller->dof()) +
                                " != plant dof " + std::to_string(n));
  if (p.x0.size() != 2 * n)
    throw std::invalid_argument("simulate: initial state has " + std::to_string(p.x0.size()) +
                                " components, expected " + std::to_string(2 * n));
  if (!(s.t_end > 0) || !(s.h > 0) || s.substeps < 1 || s.record_every < 1)
    throw std::invalid_argument("simulate: t_end, h, substeps and record_every must be > 0");
}

}  // namespace

SimResult simulate(const SimProblem& p, const SimSettings& s) {
  validate(p, s);
  if (s.mode == SimMode::Ideal) return detail::simulate_ideal(p, s);
  const auto start = std::chrono::steady_clock::now();
  const int n = p.plant->dof();
  const Controller& ctrl = *p.controller;
  const std::vector<std::string> names = detail::state_names(*p.plant);
  const std::vector<std::string> columns = detail::record_columns(p);

  SimResult result;
  result.recording = Recording(columns);
  Eigen::VectorXd z = ctrl.initial_state();
  const Eigen::Index nz = z.size();
  State x = p.x0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);

  auto measure = [&](double t, const State& xs) {
    return Measurement{t, xs + noise_of(p.noise, xs.size(), t)};
  };
  auto record = [&](double t, const State& xs, const Eigen::VectorXd& zs,
                    const Eigen::VectorXd& us) {
    const Eigen::VectorXd sig = ctrl.signals(measure(t, xs), zs);
    Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
    row << t, xs, zs, sig, us;
    result.recording.append(row);
    result.max_abs_u = std::max(result.max_abs_u, us.size() ? us.cwiseAbs().maxCoeff() : 0.0);
  };

  const long long n_samples = static_cast<long long>(std::llround(s.t_end / s.h));
  double t = 0;
  try {
    if (s.mode == SimMode::Sampled) {
      auto integ = make_engine(
          s,
          [&](const State& xs, State& dx, double tt) {
            ++result.counters.rhs_calls;
            plant_derivative(p, xs, u, tt, dx);
          },
          result.counters);
      Measurement m{0.0, State(2 * n)};
      Eigen::VectorXd z_before = z;
      for (long long k = 0; k < n_samples; ++k) {
        t = k * s.h;
        z_before = z;
        m.t = t;
        m.x = x;
        add_noise(p.noise, t, m.x);
        ctrl.sample(m, s.h, z, u);
        ++result.counters.samples;
        if (k % s.record_every == 0) record(t, x, z_before, u);
        integ->advance(x, t, (k + 1) * s.h, s.substeps);
        const std::string why = divergence(x, s.divergence_bound, names);
        if (!why.empty()) {
          result.diverged = true;
          result.message = "diverged at t = " + std::to_string((k + 1) * s.h) + ": " + why;
          t = (k + 1) * s.h;
          break;
        }
        t = (k + 1) * s.h;
      }
    } else {
      State sx(2 * n + nz);
      sx << x, z;
      auto integ = make_engine(
          s,
          // buffers sized once: the right-hand side allocates nothing per call
          [&, m = Measurement{0.0, State(2 * n)}, zz = Eigen::VectorXd(nz), uu = Eigen::VectorXd(n),
           dz = Eigen::VectorXd(nz), plant_state = State(2 * n),
           dplant = State(2 * n)](const State& xs, State& dx, double tt) mutable {
            ++result.counters.rhs_calls;
            m.t = tt;
            m.x = xs.head(2 * n);
            add_noise(p.noise, tt, m.x);
            zz = xs.tail(nz);
            ctrl.evaluate(m, zz, uu, dz);
            plant_state = xs.head(2 * n);
            plant_derivative(p, plant_state, uu, tt, dplant);
            dx.resize(xs.size());
            dx.head(2 * n) = dplant;
            dx.tail(nz) = dz;
          },
          result.counters);
      for (long long k = 0; k < n_samples; ++k) {
        t = k * s.h;
        if (k % s.record_every == 0) {
          Eigen::VectorXd uu, dz;
          ctrl.evaluate(measure(t, sx.head(2 * n)), sx.tail(nz), uu, dz);
          record(t, sx.head(2 * n), sx.tail(nz), uu);
        }
        integ->advance(sx, t, (k + 1) * s.h, 1);
        const std::string why = divergence(sx.head(2 * n), s.divergence_bound, names);
        t = (k + 1) * s.h;
        if (!why.empty()) {
          result.diverged = true;
          result.message = "diverged at t = " + std::to_string(t) + ": " + why;
          break;
        }
      }
      x = sx.head(2 * n);
      z = sx.tail(nz);
    }
  } catch (const std::runtime_error& e) {
    result.diverged = true;
    result.message =
        std::string("integration failed at t = ") + std::to_string(t) + ": " + e.what();
  }
  if (!result.diverged) {
    Eigen::VectorXd uu = u, dz;
    if (s.mode == SimMode::Continuous) ctrl.evaluate(measure(t, x), z, uu, dz);
    record(t, x, z, uu);
  }
  result.t_final = t;
  result.x_final = x;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace asmc
