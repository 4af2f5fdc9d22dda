// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Flexible lumped-mass tether between the carrier satellite and the docking module (issue 8;
/// the "string model" the seed names as future work in section 6.2). Derivation, parameters
/// and the relation to the rigid model (4.3): docs/flexible-tether.md.
///
/// Nodes 0..N: node 0 is the carrier (mass M), node N the docking module (mass m), nodes
/// 1..N-1 the beads; segment j joins node j and node j+1 (rest length l/N). Each segment's
/// mass m_t/N is lumped half to each of its two nodes. Positions are in the orbital (Hill)
/// frame of the circular orbit of radius r: x radial (up), y along-track, z orbit normal,
/// rotating at omega_0 = sqrt(mu/r^3). Per node i the equations of motion are Hill's
///   x'' = 2 w0 y' + 3 w0^2 x + F_x/m_i,  y'' = -2 w0 x' + F_y/m_i,  z'' = -w0^2 z + F_z/m_i
/// (gravity gradient, centrifugal and Coriolis terms), F the segment forces plus external
/// forces on the end bodies. Segment force: tension only (Kelvin-Voigt when taut),
///   T = EA (L - l0)/l0 + c (e . (v_{j+1} - v_j))/l0  if L > l0 and that value is positive,
///   T = 0                                              otherwise (slack).
/// State layout, node by node: x = (r_0, v_0, r_1, v_1, ..., r_N, v_N), 6 (N+1) entries,
/// so the Jacobian is block tridiagonal with 6x6 blocks (banded, bandwidth 11).
///
/// Every function is a template on `Scalar` (double, AutoDiff); the slack branch asks
/// `certainly(is_positive(...))`, so an AutoDiff run follows the branch of its value.
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "asmc/common/errors.hpp"
#include "asmc/model/affine_plant.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// Parameters of the lumped-mass tether. Defaults: Table 1 of the seed where it applies
/// (M, l, mu, r, omega_z), documented choices elsewhere (docs/flexible-tether.md).
template <class Scalar>
struct FlexibleTetherParametersTpl {
  /// N: number of segments (N - 1 beads). At least 1.
  int segments = 10;
  /// M [kg]: carrier satellite (Table 1).
  Scalar carrier_mass = Scalar(2000);
  /// m [kg]: docking module with payload (not in the seed).
  Scalar module_mass = Scalar(200);
  /// m_t [kg]: tether mass (not in the seed), lumped to the nodes.
  Scalar tether_mass = Scalar(50);
  /// l [m]: unstretched tether length (Table 1).
  Scalar tether_length = Scalar(2000);
  /// E [Pa]: Young's modulus (not in the seed; aramid/UHMWPE class, 100 GPa).
  Scalar elastic_modulus = Scalar(100000000000LL);
  /// A [m^2]: cross-section (not in the seed; 10 cm^2).
  Scalar cross_section = Scalar(1) / Scalar(1000);
  /// c [N s]: axial damping, force per unit strain rate (0: undamped).
  Scalar damping = Scalar(0);
  /// mu [m^3/s^2] (Table 1).
  Scalar mu = Scalar(398000000000000LL);
  /// r [m]: orbit radius (Table 1).
  Scalar orbit_radius = Scalar(2000000);
  /// omega_z [rad/s]: nominal spin rate about the orbit normal (Table 1); the in-plane angle
  /// alpha is measured from the nominally spinning direction.
  Scalar omega_z = Scalar(2);

  template <class S>
  FlexibleTetherParametersTpl<S> cast() const {
    return {segments,           S(carrier_mass),  S(module_mass), S(tether_mass), S(tether_length),
            S(elastic_modulus), S(cross_section), S(damping),     S(mu),          S(orbit_radius),
            S(omega_z)};
  }
};
using FlexibleTetherParameters = FlexibleTetherParametersTpl<double>;

/// The lumped-mass tether (STYLE A.1: immutable coefficients, pure const functions).
template <class Scalar_>
class FlexibleTetherTpl {
 public:
  using Scalar = Scalar_;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec4 = Eigen::Matrix<Scalar, 4, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  /// Compressed-column sparse matrix (the layout SuiteSparse factorizes).
  using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// \throws asmc::InputError whose message starts with the parameter name when N < 1, a
  ///   mass, l, E, A, mu or r is not positive and finite, c is negative, omega_z not finite.
  explicit FlexibleTetherTpl(const FlexibleTetherParametersTpl<Scalar>& parameters = {});

  const FlexibleTetherParametersTpl<Scalar>& parameters() const { return p_; }
  int segments() const { return p_.segments; }
  int nodes() const { return p_.segments + 1; }
  /// 6 (N + 1).
  Eigen::Index size() const { return 6 * Eigen::Index(nodes()); }
  /// omega_0 = sqrt(mu / r^3), the rate of the orbital frame.
  Scalar orbital_rate() const { return c_.w0; }
  /// l0 = l / N.
  Scalar rest_length() const { return c_.l0; }
  /// Lumped mass of node i: end body plus half of each adjacent segment's mass.
  Scalar node_mass(int i) const;

  /// dx/dt of the state x (layout above); `f_carrier`, `f_module`: external forces [N] on
  /// node 0 and node N in orbital-frame components (control forces, disturbances).
  void derivative(const VecX& x, VecX& dxdt, const Vec3& f_carrier, const Vec3& f_module) const;
  void derivative(const VecX& x, VecX& dxdt) const;
  /// Segment tensions T_0..T_{N-1} [N] (zero where slack).
  VecX tensions(const VecX& x) const;
  /// Jacobi integral of the rotating frame, conserved when c = 0 and no external force acts:
  ///   E = sum_i m_i (|v_i|^2 - w0^2 (3 x_i^2 - z_i^2)) / 2 + sum_j EA/(2 l0) [L_j - l0]_+^2.
  Scalar jacobi_integral(const VecX& x) const;
  /// End-to-end vector d = r_N - r_0 (carrier to docking module) and its rate.
  Vec3 end_vector(const VecX& x) const;
  Vec3 end_velocity(const VecX& x) const;
  /// (alpha, beta, alpha', beta') from the end bodies at time t: alpha is the in-plane angle
  /// of d measured from the nominally spinning direction (x axis rotated by omega_z t about
  /// z), in (-pi, pi]; beta the out-of-plane angle of d, in [-pi/2, pi/2].
  Vec4 angles(const VecX& x, const Scalar& t) const;
  /// The force pair realizing generalized forces (torques) tau = (tau_alpha, tau_beta)
  /// conjugate to the end-body angles (alpha, beta): the force on the docking module (the
  /// carrier gets its negative; net force zero), perpendicular to d = r_N - r_0,
  ///   f = tau_alpha / rho e_alpha + tau_beta / |d| e_beta,   rho = |d| cos beta,
  /// e_alpha = (-d_y, d_x, 0) / rho (horizontal, towards increasing alpha), e_beta = e x e_alpha
  /// (towards increasing beta). Its virtual work f . dd/dalpha = tau_alpha, f . dd/dbeta =
  /// tau_beta; its moment d x f about the centre of mass has tau_alpha about the orbit normal
  /// z and tau_beta about the horizontal axis (d_y, -d_x, 0)/rho (docs/flexible-tether.md,
  /// "Control torques as end-body forces").
  Vec3 end_force_pair(const VecX& x, const Vec2& tau) const;
  /// I = sum_i m_i s_i^2 of the rest geometry (s_i the node's distance from the centre of
  /// mass along the straight tether of length l): the inertia of the rigid-rod limit.
  Scalar rod_inertia() const;

  /// The sparsity pattern of d(dx/dt)/dx (block tridiagonal, diagonal included), compressed.
  SparseMatrix jacobian_pattern() const;
  /// The analytic Jacobian d(dx/dt)/dx written into `J`, which must have jacobian_pattern()
  /// (values only; the pattern is reused). External forces do not depend on x.
  void jacobian(const VecX& x, SparseMatrix& J) const;

  template <class S>
  FlexibleTetherTpl<S> cast() const {
    return FlexibleTetherTpl<S>(p_.template cast<S>());
  }

 private:
  struct Segment {
    Vec3 e;             // unit vector from node j to node j+1
    Scalar length;      // L
    Scalar tension;     // T >= 0
    bool taut = false;  // T > 0 (the force and its derivative are active)
  };
  Segment segment(const VecX& x, int j) const;

  FlexibleTetherParametersTpl<Scalar> p_;
  /// Derived coefficients, stored (not re-multiplied) so AutoDiff never combines two
  /// derivative-free operands in one expression.
  struct Coefficients {
    Scalar w0, two_w0, w02, three_w02;  // omega_0, 2 omega_0, omega_0^2, 3 omega_0^2
    Scalar l0, inv_l0;                  // rest length l/N and 1/l0
    Scalar k;                           // EA / l0: segment stiffness
    Scalar c_l0;                        // c / l0
    Scalar half_k;                      // EA / (2 l0)
    Scalar wz;                          // omega_z
  };
  Coefficients c_;
  VecX mass_, inv_mass_;  // lumped node masses and their inverses
};
using FlexibleTether = FlexibleTetherTpl<double>;

/// The rigid-rod limit of the tether: a rigid straight line of masses through the centre of
/// mass, in the same orbital frame. With the in-plane angle theta of the rod (from x, about
/// z) and the out-of-plane angle phi, its Lagrangian is I times
///   1/2 (phi'^2 + cos^2 phi theta'^2) + w0 cos^2 phi theta' + w0^2/2 (3 cos^2 phi cos^2 theta
///   - sin^2 phi),
/// so the motion does not depend on the mass distribution I:
///   theta'' = 2 tan(phi) phi' (theta' + w0) - 3 w0^2 sin theta cos theta,
///   phi''   = -sin phi cos phi ((theta' + w0)^2 + 3 w0^2 cos^2 theta).
/// State (theta, phi, theta', phi').
template <class Scalar_>
class RigidTetherTpl {
 public:
  using Scalar = Scalar_;
  using Vec4 = Eigen::Matrix<Scalar, 4, 1>;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  /// omega_0 and omega_z as in FlexibleTetherParametersTpl; `inertia` I only scales the
  /// controlled motion (input_matrix), the free motion does not depend on it.
  RigidTetherTpl(const Scalar& orbital_rate, const Scalar& omega_z,
                 const Scalar& inertia = Scalar(1))
      : w0_(orbital_rate), wz_(omega_z), inertia_(inertia) {}
  Vec4 derivative(const Vec4& x) const;
  /// The rod as the affine plant (2.1) in the end-body angles x1 = (alpha, beta),
  /// x2 = (alpha', beta'), theta = alpha + omega_z t, with the generalized forces tau of
  /// FlexibleTetherTpl::end_force_pair as input: drift f = (theta'', phi'') above and
  /// g = diag(1 / (I cos^2 beta), 1 / I) (the rod's mass matrix diag(I cos^2 phi, I)).
  int dof() const { return 2; }
  VecN<Scalar> drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar& t) const;
  MatN<Scalar> input_matrix(const VecN<Scalar>& x1, const Scalar& t) const;
  /// Jacobi integral per unit inertia: 1/2 (phi'^2 + cos^2 phi theta'^2)
  ///   - w0^2/2 (3 cos^2 phi cos^2 theta - sin^2 phi).
  Scalar jacobi_integral(const Vec4& x) const;
  /// (alpha, beta, alpha', beta') as FlexibleTetherTpl::angles defines them.
  Vec4 angles(const Vec4& x, const Scalar& t) const;

 private:
  Scalar w0_, wz_, inertia_;
};
using RigidTether = RigidTetherTpl<double>;

/// Initial state of the flexible tether for the end-body angles (alpha, beta) and rates
/// (alpha', beta') at t = 0: a straight tether through the origin (the centre of mass at
/// rest), every node moving as the rigid rod, each segment pre-stretched to the tension of
/// the rigid spin at the rod's inertial rate sqrt((omega_z + alpha' + omega_0)^2 cos^2 beta +
/// beta'^2) (gravity gradient neglected), so a stiff
/// tether starts near its relative equilibrium instead of ringing axially.
Eigen::VectorXd flexible_tether_initial_state(const FlexibleTether& model,
                                              const Eigen::Vector4d& angles);
/// The parameters with the tether length l chosen so that rod_inertia() equals `inertia`
/// (I scales exactly with l^2 at fixed masses): the flexible tether whose rigid-rod limit
/// has the inertia a controller was designed for. \throws asmc::InputError("inertia") if
/// `inertia` is not positive.
FlexibleTetherParameters with_rod_inertia(FlexibleTetherParameters parameters, double inertia);
/// The rigid rod's state (theta, phi, theta', phi') for the same angles at t = 0.
Eigen::Vector4d rigid_tether_initial_state(const FlexibleTether& model,
                                           const Eigen::Vector4d& angles);

}  // namespace asmc

#include "asmc/model/flexible_tether.hxx"
#include "asmc/model/flexible_tether.txx"
