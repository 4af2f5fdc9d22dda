// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Grassmann classification of dependent line sets (seed appendix C.2), with the seed's
/// labels. A set of n + 1 lines spanning a variety of dimension n is a *circuit* (every
/// proper subset independent); its label names the geometric condition:
///
///   1   two coincident lines                       (n = 1)
///   2   a planar pencil: coplanar, one common point (n = 2)
///   3d  coplanar, not a pencil       3c  one common point (possibly at infinity), not coplanar
///   3b  two planar pencils with a common line       3a  a regulus (pairwise skew)
///   4d  degenerate congruence: lines in a plane or through a point of it (meet two
///       intersecting lines)          4c  parabolic congruence
///   4b  hyperbolic congruence: all meet two skew lines
///   4a  elliptic congruence
///   5b  singular linear complex: all meet one line (c.c_bar = 0)
///   5a  general linear complex
///
/// Numeric mode: tolerances on the unit-consistent lines (moments divided by L). Exact mode
/// (grassmann_exact.hpp): rational poses decided with CGAL exact predicates.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "asmc/singularity/plucker.hpp"

namespace asmc::singularity {

struct Circuit {
  std::vector<int> lines;  ///< 0-based indices of the dependent lines
  int rank = 0;            ///< dimension of the variety they span (= size - 1)
  std::string label;       ///< "1", "2", "3a".."3d", "4a".."4d", "5a", "5b"
  std::string condition;   ///< the geometric condition in words
};

struct GrassmannResult {
  int rank = 0;                   ///< rank of the whole set
  std::vector<Circuit> circuits;  ///< every minimal dependent subset
};

struct GrassmannOptions {
  /// Characteristic length L [m] dividing the moments (> 0).
  double length = 1.0;
  /// Relative tolerance for rank (s_min / s_max of a subset) and for the incidence tests
  /// (reciprocal products and determinants of unit vectors).
  double tolerance = 1e-7;
};

/// Classifies lines given by Plücker vectors [p, q] (normalized or not; q = OM1 x OM2 in
/// metres times |p|). Every circuit gets its label.
GrassmannResult classify_lines(const std::vector<Vec6<double>>& lines,
                               const GrassmannOptions& options = {});

/// The label of one circuit (lines already known to be a circuit of `rank` = size - 1).
std::string label_circuit(const std::vector<Vec6<double>>& circuit, const GrassmannOptions& o);

/// Words for a label ("3c" -> "lines through one point, not coplanar").
std::string describe_label(const std::string& label);

}  // namespace asmc::singularity
