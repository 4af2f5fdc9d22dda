// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Double-valued controllers (asmc::Controller) wrapping the pure laws of this module. Each
/// holds a reference to the plant (the known f and g): the plant must outlive it. Every
/// adaptive, filter and observer quantity is the internal state z.
///
/// | class                        | law                          | z                    |
/// |------------------------------|------------------------------|----------------------|
/// | ConventionalSmcController    | (2.4)/(2.6), boundary layer  | -                    |
/// | EquivalentAdaptiveSmcController | (2.8), (2.17)-(2.18)      | k (1 or n), v (n)    |
/// | RegularizedSmcController     | (2.23), gain (2.26)          | -                    |
/// | ObserverSmcController        | (3.10)-(3.13)                | x1_hat, x2_hat       |
/// | PidController                | PID                          | integral of e        |
/// | AdaptivePidController        | single-neuron PID            | integral, weights    |
/// | LowpassDifferentiatorSmcController | (2.4) on filtered y, dirty derivative (5.1.2) | y_p, y_d
/// |
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "asmc/control/controller.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/model/plant.hpp"

namespace asmc {

/// How sample() treats the switching term (switching.hpp).
enum class Discretization { Explicit, Implicit };

/// How the switching gain of conventional SMC is chosen.
enum class SmcGainMode {
  Fixed,     // k given; f + C x2 cancelled
  Bound,     // k = L + rho; f + C x2 cancelled (reaching time (2.5))
  StateNorm  // k = ||f + C x2|| + L + rho; nothing cancelled: the pure form (2.4)/(2.6)
};

struct SmcConfig {
  Eigen::VectorXd c, x1_target;
  SmcGainMode gain_mode = SmcGainMode::Bound;
  double k = 1.0;               // Fixed
  double rho = 1.0;             // Bound, StateNorm
  double bound_L = 0.0;         // ||xi|| <= L
  double boundary_layer = 0.0;  // phi > 0: Sat(sigma/phi) instead of Sign (the baseline)
  Discretization discretization = Discretization::Explicit;
  bool cancel_known = true;  // Fixed, Bound: include -g^{-1}(f + C x2); false: the pure form (2.4)
};

class ConventionalSmcController final : public Controller {
 public:
  ConventionalSmcController(const Plant& plant, SmcConfig config);
  std::string name() const override;
  int dof() const override { return plant_.dof(); }
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  void sample(const Measurement& m, double h, Eigen::VectorXd& z,
              Eigen::VectorXd& u) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;
  /// The switching gain at this measurement.
  double gain(const Measurement& m) const;
  bool cancels_known() const {
    return cfg_.gain_mode != SmcGainMode::StateNorm && cfg_.cancel_known;
  }
  /// Ideal form: Sign without boundary layer.
  bool has_switching_form() const override { return cfg_.boundary_layer <= 0.0; }
  std::string no_switching_form_reason() const override;
  void switching_surfaces(const Eigen::VectorXd& x, Eigen::VectorXd& sigma,
                          Eigen::MatrixXd& gradient) const override;
  void evaluate_switched(const Measurement& m, const Eigen::VectorXd& z, const Eigen::VectorXd& s,
                         Eigen::VectorXd& u, Eigen::VectorXd& dz) const override;

 private:
  Eigen::VectorXd control(const Measurement& m, const VecN<double>& s) const;
  VecN<double> switching(const Measurement& m) const;
  const Plant& plant_;
  SmcConfig cfg_;
};

struct EquivalentAdaptiveConfig {
  Eigen::VectorXd c, x1_target;
  double gamma0 = 3.0;
  Eigen::VectorXd k_min, k_max, k0;  // size 1 (norm mode) or n (per component)
  double varrho = 0.95;
  double tau = 0.04;  // filter time constant of v
  double lambda = 0.0, varsigma = 1.0;
  bool per_component = true;
  bool cancel_known = true;
  Discretization discretization = Discretization::Explicit;
};

class EquivalentAdaptiveSmcController final : public Controller {
 public:
  EquivalentAdaptiveSmcController(const Plant& plant, EquivalentAdaptiveConfig config);
  std::string name() const override { return "smc_equivalent_adaptive"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  void sample(const Measurement& m, double h, Eigen::VectorXd& z,
              Eigen::VectorXd& u) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;
  /// The applied gains clamp(k_i, mu_i, k_plus_i), one per component of u.
  Eigen::VectorXd applied_gains(const Eigen::VectorXd& z) const;
  /// Ideal form: u affine in Sign(sigma), the filter v' = (s - v)/tau affine in s, k' free
  /// of s; on sliding surfaces v is driven by the equivalent value 2 lambda - 1.
  bool has_switching_form() const override { return true; }
  void switching_surfaces(const Eigen::VectorXd& x, Eigen::VectorXd& sigma,
                          Eigen::MatrixXd& gradient) const override;
  void evaluate_switched(const Measurement& m, const Eigen::VectorXd& z, const Eigen::VectorXd& s,
                         Eigen::VectorXd& u, Eigen::VectorXd& dz) const override;

 private:
  int gains() const { return cfg_.per_component ? plant_.dof() : 1; }
  Eigen::VectorXd theta(const Eigen::VectorXd& z) const;
  Eigen::VectorXd control(const Measurement& m, const Eigen::VectorXd& z,
                          const VecN<double>& s) const;
  Eigen::VectorXd rates(const Eigen::VectorXd& z, const VecN<double>& s) const;
  const Plant& plant_;
  EquivalentAdaptiveConfig cfg_;
};

struct RegularizedConfig {
  Eigen::VectorXd c, x1_target;
  double xi_plus = 1.0, rho = 1.0;
  double k_max = 1e6;  // gain used when sqrt(n) m(eps) >= 1 (no guarantee left)
  EpsilonPolicy epsilon = constant_epsilon(0.01);
  Discretization discretization = Discretization::Explicit;
};

class RegularizedSmcController final : public Controller {
 public:
  RegularizedSmcController(const Plant& plant, RegularizedConfig config);
  std::string name() const override { return "regularized_smc"; }
  int dof() const override { return plant_.dof(); }
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  void sample(const Measurement& m, double h, Eigen::VectorXd& z,
              Eigen::VectorXd& u) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;

 private:
  struct Eval {
    VecN<double> sigma, known;
    MatN<double> g;
    double eps, m, k;
  };
  Eval prepare(const Measurement& m) const;
  const Plant& plant_;
  RegularizedConfig cfg_;
};

struct ObserverSmcConfig {
  SuperTwistingParams<double> law;
  Eigen::VectorXd x1_hat0, x2_hat0;  // observer initial state (default 0)
};

class ObserverSmcController final : public Controller {
 public:
  ObserverSmcController(const Plant& plant, ObserverSmcConfig config);
  std::string name() const override { return "adaptive_smc_observer"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;
  /// mu of (3.17) for this controller.
  double mu_zone() const;
  /// No ideal form: the observer (3.11) switches on e1 = y - x1_hat (second-order sliding).
  std::string no_switching_form_reason() const override;

 private:
  struct Eval {
    VecN<double> x1h, x2h, e1, sigma, f, u;
    MatN<double> g;
    double lambda, kappa, k;
  };
  Eval prepare(const Measurement& m, const Eigen::VectorXd& z) const;
  const Plant& plant_;
  ObserverSmcConfig cfg_;
};

struct PidConfig {
  Eigen::VectorXd kp, ki, kd, x1_target;
  bool invert_g = false;  // u = g^{-1} u_pid (task-space PID)
  /// u = g^{-1} (u_pid - f(x1, 0, t)): the velocity-free drift (gravity) cancelled; needs
  /// invert_g (a model-based feedforward, the usual PID baseline of a manipulator)
  bool gravity_compensation = false;
};

class PidController final : public Controller {
 public:
  PidController(const Plant& plant, PidConfig config);
  std::string name() const override { return "pid"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;

 private:
  const Plant& plant_;
  PidConfig cfg_;
};

struct AdaptivePidConfig {
  Eigen::VectorXd x1_target;
  double K = 10.0;                       // neuron gain
  Eigen::Vector3d eta{0.0, 1e-3, 1e-3};  // learning rates of (integral, e, -x2)
  Eigen::Vector3d w0{0.1, 1.0, 0.5};     // initial weights (integral, e, -x2)
  bool invert_g = false;
  bool gravity_compensation = false;  // as PidConfig
};

class AdaptivePidController final : public Controller {
 public:
  AdaptivePidController(const Plant& plant, AdaptivePidConfig config);
  std::string name() const override { return "adaptive_pid"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;

 private:
  const Plant& plant_;
  AdaptivePidConfig cfg_;
};

struct LowpassDifferentiatorConfig {
  SmcConfig smc;                 // gain and surface (Fixed or Bound; f + C x2_hat cancelled)
  double tau_prefilter = 0.01;   // low-pass pre-filter of y
  double tau_derivative = 0.01;  // dirty-derivative time constant
  Eigen::VectorXd y0;            // initial filter states (default 0)
};

class LowpassDifferentiatorSmcController final : public Controller {
 public:
  LowpassDifferentiatorSmcController(const Plant& plant, LowpassDifferentiatorConfig config);
  std::string name() const override { return "smc_lowpass_differentiator"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;

 private:
  const Plant& plant_;
  LowpassDifferentiatorConfig cfg_;
};

}  // namespace asmc
