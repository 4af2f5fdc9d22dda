// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/simulate.hpp"
#include "asmc/common/names.hpp"
#include "asmc/sim/closed_loop.hpp"
#include "ideal.hpp"
#include "stepper_engine.hpp"

#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_resize.hpp>  // dense output resizes its states
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/dense_output_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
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
    case Stepper::Rkf78:
      return "rkf78";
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
using Rkf78 =
    odeint::runge_kutta_fehlberg78<State, double, State, double, odeint::vector_space_algebra>;

/// Fixed-step RK4, controlled Dormand-Prince 5(4) and controlled Runge-Kutta-Fehlberg 7(8).
class ExplicitEngine final : public detail::StepperEngine {
 public:
  ExplicitEngine(const SimSettings& s, Rhs rhs, SimCounters& c)
      : s_(s),
        rhs_(std::move(rhs)),
        counters_(c),
        dopri_(odeint::make_controlled(s.abs_tol, s.rel_tol, Dopri5())),
        rkf78_(odeint::make_controlled(s.abs_tol, s.rel_tol, Rkf78())) {}

  void advance(State& x, double t0, double t1, int fixed_steps) override {
    if (s_.stepper == Stepper::Dopri5) {
      // by reference: odeint takes the system by value, and a copy of rhs_ copies its
      // buffers (allocations per step)
      detail::advance_controlled(dopri_, std::ref(rhs_), x, t0, t1, dt_, s_.h, counters_.steps,
                                 odeint::success);
      return;
    }
    if (s_.stepper == Stepper::Rkf78) {
      detail::advance_controlled(rkf78_, std::ref(rhs_), x, t0, t1, dt_, s_.h, counters_.steps,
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
  odeint::controlled_runge_kutta<Rkf78> rkf78_;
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

void plant_derivative(const SimProblem& p, const State& x, const Eigen::VectorXd& u, double t,
                      State& dx) {
  compute_plant_derivative(p, x, u, t, dx);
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
  if (s.dense_output && (s.mode != SimMode::Continuous || s.stepper != Stepper::Dopri5))
    throw std::invalid_argument(
        "simulate: dense_output needs mode continuous and stepper dopri5 (" + to_string(s.mode) +
        ", " + to_string(s.stepper) + " given)");
}

}  // namespace

namespace {

/// What the sampled and continuous loops share: the problem, the recording and the stop.
class Run {
 public:
  Run(const SimProblem& p, const SimSettings& s)
      : p(p),
        s(s),
        n(p.plant->dof()),
        n_samples(static_cast<long long>(std::llround(s.t_end / s.h))),
        names_(detail::state_names(*p.plant)),
        columns_(detail::record_columns(p)) {
    result.recording = Recording(columns_);
  }

  /// The measurement at t of the plant state xs (noise added).
  Measurement measure(double t, const State& xs) const {
    return Measurement{t, xs + noise_of(p.noise, xs.size(), t)};
  }
  /// One row: t, the plant state, the controller state, its signals and u.
  void record(double t, const State& xs, const Eigen::VectorXd& zs, const Eigen::VectorXd& us) {
    const Eigen::VectorXd sig = p.controller->signals(measure(t, xs), zs);
    Eigen::VectorXd row(static_cast<Eigen::Index>(columns_.size()));
    row << t, xs, zs, sig, us;
    result.recording.append(row);
    result.max_abs_u = std::max(result.max_abs_u, us.size() ? us.cwiseAbs().maxCoeff() : 0.0);
  }
  /// A row of continuous mode at the closed-loop state sx = (x, z): u of the controller there.
  void record_closed_loop(double t, const State& sx) {
    const Eigen::Index nz = sx.size() - 2 * n;
    Eigen::VectorXd u, dz;
    p.controller->evaluate(measure(t, sx.head(2 * n)), sx.tail(nz), u, dz);
    record(t, sx.head(2 * n), sx.tail(nz), u);
  }
  /// Whether the plant state x at t_now left the divergence bound (then the run stops there).
  bool diverged(double t_now, Eigen::Ref<const State> x) {
    const std::string why = divergence(x, s.divergence_bound, names_);
    if (why.empty()) return false;
    result.diverged = true;
    result.message = "diverged at t = " + std::to_string(t_now) + ": " + why;
    return true;
  }

  const SimProblem& p;
  const SimSettings& s;
  const int n;
  const long long n_samples;
  SimResult result;
  double t = 0;  // where the run is

 private:
  std::vector<std::string> names_, columns_;
};

/// Sampled mode: at t_k the controller samples the measurement, u_k is held over the period.
void run_sampled(Run& r, State& x, Eigen::VectorXd& z, Eigen::VectorXd& u) {
  const SimSettings& s = r.s;
  auto integ = make_engine(s, PlantRhs(r.p, u, &r.result.counters.rhs_calls), r.result.counters);
  Measurement m{0.0, State(2 * r.n)};
  Eigen::VectorXd z_before = z;
  for (long long k = 0; k < r.n_samples; ++k) {
    r.t = k * s.h;
    z_before = z;
    m.t = r.t;
    m.x = x;
    add_noise(r.p.noise, r.t, m.x);
    r.p.controller->sample(m, s.h, z, u);
    ++r.result.counters.samples;
    if (k % s.record_every == 0) r.record(r.t, x, z_before, u);
    integ->advance(x, r.t, (k + 1) * s.h, s.substeps);
    r.t = (k + 1) * s.h;
    if (r.diverged(r.t, x)) return;
  }
}

/// Continuous mode, steps cut at every t_k = k h (rk4: one step per period).
void run_continuous(Run& r, State& sx) {
  const SimSettings& s = r.s;
  // buffers sized once: the right-hand side allocates nothing per call
  auto integ = make_engine(s, ClosedLoopRhs(r.p, &r.result.counters.rhs_calls), r.result.counters);
  for (long long k = 0; k < r.n_samples; ++k) {
    r.t = k * s.h;
    if (k % s.record_every == 0) r.record_closed_loop(r.t, sx);
    integ->advance(sx, r.t, (k + 1) * s.h, 1);
    r.t = (k + 1) * s.h;
    if (r.diverged(r.t, sx.head(2 * r.n))) return;
  }
}

using DenseDopri5 = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<Dopri5>>;

/// Steps the dense stepper until it passes t_target (`land`: until it reaches it, the last
/// step shortened). False when the state diverged at a step end.
bool step_until(Run& r, DenseDopri5& dense, ClosedLoopRhs& rhs, double t_target, bool land) {
  while (t_target - dense.current_time() > 1e-14 * std::max(1.0, std::abs(t_target))) {
    if (land && dense.current_time() + dense.current_time_step() > t_target) {
      const State x = dense.current_state();
      dense.initialize(x, dense.current_time(), t_target - dense.current_time());
    }
    dense.do_step(std::ref(rhs));
    ++r.result.counters.steps;
    r.t = dense.current_time();
    if (r.diverged(r.t, dense.current_state().head(2 * r.n))) return false;
  }
  return true;
}

/// Continuous mode with `dense_output`: Dormand-Prince steps as its error control chooses,
/// the record grid read from its continuous extension, the last step landing on t_end.
void run_continuous_dense(Run& r, State& sx) {
  const SimSettings& s = r.s;
  ClosedLoopRhs rhs(r.p, &r.result.counters.rhs_calls);
  DenseDopri5 dense = odeint::make_dense_output(s.abs_tol, s.rel_tol, Dopri5());
  dense.initialize(sx, 0.0, s.h);
  State at(sx.size());
  bool going = true;
  for (long long k = 0; going && k < r.n_samples; k += s.record_every) {
    const double tk = k * s.h;
    going = step_until(r, dense, rhs, tk, false);
    if (!going) break;
    if (tk == dense.current_time())
      at = dense.current_state();
    else
      dense.calc_state(tk, at);
    r.record_closed_loop(tk, at);
  }
  const double t_end = r.n_samples * s.h;
  if (going && step_until(r, dense, rhs, t_end, true)) r.t = t_end;
  sx = dense.current_state();
}

}  // namespace

SimResult simulate(const SimProblem& p, const SimSettings& s) {
  validate(p, s);
  if (s.mode == SimMode::Ideal) return detail::simulate_ideal(p, s);
  const auto start = std::chrono::steady_clock::now();
  Run r(p, s);
  const Controller& ctrl = *p.controller;
  Eigen::VectorXd z = ctrl.initial_state();
  State x = p.x0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(r.n);
  try {
    if (s.mode == SimMode::Sampled) {
      run_sampled(r, x, z, u);
    } else {
      State sx(x.size() + z.size());
      sx << x, z;
      if (s.dense_output)
        run_continuous_dense(r, sx);
      else
        run_continuous(r, sx);
      x = sx.head(2 * r.n);
      z = sx.tail(z.size());
    }
  } catch (const std::runtime_error& e) {
    r.result.diverged = true;
    r.result.message =
        std::string("integration failed at t = ") + std::to_string(r.t) + ": " + e.what();
  }
  if (!r.result.diverged) {
    Eigen::VectorXd uu = u, dz;
    if (s.mode == SimMode::Continuous) ctrl.evaluate(r.measure(r.t, x), z, uu, dz);
    r.record(r.t, x, z, uu);
  }
  r.result.t_final = r.t;
  r.result.x_final = x;
  r.result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::move(r.result);
}

}  // namespace asmc
