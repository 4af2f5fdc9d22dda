// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Baselines of chapter 5.2: PID and a single-neuron adaptive PID.
///
/// PID (per axis, e = x1* - x1, e' = -x2 for a constant target):
///   u = Kp e + Ki z - Kd x2,   z' = e.
/// Adaptive PID: the seed cites a "neural" adaptive PID [68] without giving it. We use the
/// classical single-neuron adaptive PID with the supervised Hebb rule (the common "neuron
/// PID" of the 1990s), in continuous time, per axis i with inputs q = (z, e, -x2):
///   u_i = K sum_j w_ij q_ij / sum_j |w_ij|,      w_ij' = eta_j e_i u_i q_ij.
/// The normalization keeps |u_i| <= K max_j |q_ij| whatever the weights do.
#include <string>
#include <utility>
#include <vector>

#include "asmc/common/names.hpp"
#include "asmc/control/law.hpp"
#include "asmc/model/affine_plant.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

template <class Scalar>
VecN<Scalar> compute_pid(const VecN<Scalar>& kp, const VecN<Scalar>& ki, const VecN<Scalar>& kd,
                         const VecN<Scalar>& e, const VecN<Scalar>& integral,
                         const VecN<Scalar>& x2) {
  return kp.cwiseProduct(e) + ki.cwiseProduct(integral) - kd.cwiseProduct(x2);
}

/// One axis of the single-neuron PID: output u and the weight rates dw (size 3).
template <class Scalar>
Scalar compute_neuron_pid(const Scalar& K, const Eigen::Matrix<Scalar, 3, 1>& eta,
                          const Eigen::Matrix<Scalar, 3, 1>& w,
                          const Eigen::Matrix<Scalar, 3, 1>& q, const Scalar& e,
                          Eigen::Matrix<Scalar, 3, 1>& dw) {
  using std::abs;
  Scalar norm1 = abs(w(0)) + abs(w(1)) + abs(w(2));
  if (!certainly(is_positive(norm1))) norm1 = Scalar(1);
  const Scalar u = K * w.dot(q) / norm1;
  dw = (e * u) * eta.cwiseProduct(q);
  return u;
}

}  // namespace asmc

namespace asmc {

/// The PID baselines' output stage, shared by PidLawTpl and AdaptivePidLawTpl: the plant
/// arguments (x1, 0) at which the gravity term f(x1, 0, t) is read, and
/// u = g^{-1} (u_pid - f(x1, 0, t)) with each step optional.
namespace pid_output {
template <class Scalar>
PlantArguments<Scalar> at_rest(const LawPoint<Scalar>& p) {
  return {p.x1, VecN<Scalar>::Zero(p.x1.size())};
}
template <class Scalar>
VecN<Scalar> apply(VecN<Scalar> u, const LawPoint<Scalar>& p, bool gravity_compensation,
                   bool invert_g) {
  if (gravity_compensation) u -= p.f;
  if (invert_g) u = solve_input_matrix(p.g, u);
  return u;
}
}  // namespace pid_output

/// What both PID laws read of the plant (their output stage, pid_output::apply): f at rest
/// for the gravity compensation, g for the task-space inverse. A base of the law (CRTP), so
/// the law stays an aggregate of its gains.
template <class Law, class Scalar>
struct PidOutputStage {
  int dof() const { return static_cast<int>(law().x1_target.size()); }
  bool needs_drift() const { return law().gravity_compensation; }
  bool needs_input_matrix() const { return law().invert_g; }
  /// f is read at (x1, 0): the gravity term of the compensation.
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const {
    return pid_output::at_rest(p);
  }

 private:
  const Law& law() const { return static_cast<const Law&>(*this); }
};

/// The PID baseline as a law: z = integral of e, u = PID (or g^{-1} PID with `invert_g`).
template <class Scalar>
struct PidLawTpl : PidOutputStage<PidLawTpl<Scalar>, Scalar> {
  VecN<Scalar> kp, ki, kd, x1_target;
  bool invert_g = false;  // u = g^{-1} u_pid (task-space PID)
  /// u = g^{-1} (u_pid - f(x1, 0, t)): the velocity-free drift (gravity) cancelled; needs
  /// invert_g (a model-based feedforward, the usual PID baseline of a manipulator)
  bool gravity_compensation = false;

  template <class S>
  PidLawTpl<S> cast() const {
    return {{},
            kp.template cast<S>(),
            ki.template cast<S>(),
            kd.template cast<S>(),
            x1_target.template cast<S>(),
            invert_g,
            gravity_compensation};
  }
  std::string name() const { return "pid"; }
  void prepare(int n) const {
    law_check::size(name(), "kp", kp, n);
    law_check::size(name(), "ki", ki, n);
    law_check::size(name(), "kd", kd, n);
    law_check::size(name(), "x1_target", x1_target, n);
  }
  VecZ<double> initial_state() const { return VecZ<double>::Zero(this->dof()); }
  std::vector<std::string> state_names() const { return numbered_names("int_e", this->dof()); }

  /// e = x1* - x1.
  VecN<Scalar> error(const LawPoint<Scalar>& p) const { return x1_target - p.x1; }
  VecN<Scalar> switching(const LawPoint<Scalar>&) const { return {}; }
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>&) const {
    VecN<Scalar> u = compute_pid(kp, ki, kd, error(p), VecN<Scalar>(p.z), p.x2);
    return pid_output::apply(std::move(u), p, gravity_compensation, invert_g);
  }
  VecZ<Scalar> rate(const LawPoint<Scalar>& p, const VecN<Scalar>&, const VecN<Scalar>&) const {
    return error(p);
  }
  bool has_switching_form() const { return false; }
  std::vector<std::string> signal_names() const { return numbered_names("e", this->dof()); }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const { return error(p); }
};
using PidLaw = PidLawTpl<double>;

/// The single-neuron adaptive PID as a law: z = (integral of e (n), weights (w_i, w_p, w_d)
/// per axis (3n)), inputs q_i = (z_i, e_i, -x2_i).
template <class Scalar>
struct AdaptivePidLawTpl : PidOutputStage<AdaptivePidLawTpl<Scalar>, Scalar> {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  VecN<Scalar> x1_target;
  Scalar K = Scalar(10);                                                           // neuron gain
  Vec3 eta = Vec3(Scalar(0), Scalar(1) / Scalar(1000), Scalar(1) / Scalar(1000));  // rates
  Vec3 w0 = Vec3(Scalar(1) / Scalar(10), Scalar(1), Scalar(1) / Scalar(2));  // initial weights
  bool invert_g = false;
  bool gravity_compensation = false;  // as PidLawTpl

  template <class S>
  AdaptivePidLawTpl<S> cast() const {
    return {
        {},       x1_target.template cast<S>(), S(K), eta.template cast<S>(), w0.template cast<S>(),
        invert_g, gravity_compensation};
  }
  std::string name() const { return "adaptive_pid"; }
  void prepare(int n) const {
    law_check::size(name(), "x1_target", x1_target, n);
    law_check::positive(name(), "K", K);
    if ((eta.array() < 0.0).any()) law_check::fail(name(), "eta must be >= 0");
    if (!(w0.cwiseAbs().sum() > 0.0)) law_check::fail(name(), "w0 must not be all zero");
  }
  VecZ<double> initial_state() const {
    const int n = this->dof();
    VecZ<double> z = VecZ<double>::Zero(4 * n);
    for (int i = 0; i < n; ++i) z.segment(n + 3 * i, 3) = w0;
    return z;
  }
  std::vector<std::string> state_names() const {
    auto names = numbered_names("int_e", this->dof());
    for (int i = 1; i <= this->dof(); ++i)
      names = concat(
          names, {"wi" + std::to_string(i), "wp" + std::to_string(i), "wd" + std::to_string(i)});
    return names;
  }

  VecN<Scalar> error(const LawPoint<Scalar>& p) const { return x1_target - p.x1; }
  /// Axis i: the neuron's output u_i and its weight rates dw.
  Scalar axis(const LawPoint<Scalar>& p, const VecN<Scalar>& e, int i, Vec3& dw) const {
    const Vec3 q(p.z(i), e(i), -p.x2(i)), w = p.z.segment(this->dof() + 3 * i, 3);
    return compute_neuron_pid<Scalar>(K, eta, w, q, e(i), dw);
  }
  VecN<Scalar> switching(const LawPoint<Scalar>&) const { return {}; }
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>&) const {
    const VecN<Scalar> e = error(p);
    VecN<Scalar> u(this->dof());
    Vec3 dw;
    for (int i = 0; i < this->dof(); ++i) u(i) = axis(p, e, i, dw);
    return pid_output::apply(std::move(u), p, gravity_compensation, invert_g);
  }
  VecZ<Scalar> rate(const LawPoint<Scalar>& p, const VecN<Scalar>&, const VecN<Scalar>&) const {
    const int n = this->dof();
    const VecN<Scalar> e = error(p);
    VecZ<Scalar> dz(4 * n);
    dz.head(n) = e;
    Vec3 dw;
    for (int i = 0; i < n; ++i) {
      axis(p, e, i, dw);
      dz.segment(n + 3 * i, 3) = dw;
    }
    return dz;
  }
  bool has_switching_form() const { return false; }
  std::vector<std::string> signal_names() const { return numbered_names("e", this->dof()); }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const { return error(p); }
};
using AdaptivePidLaw = AdaptivePidLawTpl<double>;

}  // namespace asmc
