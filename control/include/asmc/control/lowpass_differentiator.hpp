// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The baseline of 5.1.2: conventional SMC (2.4) on a low-pass pre-filtered output with a
/// dirty derivative. Only y = x1 is read. Internal state z = (y_p, y_d):
///   y_p' = (y - y_p) / tau_p            (pre-filter)
///   y_d' = x2_hat,  x2_hat = (y_p - y_d) / tau_d      (dirty derivative of y_p)
///   u = the conventional law (Fixed or Bound gain, f + C x2_hat cancelled) at (y_p, x2_hat),
/// with f and g read at the estimate (y_p, x2_hat): the same ConventionalSmcLawTpl, evaluated
/// at another point, not a second implementation.
#include <string>
#include <vector>

#include "asmc/control/conventional_smc.hpp"

namespace asmc {

template <class Scalar>
struct LowpassDifferentiatorSmcLawTpl {
  ConventionalSmcLawTpl<Scalar> smc;                // gain and surface
  Scalar tau_prefilter = Scalar(1) / Scalar(100);   // low-pass pre-filter of y
  Scalar tau_derivative = Scalar(1) / Scalar(100);  // dirty-derivative time constant
  VecN<Scalar> y0;                                  // initial filter states (default 0)

  template <class S>
  LowpassDifferentiatorSmcLawTpl<S> cast() const {
    return {smc.template cast<S>(), S(tau_prefilter), S(tau_derivative), y0.template cast<S>()};
  }
  std::string name() const { return "smc_lowpass_differentiator"; }
  int dof() const { return static_cast<int>(smc.c.size()); }
  bool needs_drift() const { return true; }
  bool needs_input_matrix() const { return true; }
  /// x2_hat = (y_p - y_d) / tau_d.
  VecN<Scalar> x2_hat(const VecZ<Scalar>& z) const {
    const VecN<Scalar> yp = z.head(dof()), yd = z.tail(dof());
    return (yp - yd) / tau_derivative;
  }
  /// f and g are read at the estimate (y_p, x2_hat).
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const {
    return {p.z.head(dof()), x2_hat(p.z)};
  }
  void prepare(int n) {
    law_check::size(name(), "c", smc.c, n);
    law_check::size(name(), "x1_target", smc.x1_target, n);
    law_check::positive(name(), "tau_prefilter", tau_prefilter);
    law_check::positive(name(), "tau_derivative", tau_derivative);
    if (y0.size() == 0) y0 = VecN<Scalar>::Zero(n);
    law_check::size(name(), "y0", y0, n);
    if (smc.gain_mode == SmcGainMode::StateNorm)
      law_check::fail(name(), "gain mode must be fixed or bound");
    smc.cancel_known = true;  // f + C x2_hat is always cancelled
    smc.boundary_layer = Scalar(0);
  }
  VecZ<double> initial_state() const {
    VecZ<double> z(2 * dof());
    z << y0, y0;
    return z;
  }
  std::vector<std::string> state_names() const {
    return concat(numbered_names("y_p", dof()), numbered_names("y_d", dof()));
  }

  /// The point of the conventional law: (y_p, x2_hat) with f, g there.
  LawPoint<Scalar> estimate(const LawPoint<Scalar>& p) const {
    return {p.z.head(dof()), x2_hat(p.z), {}, p.t, p.f, p.g};
  }
  VecN<Scalar> sigma(const LawPoint<Scalar>& p) const { return smc.sigma(estimate(p)); }
  VecN<Scalar> switching(const LawPoint<Scalar>& p) const { return compute_sign(sigma(p)); }
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>& s) const {
    return smc.control(estimate(p), s);
  }
  VecZ<Scalar> rate(const LawPoint<Scalar>& p, const VecN<Scalar>&, const VecN<Scalar>&) const {
    const int n = dof();
    const VecN<Scalar> yp = p.z.head(n);
    VecZ<Scalar> dz(2 * n);
    dz << (p.x1 - yp) / tau_prefilter, x2_hat(p.z);
    return dz;
  }
  bool has_switching_form() const { return false; }
  std::vector<std::string> signal_names() const {
    return concat(numbered_names("sigma_hat", dof()), numbered_names("x2_hat", dof()));
  }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const {
    VecZ<Scalar> out(2 * dof());
    out << sigma(p), x2_hat(p.z);
    return out;
  }
};
using LowpassDifferentiatorSmcLaw = LowpassDifferentiatorSmcLawTpl<double>;

}  // namespace asmc
