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

/// x' = (x2, f + g u(s) + xi) with s_i = Sign(sigma_i(x)): surface i is sigma_i, switching
/// input i is s_i with s^- = -1 (sigma_i < 0) and s^+ = +1. The weight lambda_i of (2.31)/(2.36)
/// is s_i = 2 lambda_i - 1. The plant is affine in u and the law affine in s, so the field is
/// jointly affine in lambda: Filippov's multilinear selection and Utkin's equivalent control
/// coincide, and d f / d lambda_i is the exact difference of the two corner fields.
class ClosedLoop final : public fl::DiscontinuousSystem {
 public:
  ClosedLoop(const SimProblem& p, std::vector<std::string> names)
      : p_(p), n_(p.plant->dof()), names_(std::move(names)) {}

  int dimension() const override { return 2 * n_; }
  int surface_count() const override { return n_; }
  void surfaces(double, const fl::Vec& x, fl::Vec& h) const override {
    fl::Mat G;
    p_.controller->switching_surfaces(x, h, G);
  }
  void surface_gradients(double, const fl::Vec& x, fl::Mat& G) const override {
    fl::Vec h;
    p_.controller->switching_surfaces(x, h, G);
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
    dfdl->resize(2 * n_, n_);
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

  /// u with Sign(sigma) replaced by s.
  Eigen::VectorXd control(double t, const fl::Vec& x, const fl::Vec& s) const {
    return p_.controller->switched_control(Measurement{t, x}, s);
  }
  long long plant_calls() const { return calls_; }

 private:
  void closed_loop(double t, const fl::Vec& x, const fl::Vec& s, fl::Vec& dx) const {
    ++calls_;
    plant_derivative(p_, x, control(t, x, s), t, dx);
  }
  const SimProblem& p_;
  int n_;
  std::vector<std::string> names_;
  mutable long long calls_ = 0;
};

void check_ideal(const SimProblem& p) {
  const Controller& c = *p.controller;
  if (!c.has_switching_form())
    throw std::invalid_argument(
        "simulate: ideal mode needs a law whose only discontinuity is Sign(sigma) (smc without "
        "boundary layer); '" +
        c.name() + "' has none: use the sampled or continuous mode");
  if (p.plant->dof() > 16) throw std::invalid_argument("simulate: ideal mode: at most 16 surfaces");
  if (p.noise.amplitude != 0.0)
    throw std::invalid_argument(
        "simulate: ideal mode is noise-free (the measured state is the state); noise must be 0");
}

}  // namespace

SimResult simulate_ideal(const SimProblem& p, const SimSettings& s) {
  check_ideal(p);
  const auto start = std::chrono::steady_clock::now();
  const int n = p.plant->dof();
  const Controller& ctrl = *p.controller;
  const std::vector<std::string> names = state_names(*p.plant);
  std::vector<std::string> columns = record_columns(p);  // no controller states here
  columns.push_back("sliding");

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
    r = fl::integrate_event_driven(sys, fl::Construction::Filippov, p.x0, opt);
  } catch (const NumericalFailure& e) {
    result.diverged = true;
    result.message = std::string("integration failed: ") + e.what();
    result.x_final = p.x0;
    result.ideal.status = "failed";
    return result;
  }

  // one row per sample; u is the applied control: +-k off the surfaces, the equivalent
  // control (weights (2.31)) on the sliding ones
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const fl::Vec& x = r.x[i];
    const unsigned S = r.sliding[i];
    fl::Vec h;
    sys.surfaces(t, x, h);
    unsigned pattern = 0;
    for (int j = 0; j < n; ++j)
      if (h(j) > 0) pattern |= 1u << j;
    fl::Vec sw(n);
    for (int j = 0; j < n; ++j) sw(j) = ((pattern >> j) & 1u) ? 1.0 : -1.0;
    if (S != 0) {
      fl::SlidingOptions so;
      so.find_all = false;
      const fl::SlidingSolution sol =
          fl::compute_sliding(sys, fl::Construction::Filippov, t, x, pattern, S, so);
      int a = 0;
      for (int j = 0; j < n; ++j)
        if ((S >> j) & 1u) sw(j) = sol.lambda.size() > a ? 2.0 * sol.lambda(a++) - 1.0 : 0.0;
    }
    const Eigen::VectorXd u = sys.control(t, x, sw);
    const Eigen::VectorXd sig = ctrl.signals(Measurement{t, x}, Eigen::VectorXd());
    Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
    row << t, x, sig, u, static_cast<double>(S);
    result.recording.append(row);
    result.max_abs_u = std::max(result.max_abs_u, u.cwiseAbs().maxCoeff());
  }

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
  result.x_final = r.x_final;
  if (r.status != fl::RunStatus::Completed) {
    result.diverged = true;
    result.message = "event-driven run stopped at t = " + std::to_string(r.t_final) + ": " +
                     rep.status + (r.events.empty() ? "" : " (" + r.events.back().detail + ")");
  } else if (!r.x_final.allFinite() || r.x_final.cwiseAbs().maxCoeff() > s.divergence_bound) {
    result.diverged = true;
    result.message = "diverged: the final state exceeds the divergence bound";
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace asmc::detail
