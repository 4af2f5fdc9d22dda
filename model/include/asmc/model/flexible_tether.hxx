// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Definitions of flexible_tether.hpp (derivation: docs/flexible-tether.md).
#include <cmath>

#include "asmc/model/flexible_tether.hpp"
#include "asmc/model/tss.hpp"

namespace asmc {

template <class Scalar>
FlexibleTetherTpl<Scalar>::FlexibleTetherTpl(const FlexibleTetherParametersTpl<Scalar>& parameters)
    : p_(parameters) {
  if (p_.segments < 1)
    throw InputError("segments", "must be at least 1, got " + std::to_string(p_.segments));
  tss_detail::check_parameter(p_.carrier_mass, "carrier_mass", true);
  tss_detail::check_parameter(p_.module_mass, "module_mass", true);
  tss_detail::check_parameter(p_.tether_mass, "tether_mass", true);
  tss_detail::check_parameter(p_.tether_length, "tether_length", true);
  tss_detail::check_parameter(p_.elastic_modulus, "elastic_modulus", true);
  tss_detail::check_parameter(p_.cross_section, "cross_section", true);
  tss_detail::check_parameter(p_.damping, "damping", false);
  if (certainly(is_negative(p_.damping)))
    throw InputError("damping",
                     "must not be negative, got " + std::to_string(value_of(p_.damping)));
  tss_detail::check_parameter(p_.mu, "mu", true);
  tss_detail::check_parameter(p_.orbit_radius, "orbit_radius", true);
  tss_detail::check_parameter(p_.omega_z, "omega_z", false);
  using std::sqrt;
  const Scalar n(p_.segments);
  const Scalar r3 = p_.orbit_radius * p_.orbit_radius * p_.orbit_radius;
  c_.w0 = sqrt(p_.mu / r3);
  c_.two_w0 = Scalar(2) * c_.w0;
  c_.w02 = c_.w0 * c_.w0;
  c_.three_w02 = Scalar(3) * c_.w02;
  c_.l0 = p_.tether_length / n;
  c_.inv_l0 = Scalar(1) / c_.l0;
  c_.k = p_.elastic_modulus * p_.cross_section * c_.inv_l0;
  c_.c_l0 = p_.damping * c_.inv_l0;
  c_.half_k = c_.k / Scalar(2);
  c_.wz = p_.omega_z;
  const int nodes = p_.segments + 1;
  const Scalar half_segment = p_.tether_mass / (Scalar(2) * n);
  mass_.resize(nodes);
  inv_mass_.resize(nodes);
  for (int i = 0; i < nodes; ++i) {
    const int adjacent = (i > 0 ? 1 : 0) + (i < p_.segments ? 1 : 0);
    Scalar m = Scalar(adjacent) * half_segment;
    if (i == 0) m = m + p_.carrier_mass;
    if (i == p_.segments) m = m + p_.module_mass;
    mass_(i) = m;
    inv_mass_(i) = Scalar(1) / m;
  }
}

template <class Scalar>
Scalar FlexibleTetherTpl<Scalar>::node_mass(int i) const {
  return mass_(i);
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::Segment FlexibleTetherTpl<Scalar>::segment(const VecX& x,
                                                                               int j) const {
  using std::sqrt;
  const Coefficients c = c_;
  const Vec3 d = x.template segment<3>(6 * (j + 1)) - x.template segment<3>(6 * j);
  const Vec3 w = x.template segment<3>(6 * (j + 1) + 3) - x.template segment<3>(6 * j + 3);
  Segment s;
  s.length = sqrt(d.dot(d));
  s.e = d / s.length;
  s.tension = Scalar(0);
  const Scalar stretch = s.length - c.l0;
  if (certainly(is_positive(stretch))) {
    const Scalar t = c.k * stretch + c.c_l0 * s.e.dot(w);
    if (certainly(is_positive(t))) {
      s.tension = t;
      s.taut = true;
    }
  }
  return s;
}

template <class Scalar>
void FlexibleTetherTpl<Scalar>::derivative(const VecX& x, VecX& dxdt) const {
  const Coefficients c = c_;
  const int nodes = this->nodes();
  dxdt.resize(size());
  for (int i = 0; i < nodes; ++i) {
    const Vec3 r = x.template segment<3>(6 * i);
    const Vec3 v = x.template segment<3>(6 * i + 3);
    dxdt.template segment<3>(6 * i) = v;
    dxdt(6 * i + 3) = c.two_w0 * v(1) + c.three_w02 * r(0);
    dxdt(6 * i + 4) = -(c.two_w0 * v(0));
    dxdt(6 * i + 5) = -(c.w02 * r(2));
  }
  for (int j = 0; j < p_.segments; ++j) {
    const Segment s = segment(x, j);
    if (!s.taut) continue;
    const Vec3 f = s.tension * s.e;  // force on node j; node j+1 gets -f
    dxdt.template segment<3>(6 * j + 3) += f * inv_mass_(j);
    dxdt.template segment<3>(6 * (j + 1) + 3) -= f * inv_mass_(j + 1);
  }
}

template <class Scalar>
void FlexibleTetherTpl<Scalar>::derivative(const VecX& x, VecX& dxdt, const Vec3& f_carrier,
                                           const Vec3& f_module) const {
  derivative(x, dxdt);
  const Vec3 a0 = f_carrier * inv_mass_(0);
  const Vec3 an = f_module * inv_mass_(p_.segments);
  for (int a = 0; a < 3; ++a) {
    dxdt(3 + a) = dxdt(3 + a) + a0(a);
    dxdt(6 * p_.segments + 3 + a) = dxdt(6 * p_.segments + 3 + a) + an(a);
  }
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::VecX FlexibleTetherTpl<Scalar>::tensions(const VecX& x) const {
  VecX t(p_.segments);
  for (int j = 0; j < p_.segments; ++j) t(j) = segment(x, j).tension;
  return t;
}

template <class Scalar>
Scalar FlexibleTetherTpl<Scalar>::jacobi_integral(const VecX& x) const {
  const Coefficients c = c_;
  Scalar e(0);
  for (int i = 0; i < nodes(); ++i) {
    const Vec3 r = x.template segment<3>(6 * i);
    const Vec3 v = x.template segment<3>(6 * i + 3);
    const Scalar specific = v.dot(v) - c.three_w02 * r(0) * r(0) + c.w02 * r(2) * r(2);
    e = e + mass_(i) * specific / Scalar(2);
  }
  for (int j = 0; j < p_.segments; ++j) {
    const Segment s = segment(x, j);
    const Scalar stretch = s.length - c.l0;
    if (certainly(is_positive(stretch))) e = e + c.half_k * stretch * stretch;
  }
  return e;
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::Vec3 FlexibleTetherTpl<Scalar>::end_vector(
    const VecX& x) const {
  return x.template segment<3>(6 * p_.segments) - x.template segment<3>(0);
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::Vec3 FlexibleTetherTpl<Scalar>::end_velocity(
    const VecX& x) const {
  return x.template segment<3>(6 * p_.segments + 3) - x.template segment<3>(3);
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::Vec4 FlexibleTetherTpl<Scalar>::angles(const VecX& x,
                                                                           const Scalar& t) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Coefficients c = c_;
  const Vec3 d = end_vector(x);
  const Vec3 dd = end_velocity(x);
  const Scalar spin = c.wz * t;
  const Scalar ct = cos(spin), st = sin(spin);
  const Scalar xr = d(0) * ct + d(1) * st;
  const Scalar yr = d(1) * ct - d(0) * st;
  const Scalar rho2 = d(0) * d(0) + d(1) * d(1);
  const Scalar rho = sqrt(rho2);
  const Scalar n2 = rho2 + d(2) * d(2);
  Vec4 out;
  out(0) = atan2(yr, xr);
  out(1) = atan2(d(2), rho);
  out(2) = (d(0) * dd(1) - d(1) * dd(0)) / rho2 - c.wz;
  out(3) = (dd(2) * rho2 - d(2) * (d(0) * dd(0) + d(1) * dd(1))) / (rho * n2);
  return out;
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::Vec3 FlexibleTetherTpl<Scalar>::end_force_pair(
    const VecX& x, const Vec2& tau) const {
  using std::sqrt;
  const Vec3 d = end_vector(x);
  const Scalar rho = sqrt(d(0) * d(0) + d(1) * d(1));
  const Scalar length = sqrt(d.dot(d));
  const Vec3 e_alpha(-d(1) / rho, d(0) / rho, Scalar(0));
  const Vec3 e_beta = (d / length).cross(e_alpha);
  return (tau(0) / rho) * e_alpha + (tau(1) / length) * e_beta;
}

template <class Scalar>
Scalar FlexibleTetherTpl<Scalar>::rod_inertia() const {
  Scalar total(0), first(0);
  for (int i = 0; i < nodes(); ++i) {
    const Scalar s = Scalar(i) * c_.l0;
    total = total + mass_(i);
    first = first + mass_(i) * s;
  }
  const Scalar centre = first / total;
  Scalar inertia(0);
  for (int i = 0; i < nodes(); ++i) {
    const Scalar s = Scalar(i) * c_.l0 - centre;
    inertia = inertia + mass_(i) * s * s;
  }
  return inertia;
}

template <class Scalar>
typename FlexibleTetherTpl<Scalar>::SparseMatrix FlexibleTetherTpl<Scalar>::jacobian_pattern()
    const {
  const int nodes = this->nodes();
  std::vector<Eigen::Triplet<Scalar, int>> entries;
  entries.reserve(std::size_t(nodes) * 60);
  for (int i = 0; i < nodes; ++i) {
    for (int a = 0; a < 3; ++a) {
      entries.emplace_back(6 * i + a, 6 * i + a, Scalar(0));      // diagonal (for I - h J)
      entries.emplace_back(6 * i + a, 6 * i + 3 + a, Scalar(0));  // r' = v
    }
    for (int k = std::max(0, i - 1); k <= std::min(nodes - 1, i + 1); ++k)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 6; ++b) entries.emplace_back(6 * i + 3 + a, 6 * k + b, Scalar(0));
  }
  SparseMatrix J(size(), size());
  J.setFromTriplets(entries.begin(), entries.end());
  J.makeCompressed();
  return J;
}

namespace tether_detail {
/// J(row0 + a, col0 + b) += scale * M(a, b), a, b < 3.
template <class Scalar, class Mat, class Sparse>
void add_block(Sparse& J, int row0, int col0, const Mat& M, const Scalar& scale) {
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) J.coeffRef(row0 + a, col0 + b) += scale * M(a, b);
}
}  // namespace tether_detail

template <class Scalar>
void FlexibleTetherTpl<Scalar>::jacobian(const VecX& x, SparseMatrix& J) const {
  const Coefficients c = c_;
  const int nodes = this->nodes();
  for (Eigen::Index k = 0; k < J.nonZeros(); ++k) J.valuePtr()[k] = Scalar(0);
  for (int i = 0; i < nodes; ++i) {
    for (int a = 0; a < 3; ++a) J.coeffRef(6 * i + a, 6 * i + 3 + a) = Scalar(1);
    J.coeffRef(6 * i + 3, 6 * i) = c.three_w02;
    J.coeffRef(6 * i + 3, 6 * i + 4) = c.two_w0;
    J.coeffRef(6 * i + 4, 6 * i + 3) = -c.two_w0;
    J.coeffRef(6 * i + 5, 6 * i + 2) = -c.w02;
  }
  using tether_detail::add_block;
  for (int j = 0; j < p_.segments; ++j) {
    const Segment s = segment(x, j);
    if (!s.taut) continue;
    const Vec3 w = x.template segment<3>(6 * (j + 1) + 3) - x.template segment<3>(6 * j + 3);
    const Mat3 eet = s.e * s.e.transpose();
    const Mat3 proj = Mat3::Identity() - eet;
    const Vec3 w_perp = proj * w;
    // f = T e: df/dd = k e e' + c/(l0 L) e (P w)' + T/L P,  df/dw = c/l0 e e'.
    const Mat3 K = c.k * eet + (c.c_l0 / s.length) * (s.e * w_perp.transpose()) +
                   (s.tension / s.length) * proj;
    const Mat3 Cw = c.c_l0 * eet;
    const int ra = 6 * j + 3, rb = 6 * (j + 1) + 3;  // acceleration rows of nodes j, j+1
    const int ca = 6 * j, cb = 6 * (j + 1);          // position columns of nodes j, j+1
    const Scalar ia = inv_mass_(j), ib = inv_mass_(j + 1);
    add_block(J, ra, cb, K, ia);
    add_block(J, ra, ca, K, Scalar(-ia));
    add_block(J, ra, cb + 3, Cw, ia);
    add_block(J, ra, ca + 3, Cw, Scalar(-ia));
    add_block(J, rb, cb, K, Scalar(-ib));
    add_block(J, rb, ca, K, ib);
    add_block(J, rb, cb + 3, Cw, Scalar(-ib));
    add_block(J, rb, ca + 3, Cw, ib);
  }
}

template <class Scalar>
typename RigidTetherTpl<Scalar>::Vec4 RigidTetherTpl<Scalar>::derivative(const Vec4& x) const {
  using std::cos;
  using std::sin;
  const Scalar w0 = w0_;
  const Scalar st = sin(x(0)), ct = cos(x(0)), sp = sin(x(1)), cp = cos(x(1));
  const Scalar rate = x(2) + w0;
  const Scalar three_w02 = Scalar(3) * w0 * w0;
  Vec4 dx;
  dx(0) = x(2);
  dx(1) = x(3);
  dx(2) = Scalar(2) * sp / cp * x(3) * rate - three_w02 * st * ct;
  dx(3) = -(sp * cp * (rate * rate + three_w02 * ct * ct));
  return dx;
}

template <class Scalar>
VecN<Scalar> RigidTetherTpl<Scalar>::drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2,
                                           const Scalar& t) const {
  const Vec4 x(x1(0) + wz_ * t, x1(1), x2(0) + wz_, x2(1));  // (theta, phi, theta', phi')
  const Vec4 dx = derivative(x);
  VecN<Scalar> f(2);
  f << dx(2), dx(3);
  return f;
}

template <class Scalar>
MatN<Scalar> RigidTetherTpl<Scalar>::input_matrix(const VecN<Scalar>& x1, const Scalar&) const {
  using std::cos;
  const Scalar cp = cos(x1(1));
  MatN<Scalar> g = MatN<Scalar>::Zero(2, 2);
  g(0, 0) = Scalar(1) / (inertia_ * cp * cp);
  g(1, 1) = Scalar(1) / inertia_;
  return g;
}

template <class Scalar>
Scalar RigidTetherTpl<Scalar>::jacobi_integral(const Vec4& x) const {
  using std::cos;
  using std::sin;
  const Scalar w02 = w0_ * w0_;
  const Scalar ct = cos(x(0)), sp = sin(x(1)), cp = cos(x(1));
  const Scalar kinetic = (x(3) * x(3) + cp * cp * x(2) * x(2)) / Scalar(2);
  return kinetic - w02 * (Scalar(3) * cp * cp * ct * ct - sp * sp) / Scalar(2);
}

template <class Scalar>
typename RigidTetherTpl<Scalar>::Vec4 RigidTetherTpl<Scalar>::angles(const Vec4& x,
                                                                     const Scalar& t) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  const Scalar dev = x(0) - wz_ * t;
  Vec4 out;
  out(0) = atan2(sin(dev), cos(dev));
  out(1) = x(1);
  out(2) = x(2) - wz_;
  out(3) = x(3);
  return out;
}

}  // namespace asmc
