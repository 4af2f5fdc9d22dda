// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/controller_factory.hpp"

#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/control/controllers.hpp"

namespace asmc::app {
namespace {

/// A per-component vector: a number (broadcast to n) or an array of n numbers.
Eigen::VectorXd per_axis(const TomlSection& t, const std::string& key, int n, double fallback) {
  if (!t.has(key)) return Eigen::VectorXd::Constant(n, fallback);
  try {
    return Eigen::VectorXd::Constant(n, t.number(key));
  } catch (const asmc::InputError&) {
    return t.vector(key, n);
  }
}
Eigen::VectorXd per_axis_positive(const TomlSection& t, const std::string& key, int n,
                                  double fallback) {
  const Eigen::VectorXd v = per_axis(t, key, n, fallback);
  if (!(v.array() > 0.0).all()) t.fail(key, "every entry must be > 0");
  return v;
}
Eigen::VectorXd target(const TomlSection& t, int n) {
  return t.has("x1_target") ? t.vector("x1_target", n) : Eigen::VectorXd::Zero(n);
}
Discretization discretization(const TomlSection& t) {
  return t.choice("discretization", {"explicit", "implicit"}, "explicit") == "implicit"
             ? Discretization::Implicit
             : Discretization::Explicit;
}
/// Constructor errors (sizes, ranges across keys) re-thrown with the table's location.
template <class F>
auto build(const TomlSection& t, F f) {
  try {
    return f();
  } catch (const asmc::InputError& e) {
    throw asmc::InputError(t.where("type"), e.what());
  }
}

SmcConfig smc_config(const TomlSection& t, int n, double L) {
  SmcConfig c;
  c.c = per_axis_positive(t, "c", n, 1.0);
  c.x1_target = target(t, n);
  const std::string mode = t.choice("gain", {"fixed", "bound", "state_norm"}, "bound");
  c.gain_mode = mode == "fixed"   ? SmcGainMode::Fixed
                : mode == "bound" ? SmcGainMode::Bound
                                  : SmcGainMode::StateNorm;
  c.k = t.positive("k", 1.0);
  c.rho = t.positive("rho", 1.0);
  c.bound_L = t.nonnegative("L", L);
  return c;
}

}  // namespace

SmcConfig read_smc_law(const TomlSection& t, int n, double disturbance_bound) {
  SmcConfig c = smc_config(t, n, disturbance_bound);
  c.discretization = discretization(t);
  c.cancel_known = t.boolean("cancel_known", true);
  return c;
}

const std::vector<std::string>& controller_types() {
  static const std::vector<std::string> types{"none",
                                              "smc",
                                              "smc_boundary_layer",
                                              "smc_equivalent_adaptive",
                                              "regularized_smc",
                                              "adaptive_smc_observer",
                                              "pid",
                                              "adaptive_pid",
                                              "smc_lowpass_differentiator"};
  return types;
}

SuperTwistingParams<double> read_observer_law(const TomlSection& t, int n, double xi_plus) {
  SuperTwistingParams<double> p;
  p.c = per_axis_positive(t, "c", n, 1.0);
  p.x1_target = target(t, n);
  p.p0 = t.positive("p0", 0.2);
  p.p1 = t.positive("p1", 0.4);
  p.p2 = t.positive("p2", 0.4);
  p.alpha = t.positive("alpha", 200.0);
  p.gamma = t.positive("gamma", 90.0);
  if (!(p.gamma > 1.0)) t.fail("gamma", "must be > 1");
  p.rho = t.positive("rho", std::sqrt(p.p0 / 2.0));
  if (p.rho < std::sqrt(p.p0 / 2.0)) t.fail("rho", "must be >= sqrt(p0 / 2) (proof of 3.2.2)");
  p.eps = t.positive("eps", 1.0);
  p.e2_plus = t.positive("e2_plus", 40.0);
  p.L_f = t.nonnegative("L_f", 20.0);
  p.xi_plus = t.nonnegative("xi_plus", xi_plus);
  p.seed_gain = t.choice("gain_form", {"derived", "seed"}, "derived") == "seed";
  return p;
}

namespace {

EquivalentAdaptiveConfig read_equivalent_adaptive(const TomlSection& t, int n) {
  EquivalentAdaptiveConfig c;
  c.c = per_axis_positive(t, "c", n, 1.0);
  c.x1_target = target(t, n);
  c.per_component = t.boolean("per_component", true);
  const int m = c.per_component ? n : 1;
  c.gamma0 = t.positive("gamma0", 3.0);
  c.k_min = per_axis_positive(t, "k_min", m, 0.04);
  c.k_max = per_axis_positive(t, "k_max", m, 10.0);
  c.k0 = per_axis_positive(t, "k0", m, 2.8);
  c.varrho = t.positive("varrho", 0.95);
  if (!(c.varrho < 1.0)) t.fail("varrho", "must lie in (0, 1)");
  c.tau = t.positive("tau", 0.04);
  c.lambda = t.nonnegative("lambda", 0.0);
  c.varsigma = t.positive("varsigma", 1.0);
  c.cancel_known = t.boolean("cancel_known", true);
  c.discretization = discretization(t);
  for (int i = 0; i < m; ++i) {
    if (c.k_min(i) > c.k_max(i)) t.fail("k_min", "must be <= k_max");
    if (c.k0(i) < c.k_min(i) || c.k0(i) > c.k_max(i)) t.fail("k0", "must lie in [k_min, k_max]");
  }
  return c;
}

RegularizedConfig read_regularized(const TomlSection& t, int n, double L,
                                   asmc::EpsilonPolicy epsilon) {
  RegularizedConfig c;
  c.c = per_axis_positive(t, "c", n, 1.0);
  c.x1_target = target(t, n);
  c.xi_plus = t.nonnegative("xi_plus", L);
  c.rho = t.positive("rho", 1.0);
  c.k_max = t.positive("k_max", 1e6);
  c.epsilon = epsilon ? epsilon : constant_epsilon(t.nonnegative("eps", 0.01));
  if (epsilon && t.has("eps"))
    t.fail("eps", "given, but the scenario's epsilon policy overrides it");
  c.discretization = discretization(t);
  return c;
}

/// The PID baselines' shared output keys (pid.hpp, PidOutputStage).
template <class Config>
void read_pid_output(const TomlSection& t, Config& c) {
  c.invert_g = t.boolean("invert_g", false);
  c.gravity_compensation = t.boolean("gravity_compensation", false);
  if (c.gravity_compensation && !c.invert_g)
    t.fail("gravity_compensation", "needs invert_g = true (the compensation is g^-1 f(x1, 0))");
}

PidConfig read_pid(const TomlSection& t, int n) {
  PidConfig c;
  c.kp = per_axis(t, "kp", n, 10.0);
  c.ki = per_axis(t, "ki", n, 1.0);
  c.kd = per_axis(t, "kd", n, 5.0);
  c.x1_target = target(t, n);
  read_pid_output(t, c);
  return c;
}

AdaptivePidConfig read_adaptive_pid(const TomlSection& t, int n) {
  AdaptivePidConfig c;
  c.x1_target = target(t, n);
  c.K = t.positive("K", 10.0);
  c.eta = t.has("eta") ? Eigen::Vector3d(t.vector("eta", 3)) : c.eta;
  c.w0 = t.has("w0") ? Eigen::Vector3d(t.vector("w0", 3)) : c.w0;
  if ((c.eta.array() < 0.0).any()) t.fail("eta", "learning rates must be >= 0");
  if (!(c.w0.cwiseAbs().sum() > 0.0)) t.fail("w0", "must not be all zero");
  read_pid_output(t, c);
  return c;
}

LowpassDifferentiatorConfig read_lowpass(const TomlSection& t, int n, double L) {
  LowpassDifferentiatorConfig c;
  c.smc = smc_config(t, n, L);
  if (c.smc.gain_mode == SmcGainMode::StateNorm) t.fail("gain", "must be fixed or bound here");
  c.tau_prefilter = t.positive("tau_prefilter", 0.01);
  c.tau_derivative = t.positive("tau_derivative", 0.01);
  c.y0 = t.has("y0") ? t.vector("y0", n) : Eigen::VectorXd::Zero(n);
  return c;
}

}  // namespace

std::unique_ptr<asmc::Controller> make_controller(const TomlSection& t, const asmc::Plant& plant,
                                                  double disturbance_bound,
                                                  asmc::EpsilonPolicy epsilon) {
  const int n = plant.dof();
  const std::string type = t.choice("type", controller_types(), "none");
  const double L = disturbance_bound;
  if (type == "none") return std::make_unique<ZeroController>(n);
  auto make = [&]<class C>(auto config) {
    return build(t, [&]() -> std::unique_ptr<asmc::Controller> {
      return std::make_unique<C>(plant, config);
    });
  };
  if (type == "smc") return make.operator()<ConventionalSmcController>(read_smc_law(t, n, L));
  if (type == "smc_boundary_layer") {
    SmcConfig c = smc_config(t, n, L);
    c.boundary_layer = t.positive("phi", 0.05);
    c.cancel_known = t.boolean("cancel_known", true);
    return make.operator()<ConventionalSmcController>(c);
  }
  if (type == "smc_equivalent_adaptive")
    return make.operator()<EquivalentAdaptiveSmcController>(read_equivalent_adaptive(t, n));
  if (type == "regularized_smc")
    return make.operator()<RegularizedSmcController>(read_regularized(t, n, L, epsilon));
  if (type == "adaptive_smc_observer") {
    ObserverSmcConfig c;
    c.params = read_observer_law(t, n, L);
    c.x1_hat0 = t.has("x1_hat0") ? t.vector("x1_hat0", n) : Eigen::VectorXd::Zero(n);
    c.x2_hat0 = t.has("x2_hat0") ? t.vector("x2_hat0", n) : Eigen::VectorXd::Zero(n);
    return make.operator()<ObserverSmcController>(c);
  }
  if (type == "pid") return make.operator()<PidController>(read_pid(t, n));
  if (type == "adaptive_pid")
    return make.operator()<AdaptivePidController>(read_adaptive_pid(t, n));
  return make.operator()<LowpassDifferentiatorSmcController>(read_lowpass(t, n, L));
}

}  // namespace asmc::app
