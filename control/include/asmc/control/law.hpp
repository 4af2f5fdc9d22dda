// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What every control law of this module shares (SPEC 2, "One law, one source"): the point
/// at which a law is evaluated, the discretization choice of sampled mode, and the small
/// double-only helpers that check a law's parameters.
///
/// A law is one struct template `...LawTpl<Scalar>`: its parameters (in Scalar, so the
/// interval verifier can make any of them a variable) and member functions
///   sigma(p)                the surfaces the law switches on,
///   switching(p)            the value that replaces Sign(sigma) in continuous time,
///   evaluate(p, s, u, dz)   u and the rate of the internal state z for a switching value s,
/// evaluated at a `LawPoint` p that carries the drift f and input matrix g of the plant
/// where the law reads them (`plant_arguments`). The double controller that the simulator
/// runs is `LawController<Law>` (law_controller.hpp): the same member functions, nothing
/// re-derived. The verifier (lyapunov/) instantiates the same structs with Interval and
/// AutoDiff.
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "asmc/model/affine_plant.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// Internal states z and recorded signals: up to 4n = 24 entries (n <= 6, beyond VecN (6)
/// and VecX (12)), on the stack like VecN so the closed loop allocates nothing per call.
inline constexpr int kMaxLawEntries = 24;
template <class Scalar>
using VecZ = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLawEntries, 1>;

/// How sampled mode treats the switching term (switching.hpp).
enum class Discretization { Explicit, Implicit };

/// Where a law is evaluated: the measured plant state (x1, x2) (observer laws read only x1),
/// the internal state z, the time t, and the plant's f and g at `plant_arguments` of the law
/// (f is empty when the law does not need it, g when it does not need g).
template <class Scalar>
struct LawPoint {
  VecN<Scalar> x1, x2;
  VecZ<Scalar> z;
  Scalar t = Scalar(0);
  VecN<Scalar> f;
  MatN<Scalar> g;
};

/// The plant arguments at which f(x1, x2, t) and g(x1, t) are read.
template <class Scalar>
struct PlantArguments {
  VecN<Scalar> x1, x2;
};

/// The law's inputs at (x1, x2, z, t) with f and g of `plant` (a Plant, or any
/// SecondOrderAffinePlant in the scalar of the law) read once, at the law's
/// `plant_arguments`, and only where the law needs them. The double controller and the
/// verifier both build their points here.
template <class Law, class PlantModel, class Scalar>
LawPoint<Scalar> make_law_point(const Law& law, const PlantModel& plant, VecN<Scalar> x1,
                                VecN<Scalar> x2, VecZ<Scalar> z, const Scalar& t) {
  LawPoint<Scalar> p{std::move(x1), std::move(x2), std::move(z), t, {}, {}};
  const PlantArguments<Scalar> a = law.plant_arguments(p);
  if (law.needs_drift()) p.f = plant.drift(a.x1, a.x2, t);
  if (law.needs_input_matrix()) p.g = plant.input_matrix(a.x1, t);
  return p;
}

/// g^{-1} v, the solve of every law that inverts the input matrix. In double a diagonal g
/// (every off-diagonal entry exactly 0, as the TSS's D^{-1} and a diagonal linear plant) is
/// divided through, with no LU factorization per call (issue 17); otherwise, and in the
/// verifier's scalars, PartialPivLU.
template <class Scalar>
VecN<Scalar> solve_input_matrix(const MatN<Scalar>& g, const VecN<Scalar>& v) {
  if constexpr (std::is_same_v<Scalar, double>) {
    const MatN<double> off = g - MatN<double>(g.diagonal().asDiagonal());
    if (g.rows() == g.cols() && (off.array() == 0.0).all()) return v.cwiseQuotient(g.diagonal());
  }
  return g.partialPivLu().solve(v);
}

/// d sigma / d x = [C, I] (n x 2n) of the surface sigma = x2 + C (x1 - x1*) of (2.2).
Eigen::MatrixXd compute_sigma_gradient(const VecN<double>& c);

namespace law_check {
/// InputError(who, "<what> must have n entries, got m") unless v.size() == n.
void size(const std::string& who, const char* what, const Eigen::VectorXd& v, int n);
/// InputError(who, "<what> must be > 0") unless 0 < v < infinity.
void positive(const std::string& who, const char* what, double v);
/// InputError(who, what).
[[noreturn]] void fail(const std::string& who, const std::string& what);
}  // namespace law_check

/// a followed by b.
std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b);

}  // namespace asmc
