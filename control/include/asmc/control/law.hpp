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
#include <concepts>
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

/// Whether g^{-1} v is v divided through g's diagonal, exactly what PartialPivLU computes:
/// g is square with every off-diagonal entry exactly 0 (`exactly_zero`: in double, an
/// interval [0, 0], an AutoDiff over intervals of value [0, 0] with zero derivatives) and, in
/// the verifier's scalars, every diagonal entry certainly non-zero (LU then pivots on the
/// diagonal and eliminates nothing). Scalars without `exactly_zero` always go through LU.
template <class Scalar>
bool divides_through_diagonal(const MatN<Scalar>& g) {
  if constexpr (!requires(const Scalar& x) {
                  { exactly_zero(x) } -> std::convertible_to<bool>;
                }) {
    return false;
  } else {
    if (g.rows() != g.cols()) return false;
    for (Eigen::Index j = 0; j < g.cols(); ++j)
      for (Eigen::Index i = 0; i < g.rows(); ++i) {
        const Scalar& x = g(i, j);
        const bool pivot_ok = std::is_same_v<Scalar, double> || certainly(is_positive(x)) ||
                              certainly(is_negative(x));
        if (i != j ? !exactly_zero(x) : !pivot_ok) return false;
      }
    return true;
  }
}

/// g^{-1} v, the solve of every law that inverts the input matrix. A diagonal g (the TSS's
/// D^{-1}, a diagonal linear plant, every plant of one degree of freedom with g away from 0:
/// `divides_through_diagonal`) is divided through, in every scalar, with no LU factorization
/// and no copy of g per call (issue 17); otherwise PartialPivLU.
template <class Scalar>
VecN<Scalar> solve_input_matrix(const MatN<Scalar>& g, const VecN<Scalar>& v) {
  if (divides_through_diagonal(g)) {
    VecN<Scalar> x = v;
    // LU's back substitution; the pivot is copied because AutoDiff's division may resize
    // a constant operand's empty derivatives in place (g stays untouched, as under LU)
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) /= Scalar(g(i, i));
    return x;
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
