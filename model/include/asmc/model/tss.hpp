// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Tethered satellite system (TSS) of the seed's section 4.1, equations (4.1)-(4.4), with the
/// equations of motion re-derived from L = T - Pi (docs/tss-derivation.md; every difference
/// from the printed seed is in docs/errata/tss.md).
///
/// Generalized coordinates q = x1 = (alpha, beta) (roll = in-plane angle, yaw = out-of-plane
/// angle), velocities qdot = x2. The spin rate omega_z = gamma_dot - omega_0 is a constant
/// parameter. With D(q) = diag(I_s, I_y cos^2 alpha + I_s sin^2 alpha) the model is
///   D(q) qddot + C(q, qdot) qdot + G(q) = tau,
/// i.e. the affine plant (2.1) with f = -D^{-1} (C qdot + G) and g = D^{-1} ((4.3), (4.4)).
///
/// Every function is a template on `Scalar` (double, AutoDiff, intervals, GiNaC::ex); it uses
/// only + - * /, unqualified sin and cos, and exact integer constants.
///
/// AutoDiff (dynamic number of directions): seed every component of q and qdot (x1 and x2)
/// with the same number of directions (zeros for a constant input, as make_independent
/// does). Eigen's AutoDiffScalar cannot make an unevaluated product of two derivative-free
/// inputs coherent with a differentiated term (it asserts in debug builds).
#include <memory>

#include "asmc/common/errors.hpp"
#include "asmc/model/affine_plant.hpp"
#include "asmc/model/plant.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// Physical parameters of the TSS. Defaults: Table 1 of the seed (section 5.1.2), plus
/// `inertia_pi`, which the seed never gives a value (see below).
template <class Scalar>
struct TssParametersTpl {
  /// I_s [kg m^2]: principal moment about the x and z axes of I = diag(I_s, I_y, I_s).
  Scalar inertia_s = Scalar(5000);
  /// I_y [kg m^2]: principal moment about the y axis.
  Scalar inertia_y = Scalar(3000);
  /// I_Pi [kg m^2] := I_xSS + I_xSB - I_ySB - I_ySS of (4.2). Not in the seed; default
  /// I_s - I_y = 2000, the x'-y' inertia difference of the tensor diag(I_s, I_y, I_s).
  /// Any finite sign is accepted (it is a difference of inertias).
  Scalar inertia_pi = Scalar(2000);
  /// omega_z = gamma_dot - omega_0 [rad/s], the constant spin rate. Any finite value.
  Scalar omega_z = Scalar(2);
  /// mu [m^3/s^2]: gravitational parameter of the Earth.
  Scalar mu = Scalar(398000000000000LL);
  /// r [m]: orbit radius of the mass centre.
  Scalar orbit_radius = Scalar(2000000);
  /// M [kg]: mass in the tether term of (4.2).
  Scalar mass = Scalar(2000);
  /// l [m]: tether length.
  Scalar tether_length = Scalar(2000);

  template <class S>
  TssParametersTpl<S> cast() const {
    return {S(inertia_s), S(inertia_y),    S(inertia_pi), S(omega_z),
            S(mu),        S(orbit_radius), S(mass),       S(tether_length)};
  }
};
using TssParameters = TssParametersTpl<double>;

/// The TSS model (STYLE A.1: immutable coefficients; every function is const and pure).
/// Satisfies `SecondOrderAffinePlant` (dof() = 2).
template <class Scalar_>
class TssTpl {
 public:
  using Scalar = Scalar_;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat2 = Eigen::Matrix<Scalar, 2, 2>;

  /// \throws asmc::InputError whose message starts with the parameter name (e.g.
  ///   "inertia_s: must be positive, got -1") when I_s, I_y, mu, r, M or l is not positive
  ///   and finite, or I_Pi or omega_z is not finite. Scalars without an ordering (GiNaC::ex)
  ///   are not checked.
  explicit TssTpl(const TssParametersTpl<Scalar>& parameters = {});

  const TssParametersTpl<Scalar>& parameters() const { return p_; }
  int dof() const { return 2; }

  /// The seed's quasi-velocities (section 4.1.2), body-axis components of the angular
  /// velocity: (alpha' + wz sin b, beta' cos a + wz cos b sin a, wz cos b cos a - beta' sin a).
  Vec3 angular_velocity(const Vec2& q, const Vec2& qdot) const;
  /// T_rot = 1/2 <omega, I omega> ((4.1) without the constant orbital term T_CI).
  Scalar kinetic_energy(const Vec2& q, const Vec2& qdot) const;
  /// Pi of (4.2) without its constant -mu/r:
  ///   Pi = 3 mu I_Pi / (2 r^3) cos^2 beta + mu M l^2 / (2 r^3) sin^2 alpha.
  Scalar potential_energy(const Vec2& q) const;
  /// L = T_rot - Pi (constants dropped: they change neither the motion nor the drift of E).
  Scalar lagrangian(const Vec2& q, const Vec2& qdot) const;
  /// Jacobi integral E = qdot . dL/dqdot - L = 1/2 qdot' D qdot - T0(q) + Pi(q), where T0 is
  /// the velocity-free part of T. Conserved by the free motion (L has no explicit t).
  Scalar jacobi_integral(const Vec2& q, const Vec2& qdot) const;

  /// D(q) = diag(I_s, I_y cos^2 alpha + I_s sin^2 alpha) (symmetric positive definite).
  Mat2 mass_matrix(const Vec2& q) const;
  /// C(q, qdot): Christoffel part plus the skew gyroscopic part; Ddot - 2C is skew.
  Mat2 velocity_matrix(const Vec2& q, const Vec2& qdot) const;
  /// C(q, qdot) qdot (computed directly, without forming C).
  Vec2 velocity_terms(const Vec2& q, const Vec2& qdot) const;
  /// G(q) = grad (Pi - T0): gravity gradient and centrifugal terms.
  Vec2 gravity_terms(const Vec2& q) const;
  /// qddot = D^{-1} (tau - C qdot - G).
  Vec2 acceleration(const Vec2& q, const Vec2& qdot, const Vec2& tau) const;

  /// f(x, t) = -D^{-1}(x1) (C(x1, x2) x2 + G(x1)) of (4.3). x1, x2 have 2 components.
  VecN<Scalar> drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar& t) const;
  /// g(x1, t) = D^{-1}(x1) of (4.3).
  MatN<Scalar> input_matrix(const VecN<Scalar>& x1, const Scalar& t) const;
  /// f and g together, from one evaluation of the four sines and cosines (the same
  /// formulas as drift and input_matrix, so the same values).
  void affine_terms(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar& t,
                    VecN<Scalar>& f, MatN<Scalar>& g) const;

  template <class S>
  TssTpl<S> cast() const {
    return TssTpl<S>(p_.template cast<S>());
  }

 private:
  TssParametersTpl<Scalar> p_;
  /// Coefficients derived from p_. Every function works on a local copy: Eigen's
  /// AutoDiffScalar resizes derivative-free operands in place (make_coherent), which must
  /// not touch the model (it is shared, and must accept any number of directions per call).
  struct Coefficients {
    Scalar is, iy, wz;  // I_s, I_y, omega_z
    Scalar k_alpha;     // mu M l^2 / r^3: Pi_tether = k_alpha/2 sin^2 alpha
    Scalar k_beta;      // 3 mu I_Pi / r^3: Pi_station = k_beta/2 cos^2 beta
    // Parameter-only products kept as stored scalars: AutoDiffScalar cannot combine an
    // unevaluated derivative-free expression with a differentiated one.
    Scalar d_i;      // I_s - I_y
    Scalar two_d_i;  // 2 (I_s - I_y)
    Scalar wz2;      // omega_z^2
    Scalar wz2_d_i;  // omega_z^2 (I_s - I_y)
  };
  Coefficients c_;
};
using Tss = TssTpl<double>;

/// The TSS behind the run-time `Plant` interface: coordinate names {"alpha", "beta"},
/// invariant() = the Jacobi integral.
std::unique_ptr<Plant> make_tss_plant(const Tss& tss);

}  // namespace asmc

#include "asmc/model/tss.hxx"
#include "asmc/model/tss.txx"
