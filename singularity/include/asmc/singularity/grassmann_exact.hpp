// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Exact mode of the Grassmann classification (SPEC 5): lines through rational points,
/// decided with CGAL exact predicates (lines meet, parallel, coplanar, concurrent) and exact
/// rational linear algebra (rank, null spaces, the quadratic form of a pencil of complexes).
/// No CGAL type appears here (STYLE A.11): rationals are passed as decimal or p/q strings.
#include <array>
#include <string>
#include <vector>

#include "asmc/model/hexapod_geometry.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/grassmann.hpp"

namespace asmc::singularity {

/// A rational number as text: "3", "-7/4", "0.125", "31e-2", "-1.5E+3" (decimal and scientific
/// text is read exactly in base 10: "0.31" is 31/100; exponents up to +-400).
using RationalText = std::string;
using RationalPoint = std::array<RationalText, 3>;

/// A line through two rational points.
struct RationalSegment {
  RationalPoint a, b;
};

/// Exact classification of up to six lines (InputError for unparsable numbers or
/// coincident points): rank and every circuit with the seed's label.
GrassmannResult classify_lines_exact(const std::vector<RationalSegment>& lines);

/// One twist s = (v_O, w) of the null space of the raw line matrix, exactly: W_raw s = 0
/// (row i = [B_i - A_i, A_i x B_i], so W_raw s = (l_i l_i')_i: the legs keep their lengths to
/// first order). v_O: velocity of the body point at the base origin, w: angular velocity.
/// Scaled so that the first non-zero entry of w (of v_O for a translation) is 1.
struct ExactTwist {
  std::array<RationalText, 3> w, v;
  bool translation = false;  ///< w = 0 (exactly)
  /// Axis point closest to O, w x v_O / |w|^2 (zeros for a translation), and the pitch
  /// w.v_O / |w|^2 [m/rad] ("inf" for a translation): exact, canonical p/q text.
  std::array<RationalText, 3> point{"0", "0", "0"};
  RationalText pitch = "inf";
  Twist numeric;  ///< the same twist in doubles (make_twist; its direction is w / |w|)
};

/// Exact basis of the twists reciprocal to every line (the null space of the raw line
/// matrix; empty when the lines have rank 6). InputError as classify_lines_exact.
std::vector<ExactTwist> null_twists_exact(const std::vector<RationalSegment>& lines);

/// A pose given exactly: rational position and a rational quaternion (w, x, y, z), not
/// necessarily of unit length; R = quaternion_rotation (model/hexapod.hpp; rational entries).
struct RationalPose {
  RationalPoint position;
  std::array<RationalText, 4> quaternion{"1", "0", "0", "0"};
};

/// Exact classification of the legs of geometry g (its doubles are exact rationals) at pose.
/// `det_sign` is the exact sign of det of the raw line matrix; `null_twists` an exact basis
/// of the twists with l' = 0 for every leg (empty when det_sign != 0).
struct ExactPoseResult {
  GrassmannResult grassmann;
  int det_sign = 0;
  std::vector<ExactTwist> null_twists;
  /// The exact raw line matrix [B_i - A_i, A_i x B_i] (rows = legs), each entry converted
  /// to the nearest-below double (CGAL::to_double): exact where the rational is a double.
  Eigen::Matrix<double, 6, 6> raw_lines = Eigen::Matrix<double, 6, 6>::Zero();
};
ExactPoseResult classify_pose_exact(const HexapodGeometry& g, const RationalPose& pose);

}  // namespace asmc::singularity
