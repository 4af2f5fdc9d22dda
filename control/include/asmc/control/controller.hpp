// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `Controller`: the double-valued interface the simulator drives. Concrete controllers
/// wrap the pure, scalar-templated laws of this module. Every adaptive gain, filter and
/// observer quantity is the internal state z (SPEC 2, "State, not side effects"):
///
/// - continuous mode: `evaluate` gives u and dz/dt; z is integrated with the plant.
/// - sampled mode: `sample` is called at t_k = k h with the measurement; it returns u_k
///   (held over [t_k, t_k + h)) and advances z to z_{k+1}. The default is explicit Euler of
///   `evaluate`; a controller may override it (e.g. an implicit discretization).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "asmc/model/affine_plant.hpp"

namespace asmc {

/// What the controller sees at time t. `x` is the measured full state (x1, x2) with any
/// measurement noise added; observer-based controllers read only its first half (y = x1).
struct Measurement {
  double t = 0;
  Eigen::VectorXd x;
};

/// What the closed loop's right-hand side has already evaluated: the plant's f and g at the
/// true plant state (x1, x2) at time t (Plant::affine_terms).
struct PlantTerms {
  const VecN<double>& x1;
  const VecN<double>& x2;
  double t;
  const VecN<double>& f;
  const MatN<double>& g;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// Size of u (= plant dof).
  virtual int dof() const = 0;
  /// z(0); empty for a static law.
  virtual Eigen::VectorXd initial_state() const { return {}; }
  virtual std::vector<std::string> state_names() const { return {}; }

  /// Continuous-time law: u(t) and dz/dt.
  virtual void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                        Eigen::VectorXd& dz) const = 0;

  /// `evaluate` inside the closed loop, which has f and g at the true state already: a law
  /// that reads f or g at that very point takes them from `known` instead of evaluating the
  /// plant again (issue 17: drift and input matrix once per right-hand-side call). The same
  /// u and dz as evaluate() (the default calls it).
  virtual void evaluate_known(const Measurement& m, const Eigen::VectorXd& z,
                              const PlantTerms& known, Eigen::VectorXd& u,
                              Eigen::VectorXd& dz) const {
    (void)known;
    evaluate(m, z, u, dz);
  }

  /// Digital law at a sampling instant: u_k and z <- z_{k+1} (period h).
  virtual void sample(const Measurement& m, double h, Eigen::VectorXd& z,
                      Eigen::VectorXd& u) const {
    Eigen::VectorXd dz;
    evaluate(m, z, u, dz);
    if (z.size() > 0) z += h * dz;
  }

  /// Ideal (Filippov) form, used by sim's `ideal` mode: a law whose only discontinuity is
  /// Sign(sigma_i(x)) on n surfaces of the plant state and which is affine in it:
  /// u = u_0(x, z, t) + B(x, z, t) s and dz/dt = r_0(x, z, t) + R(x, z, t) s with
  /// s_i = Sign(sigma_i). Internal states z (adaptive gains, filters) are states of the
  /// discontinuous closed loop; on a sliding surface they see s_i = 2 lambda_i - 1, the
  /// equivalent value of (2.31)/(2.36) (docs/simulate.md, "Ideal mode").
  virtual bool has_switching_form() const { return false; }
  /// Why the law has no switching form (the ideal mode's refusal names it).
  virtual std::string no_switching_form_reason() const;
  /// sigma(x) (n) and its exact gradient d sigma / dx (n x 2n) at the plant state x.
  virtual void switching_surfaces(const Eigen::VectorXd& x, Eigen::VectorXd& sigma,
                                  Eigen::MatrixXd& gradient) const;
  /// The law with Sign(sigma) replaced by s (s_i in [-1, 1]: -1 on sigma_i < 0, +1 on
  /// sigma_i > 0): u and dz/dt.
  virtual void evaluate_switched(const Measurement& m, const Eigen::VectorXd& z,
                                 const Eigen::VectorXd& s, Eigen::VectorXd& u,
                                 Eigen::VectorXd& dz) const;

  /// Recorded signals (sigma_i, gains, estimates...), evaluated with the same inputs.
  virtual std::vector<std::string> signal_names() const { return {}; }
  virtual Eigen::VectorXd signals(const Measurement&, const Eigen::VectorXd&) const { return {}; }
};

/// u = 0: the open-loop "controller".
class ZeroController final : public Controller {
 public:
  explicit ZeroController(int dof) : dof_(dof) {}
  std::string name() const override { return "open_loop"; }
  int dof() const override { return dof_; }
  void evaluate(const Measurement&, const Eigen::VectorXd&, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override {
    u = Eigen::VectorXd::Zero(dof_);
    dz.resize(0);
  }

 private:
  int dof_;
};

}  // namespace asmc
