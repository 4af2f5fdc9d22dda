// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Joint geometry of a 6-6 Gough-Stewart platform (seed section 4.2, eq. 4.5).
///
/// Frames (docs/hexapod.md): the base frame has its origin in the plane of the base joints
/// A_i (for the generator: at their centroid), z normal to the base and pointing to the
/// platform (z is vertical for the telescope hexapod of SPEC 10). The platform frame has its
/// origin in the plane of the platform joints B_i (for the generator: at their centroid). Leg i
/// joins A_i (base frame) to B_i (platform frame). At the home pose the platform frame is the base
/// frame translated by `home_position` (no rotation). Lengths are in metres.
#include <Eigen/Dense>
#include <string>

namespace asmc {

struct HexapodGeometry {
  /// Base joints A_i, columns, base frame [m].
  Eigen::Matrix<double, 3, 6> base;
  /// Platform joints B_i, columns, platform frame [m].
  Eigen::Matrix<double, 3, 6> platform;
  /// Platform origin at the home pose, base frame [m] (home orientation: identity).
  Eigen::Vector3d home_position = Eigen::Vector3d::Zero();

  /// The camera hexapod of the Rubin Observatory (SPEC 10): joint coordinates given in
  /// micrometres, converted to metres; both frames keep the x-y axes of SPEC 10, the base
  /// origin is moved down to the base-joint plane (z = -525000 um) and the platform origin
  /// to the mover-joint plane (z = -121400 um), so all joints have z = 0 in their frame and
  /// the home position is (0, 0, 0.4036 m).
  static HexapodGeometry telescope();

  /// Characteristic length L [m] of the mechanism: the mean distance of the platform joints
  /// from the platform origin. Moments are divided by L wherever directions and moments are
  /// compared (unit-consistent condition numbers, docs/singularity.md).
  double characteristic_length() const;

  /// Whether a line matrix singular at the home pose is accepted (scenario key
  /// `[plant] allow_singular_home`, docs/hexapod.md). The singularity analyser never needs a
  /// regular home (architecture-singular designs are what it must recognise) and accepts
  /// them always; models that invert G at home (simulate, check, verify) refuse them unless
  /// this flag is set.
  bool allow_singular_home = false;

  /// Refuses degenerate geometry with InputError(where, ...): non-finite coordinates, all
  /// joints at the origin, a zero-length leg at home, or (unless allow_singular_home) a
  /// line matrix (Plücker lines of the legs) that is singular at home (e.g. collinear joints,
  /// all legs through one point, lines of a pencil, two legs on one line). The tolerance:
  /// smallest / largest singular value of the unit-consistent line matrix below 1e-9.
  /// Coincident base or platform joints are accepted: 3-3, 6-3 and 3-6 designs (two legs
  /// sharing a spherical joint) are regular at most poses.
  void validate(const std::string& where) const;
};

/// Leg stroke of the actuators: every leg length l_i (4.6) must stay in [min_length,
/// max_length] [m]. The seed gives no stroke for its secondary-mirror hexapod; the default
/// (`default_leg_stroke`) is the actuator travel of the SPEC 10 hexapod, +-14.1 mm about the
/// home leg length (Rubin ts_mthexapod constants.py: ACTUATOR_MIN_LENGTH / ACTUATOR_MAX_LENGTH
/// = -14100 / +14100 um, relative to the mid-stroke length), docs/hexapod.md "Leg strokes".
struct LegStroke {
  double min_length = 0;  ///< [m], > 0
  double max_length = 0;  ///< [m], > min_length

  /// InputError(where + ".leg_length_min" / ".leg_length_max") for a non-finite or
  /// non-positive length or min_length >= max_length.
  void validate(const std::string& where) const;
  /// max(l - max_length, min_length - l, 0): how far a leg of length l is out of stroke [m].
  double excess(double length) const;
};

/// Actuator travel of the SPEC 10 (Rubin camera) hexapod about mid-stroke [m].
inline constexpr double kTelescopeActuatorTravel = 0.0141;

/// Leg lengths |home_position + B_i - A_i| at the home pose [m].
Eigen::Matrix<double, 6, 1> home_leg_lengths(const HexapodGeometry& g);

/// [shortest home leg - travel, longest home leg + travel]: the default stroke of any geometry
/// (for the telescope hexapod [0.478832 m, 0.507118 m]).
LegStroke default_leg_stroke(const HexapodGeometry& g, double travel = kTelescopeActuatorTravel);

/// Parameters of the semi-regular 6-6 generator (angles in radians, lengths in metres).
/// Base joints come in three pairs centred at 90, 210, 330 degrees, each pair at +-
/// `base_half_angle` about its centre; platform joints in three pairs centred at 30, 150,
/// 270 degrees, at +- `platform_half_angle`. Leg 2k+1 joins the first base joint of pair k
/// (centre - base_half_angle) to the platform joint at centre - 60 deg + platform_half_angle;
/// leg 2k+2 joins the second (centre + base_half_angle) to centre + 60 deg -
/// platform_half_angle. With radii 0.6923 / 0.6971 m, half-angles 19.19 / 17.29 degrees and
/// height 0.4036 m this reproduces the SPEC 10 hexapod to about a millimetre. A half-angle
/// of 0 makes the joints of each pair coincide: both 0 is the 3-3 octahedral manipulator
/// (platform vertices at 30, 150, 270 degrees, base vertices at 90, 210, 330 degrees).
struct SemiRegularHexapod {
  double base_radius = 0.6923;
  double platform_radius = 0.6971;
  double base_half_angle = 0.33500;      // 19.19 deg
  double platform_half_angle = 0.30178;  // 17.29 deg
  double height = 0.4036;
};

/// Builds and validates a semi-regular geometry; InputError(where, ...) on bad parameters
/// (non-positive radius or height, half-angles outside [0, 60 deg)) or degenerate geometry.
/// `allow_singular_home`: as HexapodGeometry::allow_singular_home.
HexapodGeometry make_semi_regular_hexapod(const SemiRegularHexapod& p, const std::string& where,
                                          bool allow_singular_home = false);

}  // namespace asmc
