// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Disturbance models xi(x, t) of (2.1)/(4.4), each with its a-priori bound L
/// (||xi|| <= L), which verification needs as data.
///
/// - Sinusoid: xi_i = a sin(w s + phi_i), s = t or s = x1_i. The seed's 5.1.1 "f = sin(10x)"
///   is a = 1, w = 10 (docs/seed-errata.md says which argument we take and why).
/// - Constant: xi = c.
/// - BoundedRandom: piecewise constant on [k T, (k+1) T), each component uniform in
///   [-a, a], a pure function of (seed, component, k), so the RHS stays side-effect free.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <variant>

#include "asmc/model/affine_plant.hpp"

namespace asmc {

enum class SinusoidArgument { Time, Position };

struct SinusoidDisturbance {
  double amplitude = 1.0;
  double frequency = 10.0;  // rad per unit of the argument
  SinusoidArgument argument = SinusoidArgument::Time;
  Eigen::VectorXd phase;  // per component; empty means all zero

  template <class Scalar>
  VecN<Scalar> evaluate(const VecN<Scalar>& x1, const VecN<Scalar>&, const Scalar& t) const {
    using std::sin;
    VecN<Scalar> xi(x1.size());
    for (Eigen::Index i = 0; i < x1.size(); ++i) {
      const Scalar s = argument == SinusoidArgument::Time ? t : x1(i);
      const double ph = phase.size() > i ? phase(i) : 0.0;
      xi(i) = Scalar(amplitude) * sin(Scalar(frequency) * s + Scalar(ph));
    }
    return xi;
  }
  double bound(int dof) const { return std::abs(amplitude) * std::sqrt(double(dof)); }
};

struct ConstantDisturbance {
  Eigen::VectorXd value;

  template <class Scalar>
  VecN<Scalar> evaluate(const VecN<Scalar>& x1, const VecN<Scalar>&, const Scalar&) const {
    if (value.size() != x1.size()) throw std::invalid_argument("constant disturbance: size");
    return value.cast<Scalar>();
  }
  double bound(int) const { return value.norm(); }
};

struct BoundedRandomDisturbance {
  double amplitude = 1.0;
  double hold_period = 0.01;  // T
  std::uint64_t seed = 1;

  /// Uniform in [-1, 1] from a SplitMix64 hash of (seed, component, interval index).
  static double unit_noise(std::uint64_t seed, std::uint64_t i, std::int64_t k) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + i * 0xBF58476D1CE4E5B9ull +
                      static_cast<std::uint64_t>(k) * 0x94D049BB133111EBull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return 2.0 * (static_cast<double>(z >> 11) * 0x1.0p-53) - 1.0;
  }
  VecN<double> evaluate(const VecN<double>& x1, const VecN<double>&, double t) const {
    const auto k = static_cast<std::int64_t>(std::floor(t / hold_period));
    VecN<double> xi(x1.size());
    for (Eigen::Index i = 0; i < x1.size(); ++i)
      xi(i) = amplitude * unit_noise(seed, static_cast<std::uint64_t>(i), k);
    return xi;
  }
  double bound(int dof) const { return std::abs(amplitude) * std::sqrt(double(dof)); }
};

struct NoDisturbance {
  template <class Scalar>
  VecN<Scalar> evaluate(const VecN<Scalar>& x1, const VecN<Scalar>&, const Scalar&) const {
    return VecN<Scalar>::Zero(x1.size());
  }
  double bound(int) const { return 0.0; }
};

/// The disturbance of a double-valued simulation, chosen by the scenario.
using Disturbance =
    std::variant<NoDisturbance, SinusoidDisturbance, ConstantDisturbance, BoundedRandomDisturbance>;

inline VecN<double> evaluate(const Disturbance& d, const VecN<double>& x1, const VecN<double>& x2,
                             double t) {
  return std::visit([&](const auto& m) { return VecN<double>(m.evaluate(x1, x2, t)); }, d);
}
inline double bound(const Disturbance& d, int dof) {
  return std::visit([&](const auto& m) { return m.bound(dof); }, d);
}

}  // namespace asmc
