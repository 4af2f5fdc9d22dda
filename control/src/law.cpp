// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/law.hpp"

#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/control/controllers.hpp"

namespace asmc {

Eigen::MatrixXd compute_sigma_gradient(const VecN<double>& c) {
  const Eigen::Index n = c.size();
  Eigen::MatrixXd gradient(n, 2 * n);
  gradient << Eigen::MatrixXd(c.asDiagonal()), Eigen::MatrixXd::Identity(n, n);
  return gradient;
}

namespace law_check {
void size(const std::string& who, const char* what, const Eigen::VectorXd& v, int n) {
  if (v.size() != n)
    throw InputError(who, std::string(what) + " must have " + std::to_string(n) + " entries, got " +
                              std::to_string(v.size()));
}
void positive(const std::string& who, const char* what, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(who, std::string(what) + " must be > 0");
}
void fail(const std::string& who, const std::string& what) {
  throw InputError(who, what);
}
}  // namespace law_check

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

template class LawController<ConventionalSmcLaw>;
template class LawController<EquivalentAdaptiveSmcLaw>;
template class LawController<RegularizedSmcLaw>;
template class LawController<PidLaw>;
template class LawController<AdaptivePidLaw>;
template class LawController<LowpassDifferentiatorSmcLaw>;
template class LawController<ObserverSmcLaw>;

}  // namespace asmc
