// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Epsilon policies for the regularized SMC (2.23), driven by the analyser (SPEC 2, 5).
/// A policy is a callable eps(x1, g, t) with the signature of asmc::EpsilonPolicy
/// (control/regularized_smc.hpp); singularity/ does not depend on control/, the simulator
/// wires them together.
///
/// `sigma_min_epsilon`: with s = sigma_min(W(x1)) of the unit-consistent line matrix,
///   eps = eps_min                                          if s >= threshold,
///   eps = eps_min + (eps_max - eps_min) (1 - s / threshold)^2   otherwise,
/// so the regularization is off (eps_min) away from singular poses and grows smoothly
/// (C^1 at the threshold) as the pose approaches one.
/// `gram_epsilon`: the same law driven by the smallest singular value of g itself (which
/// also sees orientation-coordinate singularities).
#include <functional>

#include "asmc/model/hexapod.hpp"

namespace asmc::singularity {

using EpsilonPolicyFn =
    std::function<double(const VecN<double>& x1, const MatN<double>& g, double t)>;

struct EpsilonLaw {
  double threshold = 0.05;  ///< sigma_min below which eps grows (> 0)
  double eps_min = 1e-4;    ///< >= 0
  double eps_max = 0.1;     ///< >= eps_min
  /// InputError(where + ".key") for bad values.
  void validate(const std::string& where) const;
  double operator()(double sigma) const;
};

/// eps driven by the line matrix of hexapod `h` (length L: the geometry's by default).
EpsilonPolicyFn sigma_min_epsilon(const Hexapod& h, double length, const EpsilonLaw& law);
/// eps driven by the smallest singular value of g (any plant).
EpsilonPolicyFn gram_epsilon(const EpsilonLaw& law);

}  // namespace asmc::singularity
