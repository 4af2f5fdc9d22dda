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
#include "asmc/singularity/grassmann.hpp"

namespace asmc::singularity {

/// A rational number as text: "3", "-7/4", "0.125" (decimal fractions are exact).
using RationalText = std::string;
using RationalPoint = std::array<RationalText, 3>;

/// A line through two rational points.
struct RationalSegment {
  RationalPoint a, b;
};

/// Exact classification of up to six lines (InputError for unparsable numbers or
/// coincident points): rank and every circuit with the seed's label.
GrassmannResult classify_lines_exact(const std::vector<RationalSegment>& lines);

/// A pose given exactly: rational position and a rational quaternion (w, x, y, z), not
/// necessarily of unit length; R = rotation of the quaternion (rational entries).
struct RationalPose {
  RationalPoint position;
  std::array<RationalText, 4> quaternion{"1", "0", "0", "0"};
};

/// Exact classification of the legs of geometry g (its doubles are exact rationals) at pose.
/// `det_sign` is the exact sign of det of the raw line matrix.
struct ExactPoseResult {
  GrassmannResult grassmann;
  int det_sign = 0;
};
ExactPoseResult classify_pose_exact(const HexapodGeometry& g, const RationalPose& pose);

}  // namespace asmc::singularity
