// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Constructions (STYLE A.6): the Filippov weight (2.31) and sliding field (2.30), Utkin's
/// equivalent control (2.36) and field (2.35), on one surface or on the intersection of
/// several (codimension m > 1), with an explicit report when the weight is missing or
/// not unique.
///
/// Sliding set S (a bit mask over the surfaces) and pattern: surfaces in S have an unknown
/// weight lambda_j; the others keep the side given by `pattern`.
///  - Filippov, m = |S| = 1: lambda = grad h.f_1 / grad h.(f_1 - f_2) (2.31) in closed form,
///    field (1 - lambda) f_1 + lambda f_2.
///  - Filippov, m > 1 (documented selection, docs/filippov.md): the multilinear (bilinear for
///    m = 2) combination of the 2^m corner fields of Dieci and Lopez,
///    F(lambda) = sum_c prod_j (c_j ? lambda_j : 1 - lambda_j) f_c, with grad h_S . F = 0.
///    Filippov's set-valued convex hull has a whole family of tangent vectors there;
///    this selection may still have several solutions in [0,1]^m, which are reported.
///  - Utkin: f(x, u(lambda)) with u = (1-lambda) u^- + lambda u^+ per input (2.36), and
///    grad h_S . f = 0 solved for lambda: m = 1 by TOMS 748 on every sign change of a
///    scan of [0,1] (all roots counted); m > 1 by Newton from a grid of starts (exact
///    Jacobian from the system's d f / d lambda), solutions de-duplicated.
/// When f is affine in u the multilinear Filippov field and Utkin's coincide (tests).
#include <memory>
#include <string>
#include <vector>

#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

enum class Construction { Filippov, Utkin };
std::string to_string(Construction c);

enum class RootStatus {
  Unique,   ///< exactly one weight found in the hull
  None,     ///< no weight in the hull (or the equation is degenerate)
  Multiple  ///< several weights in the hull: the sliding vector is not unique
};
std::string to_string(RootStatus s);

/// (2.31): the weight of f_2 in the Filippov combination; `grad` need not be normalized
/// (the normalization of n cancels). Returns NaN when grad.(f_1 - f_2) = 0.
double compute_filippov_weight(const Vec& grad, const Vec& f1, const Vec& f2);

struct SlidingSolution {
  RootStatus status = RootStatus::None;
  Vec lambda;              ///< the selected weights, one per surface of S (in surface order)
  std::vector<Vec> roots;  ///< every weight found in [0,1]^m (find_all) or the selected one
  Vec field;               ///< the sliding field at the selected weight
  double residual = 0.0;   ///< |grad h_S . field|
};

struct SlidingOptions {
  bool find_all = true;        ///< search the whole hull and report every root
  const Vec* guess = nullptr;  ///< continuation: the root nearest this is selected
  /// with find_all = false, roots up to this far outside [0,1] are accepted (exit location)
  double extension = 0.5;
  double hull_tol = 1e-10;
};

/// The sliding field on the surfaces of `sliding` at (t, x), the others on the side of
/// `pattern`. Throws InputError for Utkin on a system without input form.
SlidingSolution compute_sliding(const DiscontinuousSystem& sys, Construction c, double t,
                                const Vec& x, unsigned pattern, unsigned sliding,
                                const SlidingOptions& opt = {});

/// Filippov's set of sliding vectors on the intersection of the surfaces of `sliding` (the
/// others on the side of `pattern`): F(t, x) = { sum_c w_c f_c : w >= 0, sum_c w_c = 1,
/// grad h_S . v + h_t = 0 } over the 2^m corner fields f_c. With 2^m weights and m + 1
/// equations the weights form a polytope (for m = 2 a segment or a point); its vertices are
/// found exactly (every basic solution of the equations, checked for w >= 0), and the set of
/// vectors is the convex hull of their images. Linear functions attain their extremes at
/// vertices, so `min` and `max` are the exact component ranges.
struct FilippovSet {
  bool empty = true;          ///< no vector of the hull is tangent (no sliding in Filippov's sense)
  int dimension = -1;         ///< affine dimension of the set of vectors: 0 = a unique vector
  Vec min, max;               ///< per component: the range of the sliding velocity
  std::vector<Vec> vertices;  ///< the extreme sliding vectors
};

/// compute_sliding with buffers kept across calls (the event-driven integrator solves the
/// weights of its mode at every right-hand-side call and witness sample): once the buffers
/// have the sizes of a mode, solving it again allocates nothing (Filippov's closed form and
/// Utkin's scalar roots on one surface, Newton on several) as long as the number of roots
/// found stays the same; a rank-deficient Newton step (complete orthogonal decomposition)
/// still allocates. The same arithmetic as compute_sliding.
class SlidingWorkspace {
 public:
  SlidingWorkspace();
  ~SlidingWorkspace();
  SlidingWorkspace(const SlidingWorkspace&) = delete;
  SlidingWorkspace& operator=(const SlidingWorkspace&) = delete;
  /// The solution, valid until the next call.
  const SlidingSolution& solve(const DiscontinuousSystem& sys, Construction c, double t,
                               const Vec& x, unsigned pattern, unsigned sliding,
                               const SlidingOptions& opt = {});

 private:
  struct Buffers;
  std::unique_ptr<Buffers> b_;
};

/// The Filippov set of the sliding mode (pattern, sliding) at (t, x), for 1 <= m <= 4
/// surfaces (2^m corner fields). Throws InputError for an empty sliding set or m > 4.
FilippovSet compute_filippov_set(const DiscontinuousSystem& sys, double t, const Vec& x,
                                 unsigned pattern, unsigned sliding);

/// The field of the mode (pattern, sliding) at (t, x): f_pattern if sliding = 0, else the
/// selected sliding field.
Vec compute_mode_field(const DiscontinuousSystem& sys, Construction c, double t, const Vec& x,
                       unsigned pattern, unsigned sliding, const SlidingOptions& opt = {});

}  // namespace asmc::filippov
