// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Interval certificates that a box of poses is free of mechanism singularities (SPEC 5,
/// in the spirit of Merlet's ALIAS), by branch-and-bound with asmc::Interval (SPEC 6).
///
/// Box test (sound): W(box) is an interval enclosure of the unit-consistent line matrix
/// over the box (HexapodTpl<Interval>); with C = W(centre)^-1 (any real matrix would do),
/// if || I - C W(box) ||_inf < 1 (upper bounds), every matrix in W(box) is nonsingular, so
/// det W != 0 on the whole box. Failing that, the mean-value test: a positive lower bound of
/// sigma_min(W) over the box from the mean-value form W(c) + sum_k dW/dq_k(box) (q_k - c_k)
/// (AutoDiff over intervals) intersected with the natural form (singular_value_bound.hpp);
/// it certifies boxes far larger than the natural form can (dependency overestimation grows
/// with the box, the mean-value form's error only quadratically). Otherwise the box is
/// bisected along the coordinate k with the largest w_k ||C dW/dq_k(c)||_inf (w_k: the box
/// width): each coordinate weighed by its own effect on W, whatever L or the units.
///
/// Refutation: det W is continuous, so a sign change of det between the box centre and
/// any sub-box centre proves a singular pose on the segment between them (inside the box);
/// it is located by Boost.Math TOMS 748 and returned.
///
/// Only the line matrix is certified: orientation-coordinate singularities (det E = 0)
/// are reported separately (they are a matter of coordinates, not of the mechanism).
#include <optional>
#include <string>

#include "asmc/singularity/analyser.hpp"

namespace asmc::singularity {

struct CertifySpec {
  VecN<double> lower = VecN<double>::Zero(6), upper = VecN<double>::Zero(6);
  double length = 0;            ///< L [m] (<= 0: the geometry's)
  long long max_boxes = 20000;  ///< budget of box evaluations
  double min_width = 1e-6;      ///< boxes with every side below this (m, rad) are left undecided
};

struct CertifyResult {
  std::string outcome;  ///< "certified", "singular" or "undecided"
  double certified_fraction = 0, undecided_fraction = 0;  ///< of the box volume
  long long boxes = 0;                                    ///< boxes evaluated
  long long certified_boxes = 0;
  std::optional<VecN<double>> singular_pose;  ///< a pose inside the box with det W = 0
  double singular_det = 0;                    ///< det W there (double), ~ 0
  /// Whether the orientation-coordinate rate map is (possibly) singular in the box.
  bool coordinates_possibly_singular = false;
  double length = 0;
};

/// Certifies box [lower, upper] of poses of `h` (InputError(where + ".key") for bad boxes).
CertifyResult certify_box(const Hexapod& h, double geometry_length, const CertifySpec& spec,
                          const std::string& where);

}  // namespace asmc::singularity
