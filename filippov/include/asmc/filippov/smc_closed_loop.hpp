// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The closed loop of a plant (2.1) given by its drift formulas under the conventional SMC
/// (2.4)/(2.6), as a discontinuous system with one switching input per surface
/// (docs/filippov.md, "A simulate scenario"):
///   q' = v,   v' = f + g u + xi,   u = -g^{-1} [k w + (f + C v if cancel_known)],
///   sigma_i = v_i + c_i (q_i - q*_i),   w_i in -Sign(sigma_i),
/// i.e. v' = -C v + k w + xi (f cancelled) or v' = f + k w + xi: g cancels exactly, so the
/// field is the plant's own formulas and no symbolic inverse is needed. `asmc compare` runs
/// it on a simulate scenario of a formula or linear plant.
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

struct SmcClosedLoopConfig {
  /// f_i, one formula per velocity, over q1..qn, v1..vn, t and the parameters.
  std::vector<std::string> drift;
  std::vector<std::pair<std::string, double>> parameters;
  Eigen::VectorXd c, x1_target;  ///< surface slopes (> 0) and the target position
  Eigen::VectorXd xi;            ///< the constant disturbance
  double k = 0;                  ///< the switching gain
  bool cancel_known = true;
};

/// The input-form system: states q1..qn, v1..vn; surfaces sigma_i; inputs w_i switching
/// with sigma_i between k (sigma_i < 0) and -k (sigma_i > 0). Numbers are written as their
/// shortest round-trip text. `where` of every formula is left empty.
FormulaSystemSpec smc_closed_loop(const SmcClosedLoopConfig& config);

/// The drift -K q - B v of the linear plant q'' = -K q - B v + G u, as n formulas.
std::vector<std::string> linear_drift(const Eigen::MatrixXd& stiffness,
                                      const Eigen::MatrixXd& damping);

}  // namespace asmc::filippov
