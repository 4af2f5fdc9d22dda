// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// Explicit instantiation of the tether models (STYLE A.2) and their initial states.
#define ASMC_TETHER_NO_EXTERN_TEMPLATE
#include "asmc/model/flexible_tether.hpp"

#include <cmath>
#include <vector>

namespace asmc {
#define ASMC_TETHER_INSTANTIATE(SCALAR)     \
  template class FlexibleTetherTpl<SCALAR>; \
  template class RigidTetherTpl<SCALAR>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_TETHER_INSTANTIATE)
#undef ASMC_TETHER_INSTANTIATE

Eigen::VectorXd flexible_tether_initial_state(const FlexibleTether& model,
                                              const Eigen::Vector4d& angles) {
  const auto& p = model.parameters();
  const int n = model.segments();
  const double l0 = model.rest_length();
  const double k = p.elastic_modulus * p.cross_section / l0;
  // Inertial rate of the rod's rotation: |e' + w0 z x e| = sqrt((theta' + w0)^2 cos^2 b + b'^2).
  const double rate = (p.omega_z + angles(2) + model.orbital_rate()) * std::cos(angles(1));
  const double spin = std::hypot(rate, angles(3));
  // Signed distances s_i of the nodes from the centre of mass along the rod, with each
  // segment stretched by the tension of the rigid spin: T_j = spin^2 sum_{i > j} m_i s_i.
  std::vector<double> length(std::size_t(n), l0), s(std::size_t(n) + 1);
  for (int iteration = 0; iteration < 200; ++iteration) {
    s[0] = 0;
    for (int j = 0; j < n; ++j) s[j + 1] = s[j] + length[j];
    double ms = 0, m = 0;
    for (int i = 0; i <= n; ++i) {
      ms += model.node_mass(i) * s[i];
      m += model.node_mass(i);
    }
    for (auto& si : s) si -= ms / m;
    double tail = 0, change = 0;
    for (int j = n - 1; j >= 0; --j) {
      tail += model.node_mass(j + 1) * s[j + 1];
      const double updated = l0 + spin * spin * tail / k;
      change = std::max(change, std::abs(updated - length[j]));
      length[j] = updated;
    }
    if (change <= 1e-15 * p.tether_length) break;
  }
  const double ca = std::cos(angles(0)), sa = std::sin(angles(0));
  const double cb = std::cos(angles(1)), sb = std::sin(angles(1));
  const Eigen::Vector3d e(cb * ca, cb * sa, sb);
  const double theta_dot = p.omega_z + angles(2);
  const Eigen::Vector3d e_dot = theta_dot * Eigen::Vector3d(-cb * sa, cb * ca, 0) +
                                angles(3) * Eigen::Vector3d(-sb * ca, -sb * sa, cb);
  Eigen::VectorXd x(model.size());
  for (int i = 0; i <= n; ++i) {
    x.segment<3>(6 * i) = s[i] * e;
    x.segment<3>(6 * i + 3) = s[i] * e_dot;
  }
  return x;
}

FlexibleTetherParameters with_rod_inertia(FlexibleTetherParameters p, double inertia) {
  if (!(inertia > 0) || !std::isfinite(inertia))
    throw InputError("inertia", "must be positive and finite, got " + std::to_string(inertia));
  const double current = FlexibleTether(p).rod_inertia();
  p.tether_length *= std::sqrt(inertia / current);  // I is proportional to l^2
  return p;
}

Eigen::Vector4d rigid_tether_initial_state(const FlexibleTether& model,
                                           const Eigen::Vector4d& angles) {
  return {angles(0), angles(1), model.parameters().omega_z + angles(2), angles(3)};
}

}  // namespace asmc
