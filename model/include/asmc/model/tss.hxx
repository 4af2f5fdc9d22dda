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
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0)), sb = sin(q(1)), cb = cos(q(1));
  const Scalar& Is = c.is;
  const Scalar& Iy = c.iy;
  const Scalar J = Iy * ca * ca + Is * sa * sa;
  const Scalar K = Iy * sa * sa + Is * ca * ca;
  const Scalar t2 = (Is * qdot(0) * qdot(0) + J * qdot(1) * qdot(1)) / Scalar(2);
  const Scalar t0 = c.wz2 * (Is * sb * sb + K * cb * cb) / Scalar(2);
  return t2 - t0 + potential_energy(q);
}

template <class Scalar>
typename TssTpl<Scalar>::Mat2 TssTpl<Scalar>::mass_matrix(const Vec2& q) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0));
  Mat2 D;
  D(0, 0) = c.is;
  D(0, 1) = Scalar(0);
  D(1, 0) = Scalar(0);
  D(1, 1) = c.iy * ca * ca + c.is * sa * sa;
  return D;
}

template <class Scalar>
typename TssTpl<Scalar>::Mat2 TssTpl<Scalar>::velocity_matrix(const Vec2& q,
                                                              const Vec2& qdot) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0)), cb = cos(q(1));
  const Scalar& Is = c.is;
  const Scalar Jp = c.two_d_i * sa * ca;
  const Scalar g12 = c.wz * cb * (Is + c.d_i * (ca * ca - sa * sa));
  Mat2 C;
  C(0, 0) = Scalar(0);
  C(0, 1) = g12 - Jp * qdot(1) / Scalar(2);
  C(1, 0) = Jp * qdot(1) / Scalar(2) - g12;
  C(1, 1) = Jp * qdot(0) / Scalar(2);
  return C;
}

template <class Scalar>
typename TssTpl<Scalar>::Vec2 TssTpl<Scalar>::velocity_terms(const Vec2& q,
                                                             const Vec2& qdot) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  const Scalar sa = sin(q(0)), ca = cos(q(0)), cb = cos(q(1));
  const Scalar& Is = c.is;
  const Scalar Jp = c.two_d_i * sa * ca;
  const Scalar g12 = c.wz * cb * (Is + c.d_i * (ca * ca - sa * sa));
  Vec2 cqd;
  cqd(0) = (g12 - Jp * qdot(1) / Scalar(2)) * qdot(1);
  cqd(1) = (Jp * qdot(1) - g12) * qdot(0);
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
  using std::cos;
  using std::sin;
  eigen_assert(x1.size() == 2 && x2.size() == 2);
  // One evaluation of the four trigonometric values; the same terms as velocity_terms and
  // gravity_terms (the tests check drift against acceleration()).
  const Scalar sa = sin(x1(0)), ca = cos(x1(0)), sb = sin(x1(1)), cb = cos(x1(1));
  const Scalar& Is = c.is;
  const Scalar& Iy = c.iy;
  const Scalar sa2 = sa * sa, ca2 = ca * ca, sc = sa * ca;
  const Scalar J = Iy * ca2 + Is * sa2;
  const Scalar Jp = c.two_d_i * sc;
  const Scalar g12 = c.wz * cb * (Is + c.d_i * (ca2 - sa2));
  const Scalar h0 = (g12 - Jp * x2(1) / Scalar(2)) * x2(1) + sc * (c.k_alpha + c.wz2_d_i * cb * cb);
  const Scalar h1 = (Jp * x2(1) - g12) * x2(0) - sb * cb * (c.k_beta + c.wz2_d_i * sa2);
  VecN<Scalar> f(2);
  f(0) = -h0 / Is;
  f(1) = -h1 / J;
  return f;
}

template <class Scalar>
MatN<Scalar> TssTpl<Scalar>::input_matrix(const VecN<Scalar>& x1, const Scalar&) const {
  const Coefficients c = c_;
  using std::cos;
  using std::sin;
  eigen_assert(x1.size() == 2);
  const Scalar sa = sin(x1(0)), ca = cos(x1(0));
  MatN<Scalar> g(2, 2);
  g(0, 0) = Scalar(1) / c.is;
  g(0, 1) = Scalar(0);
  g(1, 0) = Scalar(0);
  g(1, 1) = Scalar(1) / (c.iy * ca * ca + c.is * sa * sa);
  return g;
}

}  // namespace asmc
