// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The hexapod secondary-mirror positioner of seed section 4.2 (eqs 4.5-4.9, appendices A
/// and B, corrected: docs/errata/hexapod.md), as a SecondOrderAffinePlant (2.1)/(4.9):
///
///   q = (X, Y, Z, phi1, phi2, phi3),   q'' = f(q, q') + G(q) u,   u = leg forces F_i.
///
/// (X, Y, Z) is the platform origin in the base frame (hexapod_geometry.hpp); the
/// orientation R(phi) (platform -> base) is either the z-x-z Euler rotation of appendix A
/// or an x-y-z Tait-Bryan rotation that is regular at the home pose.
///
/// Dynamics (docs/hexapod.md): massless legs, a rigid platform of mass m whose centre of
/// mass is the platform origin, principal inertia J = diag(Jx, Jy, Jz) in the platform
/// frame, gravity a constant vector g. Kinetic energy T = 1/2 m |p'|^2 + 1/2 w^T J w with
/// the body angular velocity w = E(phi) phi' (not the seed's (4.8), which takes the Euler
/// rates for angular velocities). Potential V = -m g.p. Lagrange's equations (4.7) give
///
///   M(q) q'' + c(q, q') - (m g, 0) = L(q)^T F,   L = dl/dq (leg Jacobian),
///   M = diag(m I, E^T J E),   c = (0, E^T (J E' phi' + w x J w)),
///
/// so f = (g, -E^-1 (E' phi' + J^-1 (w x J w))) and G = M^-1 L^T (the corrected (4.9) /
/// appendix B). Every function is generic in Scalar (double, AutoDiff, intervals).
#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>

#include "asmc/model/affine_plant.hpp"
#include "asmc/model/hexapod_geometry.hpp"
#include "asmc/model/plant.hpp"

namespace asmc {

/// Orientation coordinates of the hexapod.
enum class HexapodOrientation {
  /// R = Rz(phi1) Rx(phi2) Rz(phi3) (appendix A, fixed). The rate map is singular at
  /// phi2 = 0 or pi, which includes the home pose: an orientation-coordinate singularity,
  /// not a mechanism singularity.
  EulerZXZ,
  /// R = Rx(phi1) Ry(phi2) Rz(phi3) (roll-pitch-yaw about moving axes). The rate map is
  /// singular only at phi2 = +-pi/2, far from the working poses.
  TaitBryanXYZ,
};

/// Parses "euler_zxz" / "tait_bryan_xyz"; InputError(where) otherwise.
HexapodOrientation parse_hexapod_orientation(const std::string& name, const std::string& where);
std::string to_string(HexapodOrientation o);

/// Physical parameters (double) of the hexapod, validated by `validate`.
struct HexapodParameters {
  HexapodGeometry geometry = HexapodGeometry::telescope();
  /// Platform + mirror mass [kg]. Not in the seed; the default is documented in
  /// docs/hexapod.md (a 1.2 m secondary-mirror assembly of 250 kg).
  double mass = 250.0;
  /// Principal moments of inertia about the platform axes [kg m^2] (a 0.6 m radius,
  /// 0.1 m thick disc of 250 kg: Jx = Jy = m (3 r^2 + h^2) / 12, Jz = m r^2 / 2).
  Eigen::Vector3d inertia = Eigen::Vector3d(22.7083333333333333, 22.7083333333333333, 45.0);
  /// Gravity [m/s^2] in the base frame (z vertical; the seed puts it on Y).
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.80665);
  HexapodOrientation orientation = HexapodOrientation::TaitBryanXYZ;
  /// Leg stroke (hexapod_geometry.hpp); empty: default_leg_stroke(geometry).
  std::optional<LegStroke> leg_stroke;

  /// The stroke in force: `leg_stroke`, or the geometry's default.
  LegStroke stroke() const { return leg_stroke ? *leg_stroke : default_leg_stroke(geometry); }

  /// InputError(where + "." + key) for non-positive or non-finite mass or inertia,
  /// non-finite gravity, inertia violating the triangle inequality, degenerate geometry, a bad
  /// leg stroke (LegStroke::validate).
  void validate(const std::string& where) const;
};

/// cos and sin of the three orientation coordinates phi, evaluated once per model evaluation
/// (the rotation, the rate map, its drift and its inverse all read them; issue 17).
template <class Scalar>
struct HexapodAngles {
  Scalar c1, s1, c2, s2, c3, s3;
  explicit HexapodAngles(const Eigen::Matrix<Scalar, 3, 1>& phi) {
    using std::cos;
    using std::sin;
    c1 = cos(phi(0)), s1 = sin(phi(0)), c2 = cos(phi(1)), s2 = sin(phi(1));
    c3 = cos(phi(2)), s3 = sin(phi(2));
  }
};

/// R(phi): platform -> base rotation for the chosen orientation coordinates.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> hexapod_rotation(HexapodOrientation o, const HexapodAngles<Scalar>& a) {
  const Scalar &c1 = a.c1, &s1 = a.s1, &c2 = a.c2, &s2 = a.s2, &c3 = a.c3, &s3 = a.s3;
  Eigen::Matrix<Scalar, 3, 3> R;
  if (o == HexapodOrientation::EulerZXZ) {
    R << c1 * c3 - s1 * c2 * s3, -c1 * s3 - s1 * c2 * c3, s1 * s2,  //
        s1 * c3 + c1 * c2 * s3, -s1 * s3 + c1 * c2 * c3, -c1 * s2,  //
        s2 * s3, s2 * c3, c2;
  } else {
    R << c2 * c3, -c2 * s3, s2,                                    //
        c1 * s3 + s1 * s2 * c3, c1 * c3 - s1 * s2 * s3, -s1 * c2,  //
        s1 * s3 - c1 * s2 * c3, s1 * c3 + c1 * s2 * s3, c1 * c2;
  }
  return R;
}
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> hexapod_rotation(HexapodOrientation o,
                                             const Eigen::Matrix<Scalar, 3, 1>& phi) {
  return hexapod_rotation<Scalar>(o, HexapodAngles<Scalar>(phi));
}

/// R of the quaternion q = (w, x, y, z) of any non-zero length n = |q|^2: the unit
/// quaternion's rotation matrix with every entry divided by n,
///   R = [w2+x2-y2-z2, 2(xy-wz), 2(xz+wy); 2(xy+wz), w2-x2+y2-z2, 2(yz-wx);
///        2(xz-wy), 2(yz+wx), w2-x2-y2+z2] / n,
/// so rational components give a rational R (the exact path instantiates it with
/// CGAL::Exact_rational). The caller ensures n != 0.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> quaternion_rotation(const Eigen::Matrix<Scalar, 4, 1>& q) {
  const Scalar &w = q(0), &x = q(1), &y = q(2), &z = q(3);
  const Scalar two(2), n = q.squaredNorm();
  Eigen::Matrix<Scalar, 3, 3> R;
  R << w * w + x * x - y * y - z * z, two * (x * y - w * z), two * (x * z + w * y),  //
      two * (x * y + w * z), w * w - x * x + y * y - z * z, two * (y * z - w * x),   //
      two * (x * z - w * y), two * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R / n;
}

/// Platform joints in the base frame, B_i = p + R b_i (columns), eq. (4.6): the one
/// joint-position formula of the numeric (HexapodTpl) and exact (grassmann_cgal) paths.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 6> hexapod_joint_positions(const Eigen::Matrix<Scalar, 3, 3>& R,
                                                    const Eigen::Matrix<Scalar, 3, 1>& p,
                                                    const Eigen::Matrix<Scalar, 3, 6>& platform) {
  Eigen::Matrix<Scalar, 3, 6> B = R * platform;
  B.colwise() += p;
  return B;
}

/// E(phi): body angular velocity w = E(phi) phi' (components in the platform frame).
/// det E = -sin(phi2) (z-x-z) or cos(phi2) (x-y-z): the orientation-coordinate singularity.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> hexapod_rate_map(HexapodOrientation o, const HexapodAngles<Scalar>& a) {
  const Scalar &c2 = a.c2, &s2 = a.s2, &c3 = a.c3, &s3 = a.s3;
  const Scalar zero(0), one(1);
  Eigen::Matrix<Scalar, 3, 3> E;
  if (o == HexapodOrientation::EulerZXZ) {
    E << s2 * s3, c3, zero,  //
        s2 * c3, -s3, zero,  //
        c2, zero, one;
  } else {
    E << c2 * c3, s3, zero,  //
        -c2 * s3, c3, zero,  //
        s2, zero, one;
  }
  return E;
}
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> hexapod_rate_map(HexapodOrientation o,
                                             const Eigen::Matrix<Scalar, 3, 1>& phi) {
  return hexapod_rate_map<Scalar>(o, HexapodAngles<Scalar>(phi));
}

/// det E(phi) of hexapod_rate_map, in closed form.
template <class Scalar>
Scalar hexapod_rate_map_determinant(HexapodOrientation o, const Eigen::Matrix<Scalar, 3, 1>& phi) {
  using std::cos;
  using std::sin;
  return o == HexapodOrientation::EulerZXZ ? Scalar(-sin(phi(1))) : Scalar(cos(phi(1)));
}

/// E'(phi, phi') phi': the part of w' = E phi'' + E' phi' that does not contain phi''.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> hexapod_rate_map_drift(HexapodOrientation o,
                                                   const HexapodAngles<Scalar>& a,
                                                   const Eigen::Matrix<Scalar, 3, 1>& dphi) {
  const Scalar &c2 = a.c2, &s2 = a.s2, &c3 = a.c3, &s3 = a.s3;
  const Scalar &d1 = dphi(0), &d2 = dphi(1), &d3 = dphi(2);
  Eigen::Matrix<Scalar, 3, 1> r;
  if (o == HexapodOrientation::EulerZXZ) {
    r << d1 * (c2 * d2 * s3 + s2 * c3 * d3) - d2 * s3 * d3,
        d1 * (c2 * d2 * c3 - s2 * s3 * d3) - d2 * c3 * d3, -(d1 * s2 * d2);
  } else {
    r << -(d1 * (s2 * d2 * c3 + c2 * s3 * d3)) + c3 * d3 * d2,
        d1 * (s2 * d2 * s3 - c2 * c3 * d3) - s3 * d3 * d2, c2 * d2 * d1;
  }
  return r;
}
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> hexapod_rate_map_drift(HexapodOrientation o,
                                                   const Eigen::Matrix<Scalar, 3, 1>& phi,
                                                   const Eigen::Matrix<Scalar, 3, 1>& dphi) {
  return hexapod_rate_map_drift<Scalar>(o, HexapodAngles<Scalar>(phi), dphi);
}

/// phi' = E(phi)^-1 w, in closed form (divides by det E).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> hexapod_inverse_rate_map(HexapodOrientation o,
                                                     const HexapodAngles<Scalar>& a,
                                                     const Eigen::Matrix<Scalar, 3, 1>& w) {
  const Scalar &c2 = a.c2, &s2 = a.s2, &c3 = a.c3, &s3 = a.s3;
  Eigen::Matrix<Scalar, 3, 1> r;
  if (o == HexapodOrientation::EulerZXZ) {
    r(0) = (w(0) * s3 + w(1) * c3) / s2;
    r(1) = w(0) * c3 - w(1) * s3;
    r(2) = w(2) - c2 * r(0);
  } else {
    r(0) = (w(0) * c3 - w(1) * s3) / c2;
    r(1) = w(0) * s3 + w(1) * c3;
    r(2) = w(2) - s2 * r(0);
  }
  return r;
}
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> hexapod_inverse_rate_map(HexapodOrientation o,
                                                     const Eigen::Matrix<Scalar, 3, 1>& phi,
                                                     const Eigen::Matrix<Scalar, 3, 1>& w) {
  return hexapod_inverse_rate_map<Scalar>(o, HexapodAngles<Scalar>(phi), w);
}

/// The hexapod model, generic in Scalar (STYLE A.1: immutable coefficients).
template <class Scalar_>
class HexapodTpl {
 public:
  using Scalar = Scalar_;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Mat36 = Eigen::Matrix<Scalar, 3, 6>;
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  using Mat6 = Eigen::Matrix<Scalar, 6, 6>;

  /// From validated double parameters (call p.validate first; the model does not check).
  explicit HexapodTpl(const HexapodParameters& p)
      : base_(p.geometry.base.template cast<Scalar>()),
        platform_(p.geometry.platform.template cast<Scalar>()),
        mass_(p.mass),
        inertia_(p.inertia.template cast<Scalar>()),
        gravity_(p.gravity.template cast<Scalar>()),
        orientation_(p.orientation) {}
  HexapodTpl(Mat36 base, Mat36 platform, Scalar mass, Vec3 inertia, Vec3 gravity,
             HexapodOrientation o)
      : base_(std::move(base)),
        platform_(std::move(platform)),
        mass_(std::move(mass)),
        inertia_(std::move(inertia)),
        gravity_(std::move(gravity)),
        orientation_(o) {}

  int dof() const { return 6; }
  HexapodOrientation orientation() const { return orientation_; }
  const Mat36& base_joints() const { return base_; }
  const Mat36& platform_joints() const { return platform_; }
  const Scalar& mass() const { return mass_; }
  const Vec3& inertia() const { return inertia_; }
  const Vec3& gravity() const { return gravity_; }

  /// R(phi) of appendix A (fixed) or x-y-z, platform -> base.
  Mat3 rotation(const VecN<Scalar>& q) const {
    return hexapod_rotation<Scalar>(orientation_, q.template tail<3>());
  }

  /// B_i in the base frame: p + R b_i, eq. (4.6) (columns).
  Mat36 joint_positions(const VecN<Scalar>& q) const {
    return hexapod_joint_positions<Scalar>(rotation(q), Vec3(q.template head<3>()), platform_);
  }
  /// Leg vectors B_i - A_i (columns), base frame.
  Mat36 leg_vectors(const VecN<Scalar>& q) const { return joint_positions(q) - base_; }
  /// Leg lengths l_i = |B_i - A_i| (4.6).
  Vec6 leg_lengths(const VecN<Scalar>& q) const {
    using std::sqrt;
    const Mat36 d = leg_vectors(q);
    Vec6 l;
    for (int i = 0; i < 6; ++i) l(i) = sqrt(d.col(i).squaredNorm());
    return l;
  }
  /// Direction cosines cos(gamma_ij) of appendix B: unit vectors n_i = (B_i - A_i) / l_i.
  Mat36 direction_cosines(const VecN<Scalar>& q) const { return direction_cosines(q, rotation(q)); }

  /// Leg Jacobian L = dl/dq (row i = leg i): l_i' = n_i.p' + (b_i x R^T n_i).E phi'.
  Mat6 leg_jacobian(const VecN<Scalar>& q) const {
    const HexapodAngles<Scalar> a(q.template tail<3>());
    const Mat3 R = hexapod_rotation<Scalar>(orientation_, a);
    const Mat3 E = hexapod_rate_map<Scalar>(orientation_, a);
    const Mat36 n = direction_cosines(q, R);
    Mat6 L;
    for (int i = 0; i < 6; ++i) {
      const Vec3 nb = R.transpose() * n.col(i);
      const Vec3 mb = platform_.col(i).cross(nb);
      L.template block<1, 3>(i, 0) = n.col(i).transpose();
      L.template block<1, 3>(i, 3) = mb.transpose() * E;
    }
    return L;
  }

  /// Mass matrix M(q) = diag(m I, E^T J E).
  Mat6 mass_matrix(const VecN<Scalar>& q) const {
    const Mat3 E = hexapod_rate_map<Scalar>(orientation_, q.template tail<3>());
    Mat6 M = Mat6::Zero();
    M.template block<3, 3>(0, 0) = Mat3::Identity() * mass_;
    M.template block<3, 3>(3, 3) = E.transpose() * inertia_.asDiagonal() * E;
    return M;
  }

  /// f(q, q') of (4.9): gravity and the velocity terms.
  VecN<Scalar> drift(const VecN<Scalar>& q, const VecN<Scalar>& dq, const Scalar&) const {
    return drift(HexapodAngles<Scalar>(q.template tail<3>()), dq);
  }

  /// G(q) = M^-1 L^T of (4.9) / appendix B (corrected): q'' gains G u from leg forces u.
  MatN<Scalar> input_matrix(const VecN<Scalar>& q, const Scalar&) const {
    return input_matrix(q, HexapodAngles<Scalar>(q.template tail<3>()));
  }

  /// f and G together, the cosines and sines of phi evaluated once (the closed loop's
  /// evaluation; the same arithmetic as drift and input_matrix, so the same values).
  void affine_terms(const VecN<Scalar>& q, const VecN<Scalar>& dq, const Scalar&, VecN<Scalar>& f,
                    MatN<Scalar>& g) const {
    const HexapodAngles<Scalar> a(q.template tail<3>());
    f = drift(a, dq);
    g = input_matrix(q, a);
  }

  /// T = 1/2 m |p'|^2 + 1/2 w^T J w.
  Scalar kinetic_energy(const VecN<Scalar>& q, const VecN<Scalar>& dq) const {
    const Vec3 w =
        hexapod_rate_map<Scalar>(orientation_, q.template tail<3>()) * dq.template tail<3>();
    return (mass_ * dq.template head<3>().squaredNorm() + w.dot(inertia_.cwiseProduct(w))) /
           Scalar(2);
  }
  /// V = -m g.p.
  Scalar potential_energy(const VecN<Scalar>& q) const {
    return -(mass_ * gravity_.dot(q.template head<3>()));
  }
  /// T + V: conserved by the free motion (u = 0, xi = 0).
  Scalar energy(const VecN<Scalar>& q, const VecN<Scalar>& dq) const {
    return kinetic_energy(q, dq) + potential_energy(q);
  }

  template <class S>
  HexapodTpl<S> cast() const {
    return HexapodTpl<S>(base_.template cast<S>(), platform_.template cast<S>(), S(mass_),
                         inertia_.template cast<S>(), gravity_.template cast<S>(), orientation_);
  }

 private:
  /// n_i = (B_i - A_i) / l_i with the rotation R(phi) already evaluated.
  Mat36 direction_cosines(const VecN<Scalar>& q, const Mat3& R) const {
    using std::sqrt;
    Mat36 d = hexapod_joint_positions<Scalar>(R, Vec3(q.template head<3>()), platform_) - base_;
    for (int i = 0; i < 6; ++i) d.col(i) /= sqrt(d.col(i).squaredNorm());
    return d;
  }

  VecN<Scalar> drift(const HexapodAngles<Scalar>& a, const VecN<Scalar>& dq) const {
    const Vec3 dphi = dq.template tail<3>();
    const Mat3 E = hexapod_rate_map<Scalar>(orientation_, a);
    const Vec3 w = E * dphi;
    const Vec3 Jw = inertia_.cwiseProduct(w);
    const Vec3 rhs = -(hexapod_rate_map_drift<Scalar>(orientation_, a, dphi) +
                       w.cross(Jw).cwiseQuotient(inertia_));
    VecN<Scalar> f(6);
    f.template head<3>() = gravity_;
    f.template tail<3>() = hexapod_inverse_rate_map<Scalar>(orientation_, a, rhs);
    return f;
  }

  MatN<Scalar> input_matrix(const VecN<Scalar>& q, const HexapodAngles<Scalar>& a) const {
    const Mat3 R = hexapod_rotation<Scalar>(orientation_, a);
    const Mat36 n = direction_cosines(q, R);
    MatN<Scalar> G(6, 6);
    for (int i = 0; i < 6; ++i) {
      const Vec3 torque = platform_.col(i).cross(R.transpose() * n.col(i));
      G.template block<3, 1>(0, i) = n.col(i) / mass_;
      G.template block<3, 1>(3, i) =
          hexapod_inverse_rate_map<Scalar>(orientation_, a, Vec3(torque.cwiseQuotient(inertia_)));
    }
    return G;
  }

  Mat36 base_, platform_;
  Scalar mass_;
  Vec3 inertia_, gravity_;
  HexapodOrientation orientation_;
};
using Hexapod = HexapodTpl<double>;

/// The double hexapod behind the run-time Plant interface: coordinate names
/// {"X","Y","Z","phi1","phi2","phi3"}, invariant T + V. Validates `p` (InputError(where)).
std::unique_ptr<Plant> make_hexapod_plant(const HexapodParameters& p,
                                          const std::string& where = "hexapod");

}  // namespace asmc

#include "asmc/model/hexapod.txx"
