// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/filippov/constructions.hpp"

#include <bit>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>

#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/filippov/predicates.hpp"

namespace asmc::filippov {

std::string to_string(SurfaceRegion r) {
  switch (r) {
    case SurfaceRegion::CrossingToPlus:
      return "crossing_to_plus";
    case SurfaceRegion::CrossingToMinus:
      return "crossing_to_minus";
    case SurfaceRegion::AttractingSliding:
      return "attracting_sliding";
    case SurfaceRegion::RepellingSliding:
      return "repelling_sliding";
    case SurfaceRegion::Tangent:
      return "tangent";
  }
  return "?";
}

std::string to_string(Construction c) {
  return c == Construction::Filippov ? "filippov" : "utkin";
}

std::string to_string(RootStatus s) {
  switch (s) {
    case RootStatus::Unique:
      return "unique";
    case RootStatus::None:
      return "none";
    case RootStatus::Multiple:
      return "multiple";
  }
  return "?";
}

double compute_filippov_weight(const Vec& grad, const Vec& f1, const Vec& f2) {
  const double den = grad.dot(f1 - f2);
  if (den == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return grad.dot(f1) / den;
}

namespace {

/// The residual r(lambda) = G_S F(lambda) and its Jacobian for one construction. reset()
/// sets it up for another point or mode in the buffers it already has.
class SlidingEquation {
 public:
  SlidingEquation() = default;
  SlidingEquation(const DiscontinuousSystem& sys, Construction c, double t, const Vec& x,
                  unsigned pattern, unsigned sliding) {
    reset(sys, c, t, x, pattern, sliding);
  }
  void reset(const DiscontinuousSystem& sys, Construction c, double t, const Vec& x,
             unsigned pattern, unsigned sliding) {
    sys_ = &sys, c_ = c, t_ = t, x_ = &x, pattern_ = pattern;
    k_ = sys.surface_count();
    idx_.clear();
    for (int j = 0; j < k_; ++j)
      if ((sliding >> j) & 1u) idx_.push_back(j);
    m_ = static_cast<int>(idx_.size());
    sys.surface_gradients(t, x, G_);
    sys.surface_rates(t, x, ht_);
    GS_.resize(m_, sys.dimension());
    htS_.resize(m_);
    for (int a = 0; a < m_; ++a) {
      GS_.row(a) = G_.row(idx_[a]);
      htS_(a) = ht_(idx_[a]);
    }
    if (c == Construction::Utkin && !sys.has_inputs())
      throw InputError("", "Utkin's construction (2.35) needs a system with inputs f(x, u)");
    // Filippov keeps the corner fields; Utkin needs them for the scale only
    corners_.resize(c == Construction::Filippov ? std::size_t{1} << m_ : 1);
    scale_ = 0.0;
    for (unsigned cidx = 0; cidx < (1u << m_); ++cidx) {
      Vec& f = corners_[c == Construction::Filippov ? cidx : 0];
      sys.field(t, x, corner_pattern(cidx), f);
      normal_.noalias() = GS_ * f;
      normal_ += htS_;
      scale_ = std::max(scale_, normal_.cwiseAbs().maxCoeff());
    }
  }
  int m() const { return m_; }
  double scale() const { return scale_; }
  const Mat& GS() const { return GS_; }
  /// h_t of the sliding surfaces (0 unless they move).
  const Vec& htS() const { return htS_; }
  const std::vector<int>& idx() const { return idx_; }
  /// The 2^m corner fields (Filippov construction only).
  const std::vector<Vec>& corners() const { return corners_; }

  unsigned corner_pattern(unsigned cidx) const {
    unsigned p = pattern_;
    for (int a = 0; a < m_; ++a) {
      const unsigned bit = 1u << idx_[a];
      p = ((cidx >> a) & 1u) ? (p | bit) : (p & ~bit);
    }
    return p;
  }
  /// F = F(lambda) and, if J, dF/dlambda (n x m).
  void field(const Vec& lambda, Vec& F, Mat* J) {
    const int n = sys_->dimension();
    if (c_ == Construction::Filippov) {
      F.setZero(n);
      if (J) J->setZero(n, m_);
      for (unsigned cidx = 0; cidx < corners_.size(); ++cidx) {
        double w = 1.0;
        for (int a = 0; a < m_; ++a) w *= ((cidx >> a) & 1u) ? lambda(a) : 1.0 - lambda(a);
        F += w * corners_[cidx];
        if (J)
          for (int b = 0; b < m_; ++b) {
            double wb = 1.0;
            for (int a = 0; a < m_; ++a)
              if (a != b) wb *= ((cidx >> a) & 1u) ? lambda(a) : 1.0 - lambda(a);
            J->col(b) += (((cidx >> b) & 1u) ? wb : -wb) * corners_[cidx];
          }
      }
      return;
    }
    full_.resize(k_);
    for (int j = 0; j < k_; ++j) full_(j) = ((pattern_ >> j) & 1u) ? 1.0 : 0.0;
    for (int a = 0; a < m_; ++a) full_(idx_[a]) = lambda(a);
    sys_->blended_field(t_, *x_, full_, F, J ? &dfdl_ : nullptr);
    if (J) {
      J->resize(n, m_);
      for (int a = 0; a < m_; ++a) J->col(a) = dfdl_.col(idx_[a]);
    }
  }
  /// r = G_S F(lambda) + h_t and, if Jr, its Jacobian.
  void residual(const Vec& lambda, Vec& r, Mat* Jr) {
    field(lambda, F_, Jr ? &J_ : nullptr);
    if (Jr) Jr->noalias() = GS_ * J_;
    r.noalias() = GS_ * F_;
    r += htS_;
  }

 private:
  const DiscontinuousSystem* sys_ = nullptr;
  Construction c_ = Construction::Filippov;
  double t_ = 0.0;
  const Vec* x_ = nullptr;
  unsigned pattern_ = 0;
  int k_ = 0, m_ = 0;
  std::vector<int> idx_;
  Mat G_, GS_, J_, dfdl_;
  Vec ht_, htS_, normal_, full_, F_;
  std::vector<Vec> corners_;
  double scale_ = 0.0;
};

/// Every root of a scalar function on [a, b] (into `roots`): scan, then TOMS 748 on each
/// sign change.
template <class F>
void scalar_roots(F&& phi, double a, double b, int pieces, std::vector<double>& roots) {
  roots.clear();
  double x0 = a, f0 = phi(a);
  if (f0 == 0.0) roots.push_back(a);
  for (int i = 1; i <= pieces; ++i) {
    const double x1 = a + (b - a) * i / pieces, f1 = phi(x1);
    if (f1 == 0.0) {
      roots.push_back(x1);
    } else if (f0 != 0.0 && std::signbit(f0) != std::signbit(f1)) {
      boost::uintmax_t iters = 200;
      auto r = boost::math::tools::toms748_solve(
          phi, x0, x1, f0, f1, boost::math::tools::eps_tolerance<double>(52), iters);
      roots.push_back(0.5 * (r.first + r.second));
    }
    x0 = x1;
    f0 = f1;
  }
}

bool in_box(const Vec& l, double tol) {
  for (int a = 0; a < l.size(); ++a)
    if (!is_in_hull(l(a), tol)) return false;
  return true;
}

/// Newton's buffers, kept across calls by a SlidingWorkspace. The LU solve's right-hand side
/// has a compile-time maximum size (k <= 16 surfaces), so the solve's temporary stays on the
/// stack.
struct NewtonBuffers {
  Vec r, step, l;
  Mat J;
  Eigen::FullPivLU<Mat> lu;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1> rhs;
};

/// Newton's iteration on the sliding residual from l (in place); true when it converged.
bool newton_solve(SlidingEquation& eq, NewtonBuffers& nb, Vec& l, double tol) {
  for (int it = 0; it < 50; ++it) {
    eq.residual(l, nb.r, &nb.J);
    if (nb.r.cwiseAbs().maxCoeff() <= tol) return true;
    // a rank-deficient Jacobian (a curve of weights with the same residual, e.g. where a
    // surface's normal velocity vanishes for every weight): the minimum-norm step
    nb.lu.compute(nb.J);
    if (!nb.lu.isInvertible()) {
      nb.step = nb.J.completeOrthogonalDecomposition().solve(nb.r);
    } else if (nb.r.size() <= nb.rhs.MaxRowsAtCompileTime) {
      nb.rhs = nb.r;
      nb.step = nb.lu.solve(nb.rhs);
    } else {
      nb.step = nb.lu.solve(nb.r);
    }
    l -= nb.step;
    if (!l.allFinite() || l.cwiseAbs().maxCoeff() > 10.0) return false;
    if (nb.step.cwiseAbs().maxCoeff() < 1e-15) {
      eq.residual(l, nb.r, nullptr);
      return nb.r.cwiseAbs().maxCoeff() <= 1e3 * tol;
    }
  }
  return false;
}

/// The candidate nearest the guess among pool[0, n), else the first.
std::size_t nearest_to_guess(const Vec* pool, std::size_t n, const SlidingOptions& opt, int m) {
  std::size_t best = 0;
  if (!opt.guess || opt.guess->size() != m) return best;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (pool[i] - *opt.guess).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

}  // namespace

/// The buffers of a SlidingWorkspace: the equation, the solution and the candidates (the
/// first `ncands` of `cands`; the vector only grows, so its Vecs keep their storage).
struct SlidingWorkspace::Buffers {
  SlidingEquation eq;
  SlidingSolution sol;
  std::vector<Vec> cands;
  std::size_t ncands = 0;
  std::vector<double> scalar;
  Vec g, f1, f2, l, r;
  NewtonBuffers nb;
  Vec& add_candidate() {
    if (ncands == cands.size()) cands.emplace_back();
    return cands[ncands++];
  }
  void candidates(Construction c, const SlidingOptions& opt, double lo, double hi);
  void newton_candidates(const SlidingOptions& opt, double lo, double hi);
  void select(const SlidingOptions& opt);
};

/// The candidate weights of the mode eq was reset to, in [lo, hi] (within hull_tol).
void SlidingWorkspace::Buffers::candidates(Construction c, const SlidingOptions& opt, double lo,
                                           double hi) {
  ncands = 0;
  if (c == Construction::Filippov && eq.m() == 1) {
    // (2.31) in closed form: the residual is affine in lambda; a moving surface adds h_t to
    // both normal velocities
    g = eq.GS().row(0).transpose();
    l.setZero(1);
    eq.field(l, f1, nullptr);
    l.setOnes(1);
    eq.field(l, f2, nullptr);
    const double ht = eq.htS()(0), den = g.dot(f1 - f2);
    const double w = den == 0.0 ? std::numeric_limits<double>::quiet_NaN() : (g.dot(f1) + ht) / den;
    if (std::isfinite(w) && w >= lo - opt.hull_tol && w <= hi + opt.hull_tol)
      add_candidate().setConstant(1, w);
  } else if (eq.m() == 1) {
    auto phi = [&](double x) {
      l.setConstant(1, x);
      eq.residual(l, r, nullptr);
      return r(0);
    };
    scalar_roots(phi, lo, hi, opt.find_all ? 32 : 16, scalar);
    for (double x : scalar) add_candidate().setConstant(1, x);
  } else {
    newton_candidates(opt, lo, hi);
  }
}

/// Newton from the guess and, with find_all or without a guess, from a grid of starts, exact
/// Jacobian: the distinct weights in [lo, hi] (within hull_tol) whose residual vanishes, for
/// m >= 2 sliding surfaces.
void SlidingWorkspace::Buffers::newton_candidates(const SlidingOptions& opt, double lo, double hi) {
  const int m = eq.m();
  const bool guess = opt.guess && opt.guess->size() == m;
  int total = 1;
  for (int a = 0; a < m; ++a) total *= 3;
  const int grid = opt.find_all || !guess ? total : 0;
  const double g[3] = {0.15, 0.5, 0.85};
  const double tol = 1e-13 * (1.0 + eq.scale());
  for (int s = guess ? -1 : 0; s < grid; ++s) {
    if (s < 0) {
      nb.l = *opt.guess;
    } else {
      nb.l.resize(m);
      for (int a = 0, q = s; a < m; ++a, q /= 3) nb.l(a) = g[q % 3];
    }
    if (!newton_solve(eq, nb, nb.l, tol)) continue;
    bool inside = true;
    for (int a = 0; a < m; ++a)
      inside = inside && nb.l(a) >= lo - opt.hull_tol && nb.l(a) <= hi + opt.hull_tol;
    if (!inside) continue;
    bool dup = false;
    for (std::size_t i = 0; i < ncands; ++i)
      dup = dup || (cands[i] - nb.l).cwiseAbs().maxCoeff() < 1e-8;
    if (!dup) add_candidate() = nb.l;
  }
}

/// The roots in the hull, the status and the selected weight with its field.
void SlidingWorkspace::Buffers::select(const SlidingOptions& opt) {
  std::size_t inside = 0;
  for (std::size_t i = 0; i < ncands; ++i) inside += in_box(cands[i], opt.hull_tol);
  sol.roots.resize(inside);
  for (std::size_t i = 0, a = 0; i < ncands; ++i)
    if (in_box(cands[i], opt.hull_tol)) sol.roots[a++] = cands[i];
  if (opt.find_all)
    sol.status = sol.roots.empty()       ? RootStatus::None
                 : sol.roots.size() == 1 ? RootStatus::Unique
                                         : RootStatus::Multiple;
  else
    sol.status = ncands == 0 ? RootStatus::None : RootStatus::Unique;
  const Vec* pool = opt.find_all ? sol.roots.data() : cands.data();
  const std::size_t n = opt.find_all ? sol.roots.size() : ncands;
  sol.residual = 0.0;
  if (n == 0) return;
  sol.lambda = pool[nearest_to_guess(pool, n, opt, eq.m())];
  eq.field(sol.lambda, sol.field, nullptr);
  r.noalias() = eq.GS() * sol.field;
  r += eq.htS();
  sol.residual = r.cwiseAbs().maxCoeff();
}

SlidingWorkspace::SlidingWorkspace() : b_(std::make_unique<Buffers>()) {}
SlidingWorkspace::~SlidingWorkspace() = default;

const SlidingSolution& SlidingWorkspace::solve(const DiscontinuousSystem& sys, Construction c,
                                               double t, const Vec& x, unsigned pattern,
                                               unsigned sliding, const SlidingOptions& opt) {
  Buffers& b = *b_;
  b.eq.reset(sys, c, t, x, pattern, sliding);
  SlidingSolution& sol = b.sol;
  if (b.eq.m() == 0) {
    sys.field(t, x, pattern, sol.field);
    sol.status = RootStatus::Unique;
    sol.lambda.resize(0);
    sol.roots.clear();
    sol.residual = 0.0;
    return sol;
  }
  const double lo = opt.find_all ? 0.0 : -opt.extension,
               hi = opt.find_all ? 1.0 : 1.0 + opt.extension;
  b.candidates(c, opt, lo, hi);
  b.select(opt);
  return sol;
}

SlidingSolution compute_sliding(const DiscontinuousSystem& sys, Construction c, double t,
                                const Vec& x, unsigned pattern, unsigned sliding,
                                const SlidingOptions& opt) {
  SlidingWorkspace ws;
  return ws.solve(sys, c, t, x, pattern, sliding, opt);
}

namespace {

/// The vertices of { w >= 0 : A w = b }: every basic solution (a set of rank(A) columns with a
/// unique solution of A_B w_B = b) that is non-negative, to the tolerance tol.
std::vector<Vec> polytope_vertices(const Mat& A, const Vec& b, double tol) {
  const int N = static_cast<int>(A.cols());
  Eigen::FullPivLU<Mat> lu(A);
  lu.setThreshold(1e-12);
  const int r = static_cast<int>(lu.rank());
  std::vector<Vec> verts;
  for (unsigned cols = 1; cols < (1u << N); ++cols) {
    if (std::popcount(cols) != r) continue;
    Mat AB(A.rows(), r);
    std::vector<int> idx;
    for (int c = 0; c < N; ++c)
      if ((cols >> c) & 1u) {
        AB.col(static_cast<int>(idx.size())) = A.col(c);
        idx.push_back(c);
      }
    Eigen::FullPivLU<Mat> lb(AB);
    lb.setThreshold(1e-12);
    if (lb.rank() < r) continue;
    const Vec wB = AB.colPivHouseholderQr().solve(b);
    if ((AB * wB - b).cwiseAbs().maxCoeff() > tol || wB.minCoeff() < -tol) continue;
    Vec w = Vec::Zero(N);
    for (int a = 0; a < r; ++a) w(idx[a]) = std::max(0.0, wB(a));
    bool dup = false;
    for (const Vec& q : verts) dup = dup || (q - w).cwiseAbs().maxCoeff() <= tol;
    if (!dup) verts.push_back(w);
  }
  return verts;
}

/// The affine dimension of a set of points (rank of their differences to the first).
int affine_dimension(const std::vector<Vec>& pts, double tol) {
  if (pts.size() < 2) return 0;
  Mat D(pts[0].size(), static_cast<int>(pts.size()) - 1);
  for (std::size_t i = 1; i < pts.size(); ++i) D.col(static_cast<int>(i) - 1) = pts[i] - pts[0];
  Eigen::FullPivLU<Mat> lu(D);
  lu.setThreshold(tol / std::max(tol, D.cwiseAbs().maxCoeff()));
  return static_cast<int>(lu.rank());
}

}  // namespace

FilippovSet compute_filippov_set(const DiscontinuousSystem& sys, double t, const Vec& x,
                                 unsigned pattern, unsigned sliding) {
  const int m = std::popcount(sliding);
  if (m < 1 || m > 4)
    throw InputError("sliding",
                     "the Filippov set is computed on 1 to 4 surfaces, got " + std::to_string(m));
  SlidingEquation eq(sys, Construction::Filippov, t, x, pattern, sliding);
  const auto& f = eq.corners();
  const int N = static_cast<int>(f.size()), n = sys.dimension();
  // A w = b: the m tangency conditions and sum w = 1
  Mat A(m + 1, N);
  Vec b(m + 1);
  for (int c = 0; c < N; ++c) {
    A.col(c).head(m) = eq.GS() * f[c];
    A(m, c) = 1.0;
  }
  b.head(m) = -eq.htS();
  b(m) = 1.0;
  const double scale = 1.0 + A.cwiseAbs().maxCoeff();
  const std::vector<Vec> w = polytope_vertices(A, b, 1e-10 * scale);
  FilippovSet s;
  if (w.empty()) return s;
  s.empty = false;
  double vmax = 0.0;
  for (const Vec& wi : w) {
    Vec v = Vec::Zero(n);
    for (int c = 0; c < N; ++c) v += wi(c) * f[c];
    vmax = std::max(vmax, v.cwiseAbs().maxCoeff());
    bool dup = false;
    for (const Vec& q : s.vertices) dup = dup || (q - v).cwiseAbs().maxCoeff() <= 1e-12 * scale;
    if (!dup) s.vertices.push_back(v);
  }
  s.min = s.max = s.vertices[0];
  for (const Vec& v : s.vertices) {
    s.min = s.min.cwiseMin(v);
    s.max = s.max.cwiseMax(v);
  }
  s.dimension = affine_dimension(s.vertices, 1e-10 * (1.0 + vmax));
  return s;
}

Vec compute_mode_field(const DiscontinuousSystem& sys, Construction c, double t, const Vec& x,
                       unsigned pattern, unsigned sliding, const SlidingOptions& opt) {
  if (sliding == 0) {
    Vec f;
    sys.field(t, x, pattern, f);
    return f;
  }
  SlidingSolution s = compute_sliding(sys, c, t, x, pattern, sliding, opt);
  if (s.status == RootStatus::None)
    throw NumericalFailure("no sliding weight at t = " + shortest_text(t) + " for construction " +
                           to_string(c));
  return s.field;
}

}  // namespace asmc::filippov
