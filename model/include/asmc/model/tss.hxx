// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Definitions of tss.hpp. The formulas are derived in docs/tss-derivation.md; the
/// shorthands below are those of that document:
///   sa = sin alpha, ca = cos alpha, sb = sin beta, cb = cos beta,
///   J(alpha) = I_y ca^2 + I_s sa^2,  K(alpha) = I_y sa^2 + I_s ca^2,
///   J'(alpha) = 2 (I_s - I_y) sa ca,
///   g12(q) = omega_z cb (I_s + (I_s - I_y) cos 2alpha)   (gyroscopic coefficient).
#include <cmath>
#include <sstream>
#include <string>

#include "asmc/model/tss.hpp"

namespace asmc {

namespace tss_detail {

/// Rejects a parameter that is not finite or (when `positive`) not certainly positive.
/// Scalars without value_of / is_positive (symbolic ones) pass unchecked.
template <class Scalar>
void check_parameter(const Scalar& x, const char* name, bool positive) {
  if constexpr (requires { value_of(x); }) {
    const double v = value_of(x);
    std::ostringstream got;
    got << ", got " << v;
    if (!std::isfinite(v)) throw InputError(name, "must be finite" + got.str());
    if constexpr (requires { is_positive(x); }) {
      if (positive && !certainly(is_positive(x)))
        throw InputError(name, "must be positive" + got.str());
    }
  }
}

/// sin and cos of alpha and beta: every term of the model is built from these four.
template <class Scalar>
struct Trig {
  Scalar sa, ca, sb, cb;
};
template <class Scalar, class Vec>
Trig<Scalar> trig_of(const Vec& q) {
  using std::cos;
  using std::sin;
  return {sin(q(0)), cos(q(0)), sin(q(1)), cos(q(1))};
}

/// J(alpha), J'(alpha) and the gyroscopic coefficient g12(q) of the header comment.
template <class Scalar>
struct Inertial {
  Scalar J, Jp, g12;
};
/// `c` must be the caller's local copy of the coefficients (see TssTpl::Coefficients).
template <class Scalar, class Coefficients>
Inertial<Scalar> inertial_of(const Coefficients& c, const Trig<Scalar>& t) {
  const Scalar sa2 = t.sa * t.sa, ca2 = t.ca * t.ca;
  return {c.iy * ca2 + c.is * sa2, c.two_d_i * t.sa * t.ca,
          c.wz * t.cb * (c.is + c.d_i * (ca2 - sa2))};
}

/// f = -D^{-1} (C x2 + G) of (4.3) from the trigonometric and inertial terms.
template <class Scalar, class Coefficients, class Vec>
VecN<Scalar> drift_of(const Coefficients& c, const Trig<Scalar>& t, const Inertial<Scalar>& in,
                      const Vec& x2) {
  const Scalar h0 = (in.g12 - in.Jp * x2(1) / Scalar(2)) * x2(1) +
                    t.sa * t.ca * (c.k_alpha + c.wz2_d_i * t.cb * t.cb);
  const Scalar h1 =
      (in.Jp * x2(1) - in.g12) * x2(0) - t.sb * t.cb * (c.k_beta + c.wz2_d_i * t.sa * t.sa);
  VecN<Scalar> f(2);
  f(0) = -h0 / c.is;
  f(1) = -h1 / in.J;
  return f;
}

/// g = D^{-1} = diag(1 / I_s, 1 / J(alpha)) of (4.3).
template <class Scalar, class Coefficients>
MatN<Scalar> input_matrix_of(const Coefficients& c, const Inertial<Scalar>& in) {
  MatN<Scalar> g(2, 2);
  g(0, 0) = Scalar(1) / c.is;
  g(0, 1) = Scalar(0);
  g(1, 0) = Scalar(0);
  g(1, 1) = Scalar(1) / in.J;
  return g;
}

}  // namespace tss_detail

template <class Scalar>
TssTpl<Scalar>::TssTpl(const TssParametersTpl<Scalar>& parameters) : p_(parameters) {
  tss_detail::check_parameter(p_.inertia_s, "inertia_s", true);
  tss_detail::check_parameter(p_.inertia_y, "inertia_y", true);
  tss_detail::check_parameter(p_.inertia_pi, "inertia_pi", false);
  tss_detail::check_parameter(p_.omega_z, "omega_z", false);
  tss_detail::check_parameter(p_.mu, "mu", true);
  tss_detail::check_parameter(p_.orbit_radius, "orbit_radius", true);
  tss_detail::check_parameter(p_.mass, "mass", true);
  tss_detail::check_parameter(p_.tether_length, "tether_length", true);
  const Scalar r3 = p_.orbit_radius * p_.orbit_radius * p_.orbit_radius;
  c_.is = p_.inertia_s;
  c_.iy = p_.inertia_y;
  c_.wz = p_.omega_z;
  c_.k_alpha = p_.mu * p_.mass * p_.tether_length * p_.tether_length / r3;
  c_.k_beta = Scalar(3) * p_.mu * p_.inertia_pi / r3;
  c_.d_i = p_.inertia_s - p_.inertia_y;
  c_.two_d_i = Scalar(2) * c_.d_i;
  c_.wz2 = p_.omega_z * p_.omega_z;
  c_.wz2_d_i = c_.wz2 * c_.d_i;
}

template <class Scalar>
typename TssTpl<Scalar>::Vec3 TssTpl<Scalar>::angular_velocity(const Vec2& q,
                                                               const Vec2& qdot) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0)), sb = sin(q(1)), cb = cos(q(1));
  const Scalar& wz = c.wz;
  Vec3 w;
  w(0) = qdot(0) + wz * sb;
  w(1) = qdot(1) * ca + wz * cb * sa;
  w(2) = wz * cb * ca - qdot(1) * sa;
  return w;
}

template <class Scalar>
Scalar TssTpl<Scalar>::kinetic_energy(const Vec2& q, const Vec2& qdot) const {
  const Coefficients c = c_;
  // Straight from the definition 1/2 <omega, I omega>, I = diag(I_s, I_y, I_s): the
  // expanded form is what docs/tss-derivation.md derives and the tests compare against.
  const Vec3 w = angular_velocity(q, qdot);
  return (c.is * w(0) * w(0) + c.iy * w(1) * w(1) + c.is * w(2) * w(2)) / Scalar(2);
}

template <class Scalar>
Scalar TssTpl<Scalar>::potential_energy(const Vec2& q) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), cb = cos(q(1));
  return (c.k_beta * cb * cb + c.k_alpha * sa * sa) / Scalar(2);
}

template <class Scalar>
Scalar TssTpl<Scalar>::lagrangian(const Vec2& q, const Vec2& qdot) const {
  return kinetic_energy(q, qdot) - potential_energy(q);
}

template <class Scalar>
Scalar TssTpl<Scalar>::jacobi_integral(const Vec2& q, const Vec2& qdot) const {
  const Coefficients c = c_;
  const auto t = tss_detail::trig_of<Scalar>(q);
  const Scalar J = tss_detail::inertial_of(c, t).J;
  const Scalar K = c.iy * t.sa * t.sa + c.is * t.ca * t.ca;
  const Scalar t2 = (c.is * qdot(0) * qdot(0) + J * qdot(1) * qdot(1)) / Scalar(2);
  const Scalar t0 = c.wz2 * (c.is * t.sb * t.sb + K * t.cb * t.cb) / Scalar(2);
  return t2 - t0 + potential_energy(q);
}

template <class Scalar>
typename TssTpl<Scalar>::Mat2 TssTpl<Scalar>::mass_matrix(const Vec2& q) const {
  const Coefficients c = c_;
  Mat2 D;
  D(0, 0) = c.is;
  D(0, 1) = Scalar(0);
  D(1, 0) = Scalar(0);
  D(1, 1) = tss_detail::inertial_of(c, tss_detail::trig_of<Scalar>(q)).J;
  return D;
}

template <class Scalar>
typename TssTpl<Scalar>::Mat2 TssTpl<Scalar>::velocity_matrix(const Vec2& q,
                                                              const Vec2& qdot) const {
  const Coefficients c = c_;
  const auto in = tss_detail::inertial_of(c, tss_detail::trig_of<Scalar>(q));
  Mat2 C;
  C(0, 0) = Scalar(0);
  C(0, 1) = in.g12 - in.Jp * qdot(1) / Scalar(2);
  C(1, 0) = in.Jp * qdot(1) / Scalar(2) - in.g12;
  C(1, 1) = in.Jp * qdot(0) / Scalar(2);
  return C;
}

template <class Scalar>
typename TssTpl<Scalar>::Vec2 TssTpl<Scalar>::velocity_terms(const Vec2& q,
                                                             const Vec2& qdot) const {
  const Coefficients c = c_;
  const auto in = tss_detail::inertial_of(c, tss_detail::trig_of<Scalar>(q));
  Vec2 cqd;
  cqd(0) = (in.g12 - in.Jp * qdot(1) / Scalar(2)) * qdot(1);
  cqd(1) = (in.Jp * qdot(1) - in.g12) * qdot(0);
  return cqd;
}

template <class Scalar>
typename TssTpl<Scalar>::Vec2 TssTpl<Scalar>::gravity_terms(const Vec2& q) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0)), sb = sin(q(1)), cb = cos(q(1));
  Vec2 G;
  G(0) = sa * ca * (c.k_alpha + c.wz2_d_i * cb * cb);
  G(1) = -sb * cb * (c.k_beta + c.wz2_d_i * sa * sa);
  return G;
}

template <class Scalar>
typename TssTpl<Scalar>::Vec2 TssTpl<Scalar>::acceleration(const Vec2& q, const Vec2& qdot,
                                                           const Vec2& tau) const {
  const Mat2 D = mass_matrix(q);
  const Vec2 rhs = tau - velocity_terms(q, qdot) - gravity_terms(q);
  Vec2 a;  // D is diagonal
  a(0) = rhs(0) / D(0, 0);
  a(1) = rhs(1) / D(1, 1);
  return a;
}

template <class Scalar>
VecN<Scalar> TssTpl<Scalar>::drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2,
                                   const Scalar&) const {
  const Coefficients c = c_;
  eigen_assert(x1.size() == 2 && x2.size() == 2);
  // One evaluation of the four trigonometric values; the same terms as velocity_terms and
  // gravity_terms (the tests check drift against acceleration()).
  const auto t = tss_detail::trig_of<Scalar>(x1);
  return tss_detail::drift_of(c, t, tss_detail::inertial_of(c, t), x2);
}

template <class Scalar>
MatN<Scalar> TssTpl<Scalar>::input_matrix(const VecN<Scalar>& x1, const Scalar&) const {
  const Coefficients c = c_;
  eigen_assert(x1.size() == 2);
  return tss_detail::input_matrix_of(c,
                                     tss_detail::inertial_of(c, tss_detail::trig_of<Scalar>(x1)));
}

template <class Scalar>
void TssTpl<Scalar>::affine_terms(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar&,
                                  VecN<Scalar>& f, MatN<Scalar>& g) const {
  const Coefficients c = c_;
  eigen_assert(x1.size() == 2 && x2.size() == 2);
  const auto t = tss_detail::trig_of<Scalar>(x1);
  const auto in = tss_detail::inertial_of(c, t);
  f = tss_detail::drift_of(c, t, in, x2);
  g = tss_detail::input_matrix_of(c, in);
}

}  // namespace asmc
