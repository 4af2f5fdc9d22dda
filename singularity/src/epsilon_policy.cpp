// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/epsilon_policy.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/singularity/analyser.hpp"

namespace asmc::singularity {

void EpsilonLaw::validate(const std::string& where) const {
  if (!(std::isfinite(threshold) && threshold > 0))
    throw InputError(where + ".threshold", "must be positive");
  if (!(std::isfinite(eps_min) && eps_min >= 0))
    throw InputError(where + ".eps_min", "must be non-negative");
  if (!(std::isfinite(eps_max) && eps_max >= eps_min))
    throw InputError(where + ".eps_max", "must be >= eps_min");
}

double EpsilonLaw::operator()(double sigma) const {
  if (!(sigma < threshold)) return eps_min;
  const double r = 1.0 - std::max(sigma, 0.0) / threshold;
  return eps_min + (eps_max - eps_min) * r * r;
}

EpsilonPolicyFn sigma_min_epsilon(const Hexapod& h, double length, const EpsilonLaw& law) {
  law.validate("epsilon");
  return [h, length, law](const VecN<double>& x1, const MatN<double>&, double) {
    return law(analyse_fast(h, x1, length).sigma_min);
  };
}

EpsilonPolicyFn gram_epsilon(const EpsilonLaw& law) {
  law.validate("epsilon");
  return [law](const VecN<double>&, const MatN<double>& g, double) {
    Eigen::JacobiSVD<MatN<double>> svd(g);
    return law(svd.singularValues()(svd.singularValues().size() - 1));
  };
}

}  // namespace asmc::singularity
