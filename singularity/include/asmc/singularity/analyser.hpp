// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The singularity analyser of the hexapod (SPEC 5, seed appendix C, section 2.4).
///
/// Two different things make the input matrix G of (4.9) lose rank (docs/singularity.md):
///  - a **mechanism singularity**: the line matrix W of the legs drops rank; the platform
///    then has a twist with l' = 0 for every leg (the null twist), whatever coordinates
///    describe its orientation;
///  - an **orientation-coordinate singularity**: the rate map E(phi) (w = E phi') of the
///    orientation coordinates drops rank (z-x-z: phi2 = 0 or pi; x-y-z: phi2 = +-pi/2).
/// G = M^-1 L^T with L = W_pose E-blocks, so det G = 0 iff det W = 0 or det E = 0. The
/// analyser reports both, separately.
#include <Eigen/Dense>
#include <string>

#include "asmc/model/hexapod.hpp"
#include "asmc/singularity/plucker.hpp"

namespace asmc::singularity {

/// Options of the numeric analyser.
struct AnalyserOptions {
  /// Characteristic length L [m] dividing the moments (<= 0: the geometry's
  /// characteristic_length(), the mean platform-joint radius).
  double length = 0;
  /// Rank tolerance: a singular value s_k counts when s_k > rank_tolerance * s_max.
  double rank_tolerance = 1e-9;
  /// |det E| below this: the orientation coordinates are singular.
  double rate_map_tolerance = 1e-9;
};

/// A twist of the platform: angular velocity w and the velocity v_O of the body point at
/// the base origin. Axis: the line through `point` along `direction`; pitch h = w.v / |w|^2
/// (infinite for a pure translation, reported with `translation = true`).
struct Twist {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  bool translation = false;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // closest axis point to O
  double pitch = 0;                                     // m/rad (0 for translations)
};

/// Builds the twist (v_O, w): axis, pitch (`scale`: the twist is normalized to unit length
/// of (v_O, L w) before; any scale gives the same axis and pitch).
Twist make_twist(const Eigen::Vector3d& w, const Eigen::Vector3d& v);

/// What the analyser finds at one pose.
struct PoseAnalysis {
  Mat6<double> lines;                 ///< unit-consistent line matrix W, rows [n_i, m_i / L]
  double length = 0;                  ///< L used [m]
  double det = 0;                     ///< det W (dimensionless)
  double det_raw = 0;                 ///< det of the raw Plücker matrix [B-A, A x B] [m^9]
  Vec6<double> singular_values;       ///< of W, decreasing
  double sigma_min = 0;               ///< smallest singular value of W
  double condition = 0;               ///< s_max / s_min of W (inf when s_min = 0)
  int rank = 6;                       ///< singular values > rank_tolerance * s_max
  Twist null_twist;                   ///< right singular vector of s_min, as a twist
  double rate_map_det = 0;            ///< det E(phi) of the orientation coordinates
  bool mechanism_singular = false;    ///< rank < 6
  bool coordinates_singular = false;  ///< |det E| <= rate_map_tolerance
};

/// Analyses pose q of hexapod h (geometry length: `geometry_length` when options.length <=
/// 0).
PoseAnalysis analyse_pose(const Hexapod& h, const VecN<double>& q, double geometry_length,
                          const AnalyserOptions& options = {});

/// The line-matrix part of analyse_pose for any six lines, given as the rows [n, m / L] of a
/// unit-consistent line matrix W (n unit direction, m moment about O, L = `length`): det,
/// singular values, condition, rank and null twist. det_raw and rate_map_det are left 0
/// (`asmc singularity classify` of raw lines).
PoseAnalysis analyse_lines(const Mat6<double>& W, double length,
                           const AnalyserOptions& options = {});

/// The unit-consistent line matrix of six raw Plücker lines [p, q] (q the moment about O,
/// p != 0): rows [p / |p|, q / (|p| L)], as analyse_lines takes them.
Mat6<double> unit_consistent_lines(const std::vector<Vec6<double>>& plucker, double length);

/// "mechanism", "orientation coordinates", "both" or "regular".
std::string singularity_kind(const PoseAnalysis& a);

/// det W, the smallest and largest singular values of W and det E: the map's inner loop.
struct FastAnalysis {
  double det, sigma_min, sigma_max, rate_map_det;
};

/// Counters of analyse_fast over a run of poses (a map row). The kernel itself carries no
/// state from one pose to the next: every pose gets the same answer in any order.
struct FastWorkspace {
  long fallbacks = 0;  ///< poses handed to JacobiSVD (ill-conditioned or not converged)
  long qr_solves = 0;  ///< poses whose extremes were not certified (Eigen's QR)
};

/// The fast kernel on a given unit-consistent line matrix W (no allocation). sigma_min and
/// sigma_max from the extreme eigenvalues of W^T W (extreme_eigenvalues; Eigen's
/// SelfAdjointEigenSolver when those are not certified); when sigma_min / sigma_max <
/// fast_gram_ratio (W^T W squares the condition number) or the solver does not converge,
/// from JacobiSVD of W.
/// det W from its LU factorization. Agrees with JacobiSVD to ~1e-9 relative (tested).
/// rate_map_det is left 0.
FastAnalysis analyse_fast_lines(const Mat6<double>& W, FastWorkspace& ws);

/// det W by Gaussian elimination with partial pivoting, written out for 6x6: the operations of
/// Eigen's PartialPivLU (the first largest |pivot|, whole rows swapped, the column below divided
/// by the pivot, the rank-1 update of the rest) and of its determinant (the permutation's sign
/// times the pivots' product as (u0 (u1 u2)) (u3 (u4 u5))), so the same double as
/// W.partialPivLu().determinant() (tested bit for bit) without its permutation and norm.
double lu_determinant(const Mat6<double>& W);

/// Below this sigma_min / sigma_max the fast kernel uses JacobiSVD.
inline constexpr double fast_gram_ratio = 1e-3;

/// analyse_fast_lines at pose q, with the rate-map determinant; the overload without a
/// workspace discards the counters.
FastAnalysis analyse_fast(const Hexapod& h, const VecN<double>& q, double length,
                          FastWorkspace& ws);
FastAnalysis analyse_fast(const Hexapod& h, const VecN<double>& q, double length);

/// Distance to the nearest singular pose along a direction: the smallest t in (0, t_max]
/// with det W(q + t d) = 0, located by Boost.Math TOMS 748 on a sign change found by
/// stepping `steps` samples; negative when none is found.
double distance_to_singularity(const Hexapod& h, const VecN<double>& q, const VecN<double>& d,
                               double length, double t_max, int steps = 200);

}  // namespace asmc::singularity
