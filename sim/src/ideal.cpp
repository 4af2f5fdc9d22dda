// SPDX-License-Identifier: GPL-3.0-or-later
// The `ideal` mode of simulate(): the closed loop plant (2.1) + a law with a Sign(sigma)
// switching form as a filippov::DiscontinuousSystem, integrated event-driven (exact sliding).
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "asmc/common/errors.hpp"
#include "asmc/filippov/constructions.hpp"
#include "ideal.hpp"

namespace asmc::detail {
namespace {

namespace fl = asmc::filippov;

/// The closed-loop state X = (x, z): the plant state x = (x1, x2) and the controller's
/// internal states z. X' = (x2, f + g u(s) + xi, z'(s)) with s_i = Sign(sigma_i(x)): surface i
/// is sigma_i, switching input i is s_i with s^- = -1 (sigma_i < 0) and s^+ = +1. The weight
/// lambda_i of (2.31)/(2.36) is s_i = 2 lambda_i - 1. The plant is affine in u and the law
/// (u and z') affine in s, so the field is jointly affine in lambda: Filippov's multilinear
/// selection and Utkin's equivalent control coincide, and d f / d lambda_i is the exact
/// difference of the two corner fields. On the sliding set the internal states (e.g. the
/// filter of (2.17)-(2.18)) are driven by the equivalent value 2 lambda - 1 of Sign(sigma).
class ClosedLoop final : public fl::DiscontinuousSystem {
 public:
  ClosedLoop(const SimProblem& p, std::vector<std::string> names)
      : p_(p),
        n_(p.plant->dof()),
        nz_(static_cast<int>(p.controller->initial_state().size())),
        names_(std::move(names)) {}

  int dimension() const override { return 2 * n_ + nz_; }
  int surface_count() const override { return n_; }
  void surfaces(double, const fl::Vec& x, fl::Vec& h) const override {
    fl::Mat G;
    p_.controller->switching_surfaces(x.head(2 * n_), h, G);
  }
  void surface_gradients(double, const fl::Vec& x, fl::Mat& G) const override {
    fl::Vec h;
    fl::Mat Gx;
    p_.controller->switching_surfaces(x.head(2 * n_), h, Gx);
    G = fl::Mat::Zero(n_, dimension());  // sigma does not depend on z
    G.leftCols(2 * n_) = Gx;
  }
  void field(double t, const fl::Vec& x, unsigned pattern, fl::Vec& dx) const override {
    fl::Vec s(n_);
    for (int i = 0; i < n_; ++i) s(i) = ((pattern >> i) & 1u) ? 1.0 : -1.0;
    closed_loop(t, x, s, dx);
  }
  bool has_inputs() const override { return true; }
  bool affine_in_inputs() const override { return true; }
  void blended_field(double t, const fl::Vec& x, const fl::Vec& lambda, fl::Vec& dx,
                     fl::Mat* dfdl) const override {
    const fl::Vec s = (2.0 * lambda.array() - 1.0).matrix();
    closed_loop(t, x, s, dx);
    if (dfdl == nullptr) return;
    dfdl->resize(dimension(), n_);
    for (int i = 0; i < n_; ++i) {
      fl::Vec sp = s, sm = s, fp, fm;
      sp(i) = 1.0;
      sm(i) = -1.0;
      closed_loop(t, x, sp, fp);
      closed_loop(t, x, sm, fm);
      dfdl->col(i) = fp - fm;
    }
  }
  std::vector<std::string> state_names() const override { return names_; }

  /// u with Sign(sigma) replaced by s at the closed-loop state X.
  Eigen::VectorXd control(double t, const fl::Vec& X, const fl::Vec& s) const {
    Eigen::VectorXd u, dz;
    law(t, X, s, u, dz);
    return u;
  }
  long long plant_calls() const { return calls_; }

 private:
  void law(double t, const fl::Vec& X, const fl::Vec& s, Eigen::VectorXd& u,
           Eigen::VectorXd& dz) const {
    p_.controller->evaluate_switched(Measurement{t, X.head(2 * n_)}, X.tail(nz_), s, u, dz);
  }
  void closed_loop(double t, const fl::Vec& X, const fl::Vec& s, fl::Vec& dX) const {
    ++calls_;
    Eigen::VectorXd u, dz, dx;
    law(t, X, s, u, dz);
    plant_derivative(p_, X.head(2 * n_), u, t, dx);
    dX.resize(dimension());
    dX << dx, dz;
  }
  const SimProblem& p_;
  int n_, nz_;
  std::vector<std::string> names_;
  mutable long long calls_ = 0;
};

void check_ideal(const SimProblem& p) {
  const Controller& c = *p.controller;
  if (!c.has_switching_form())
    throw std::invalid_argument(
        "simulate: ideal mode needs a law whose only discontinuity is "
        "Sign(sigma) (smc without boundary layer, smc_equivalent_adaptive); '" +
        c.name() + "' has none: " + c.no_switching_form_reason() +
        "; use the sampled or continuous mode");
  if (p.plant->dof() > 16) throw std::invalid_argument("simulate: ideal mode: at most 16 surfaces");
  if (p.noise.amplitude != 0.0)
    throw std::invalid_argument(
        "simulate: ideal mode is noise-free (the measured state is the state); noise must be 0");
}

/// The switching inputs at a sample: +-1 off the surfaces, 2 lambda - 1 (the Filippov weights
/// (2.31)) on the sliding ones, so u is the applied control.
fl::Vec applied_switching(const ClosedLoop& sys, double t, const fl::Vec& x, unsigned S, int n) {
  fl::Vec h;
  sys.surfaces(t, x, h);
  unsigned pattern = 0;
  for (int j = 0; j < n; ++j)
    if (h(j) > 0) pattern |= 1u << j;
  fl::Vec sw(n);
  for (int j = 0; j < n; ++j) sw(j) = ((pattern >> j) & 1u) ? 1.0 : -1.0;
  if (S == 0) return sw;
  fl::SlidingOptions so;
  so.find_all = false;
  const fl::SlidingSolution sol =
      fl::compute_sliding(sys, fl::Construction::Filippov, t, x, pattern, S, so);
  int a = 0;
  for (int j = 0; j < n; ++j)
    if ((S >> j) & 1u) sw(j) = sol.lambda.size() > a ? 2.0 * sol.lambda(a++) - 1.0 : 0.0;
  return sw;
}

/// One recording row per sample: t, the state, the law's signals, u, the sliding pattern.
void record_samples(const SimProblem& p, const ClosedLoop& sys, const fl::EventDrivenResult& r,
                    int nz, SimResult& result) {
  const int n = p.plant->dof();
  const Controller& ctrl = *p.controller;
  const auto columns = static_cast<Eigen::Index>(result.recording.columns().size());
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const fl::Vec& x = r.x[i];
    const unsigned S = r.sliding[i];
    const Eigen::VectorXd u = sys.control(t, x, applied_switching(sys, t, x, S, n));
    const Eigen::VectorXd sig = ctrl.signals(Measurement{t, x.head(2 * n)}, x.tail(nz));
    Eigen::VectorXd row(columns);
    row << t, x, sig, u, static_cast<double>(S);
    result.recording.append(row);
    result.max_abs_u = std::max(result.max_abs_u, u.cwiseAbs().maxCoeff());
  }
}

/// The event-driven run's report, counters, final state and verdict.
void report_run(const fl::EventDrivenResult& r, const ClosedLoop& sys, int n, const SimSettings& s,
                SimResult& result) {
  auto& rep = result.ideal;
  rep.status = fl::to_string(r.status);
  rep.counters = r.counters;
  rep.events = r.events;
  rep.max_surface_drift = r.max_drift;
  if (std::isfinite(r.zeno_time)) rep.zeno_time = r.zeno_time;
  const unsigned all = (1u << n) - 1u;
  for (const auto& e : r.events)
    if (e.sliding == all && (e.kind == fl::EventKind::SlidingEntry)) {
      rep.reaching_time = e.t;
      break;
    }
  result.counters.steps = r.counters.steps;
  result.counters.rhs_calls = sys.plant_calls();
  result.t_final = r.t_final;
  result.x_final = r.x_final.head(2 * n);
  if (r.status != fl::RunStatus::Completed) {
    result.diverged = true;
    result.message = "event-driven run stopped at t = " + std::to_string(r.t_final) + ": " +
                     rep.status + (r.events.empty() ? "" : " (" + r.events.back().detail + ")");
  } else if (!r.x_final.allFinite() || r.x_final.cwiseAbs().maxCoeff() > s.divergence_bound) {
    result.diverged = true;
    result.message = "diverged: the final state exceeds the divergence bound";
  }
}

}  // namespace

SimResult simulate_ideal(const SimProblem& p, const SimSettings& s) {
  check_ideal(p);
  const auto start = std::chrono::steady_clock::now();
  const int n = p.plant->dof();
  const Controller& ctrl = *p.controller;
  std::vector<std::string> names = state_names(*p.plant);
  for (const auto& z : ctrl.state_names()) names.push_back(z);
  std::vector<std::string> columns = record_columns(p);
  columns.push_back("sliding");
  const Eigen::VectorXd z0 = ctrl.initial_state();
  fl::Vec X0(2 * n + z0.size());
  X0 << p.x0, z0;

  SimResult result;
  result.recording = Recording(columns);
  const ClosedLoop sys(p, names);
  fl::EventDrivenOptions opt;
  opt.t0 = 0.0;
  opt.t_end = s.t_end;
  opt.abs_tol = s.abs_tol;
  opt.rel_tol = s.rel_tol;
  opt.dt0 = s.h;
  opt.sample_dt = s.h * s.record_every;
  opt.max_events = s.max_events;
  fl::EventDrivenResult r;
  try {
    r = fl::integrate_event_driven(sys, fl::Construction::Filippov, X0, opt);
  } catch (const NumericalFailure& e) {
    result.diverged = true;
    result.message = std::string("integration failed: ") + e.what();
    result.x_final = p.x0;
    result.ideal.status = "failed";
    return result;
  }

  record_samples(p, sys, r, static_cast<int>(z0.size()), result);
  report_run(r, sys, n, s, result);
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace asmc::detail
