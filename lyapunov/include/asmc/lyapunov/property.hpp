// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What the branch-and-bound verifier checks: a `Property` over a box of variables (states,
/// parameters, disturbances). A box ends certified (the property holds at every point),
/// refuted (it fails at every point) or undecided; a point can be checked rigorously
/// (`violated_at`, intervals on the degenerate box) and in double (`margin_at`).
///
/// Most properties are *margin properties*: a functor F emits, for any scalar, a fixed list
/// of entries (margin m_j, applicability a_j, role). The property claims m_j < 0 (strict)
/// or m_j <= 0 wherever a_j holds. Applicability is a Tri, so the set-valued sign of (2.4)
/// becomes a branch: entry j is "the sign pattern s of sigma holds here". Roles separate a
/// proof's *sufficient* condition (used to certify) from the *claim itself* (used to refute):
///
///   Role::Both     certify and refute with this entry (the claim is the condition);
///   Role::Certify  a sufficient condition (e.g. the seed's |s_1|+...+|s_n| >= ||s||);
///   Role::Refute   the exact claim, only used to refute.
///
/// Enclosures: natural extension (F on the box) and mean-value form
/// m(c) + grad m(B) (x - c) with the gradient enclosed by AutoDiff over intervals; both
/// are sound, so the verifier intersects them (never looser than the tighter one).
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "asmc/scalar/interval.hpp"

namespace asmc::lyapunov {

enum class BoxVerdict { Certified = 0, Refuted = 1, Undecided = 2 };
enum class EnclosureForm { Natural, MeanValue, Best };
enum class Role { Both, Certify, Refute };

/// Conjunction of three-valued truths.
constexpr Tri tri_and(Tri a, Tri b) {
  if (a == Tri::False || b == Tri::False) return Tri::False;
  if (a == Tri::True && b == Tri::True) return Tri::True;
  return Tri::Unknown;
}

/// The entries a margin functor emits, in a fixed order and number.
template <class Scalar>
struct MarginSet {
  struct Entry {
    Scalar margin;
    Tri applies;
    Role role;
  };
  std::vector<Entry> entries;
  /// Set by the mean-value form at the box centre: compute every branch's margin even where
  /// it does not apply at that point (it applies somewhere in the box).
  bool evaluate_all = false;
  void add(const Scalar& m, Tri applies, Role role = Role::Both) {
    entries.push_back({m, applies, role});
  }
  /// Empty again, keeping the entries' storage (a set reused box after box).
  void reset(bool all) {
    entries.clear();
    evaluate_all = all;
  }
};

/// Where a property asks to split a box: variable `index` at `value` (e.g. sigma_i = 0).
struct SplitHint {
  int index = -1;
  double value = 0.0;
};

/// The verdict on one box plus what the splitter may use.
struct BoxCheck {
  BoxVerdict verdict = BoxVerdict::Undecided;
  /// Smear scores per variable (|d m / d x_i| * width_i of the worst undecided margin), or
  /// empty when no finite gradient enclosure was available.
  std::vector<double> smear;
  SplitHint hint;
  bool mean_value_helped = false;  // the mean-value form was strictly tighter somewhere
  /// The mean-value form evaluated the box's midpoint (midpoint_into) on [c, c]: whether the
  /// property certainly fails there, what violated_at(midpoint) answers, without evaluating
  /// the point again (the search tries the midpoint of every undecided box).
  bool midpoint_checked = false;
  bool midpoint_violated = false;
};

class Property {
 public:
  virtual ~Property() = default;
  /// "(2.4)-(2.6) sliding existence", for reports.
  virtual std::string name() const = 0;
  virtual std::vector<std::string> variables() const = 0;
  /// The box to verify.
  virtual IntervalVector domain() const = 0;
  virtual BoxCheck check(const IntervalVector& box, EnclosureForm form) const = 0;
  /// check() into `out` (overwritten): a property may reuse out's storage (the search keeps
  /// one BoxCheck per batch slot, so checking a box allocates nothing in steady state).
  virtual void check_into(const IntervalVector& box, EnclosureForm form, BoxCheck& out) const {
    out = check(box, form);
  }
  /// Rigorous: true when the property certainly fails at x (intervals on [x, x]).
  virtual bool violated_at(const Eigen::VectorXd& x) const = 0;
  /// Double re-check: the largest applicable refuting margin at x (> 0, or >= 0 for a strict
  /// claim, means violated); -inf when nothing applies.
  virtual double margin_at(const Eigen::VectorXd& x) const = 0;
  /// True when the claim is m < 0 (strict); false for m <= 0.
  virtual bool strict() const = 0;
};

/// MarginProperty's in-place gradient sizes: the mean-value form differentiates a box in its
/// d variables of non-zero width (a point variable's term g_i (x_i - c_i) is exactly 0) with
/// the smallest size that holds d (2: a gain against one state; 4: one degree of freedom with
/// one parameter, 5 intervals a scalar instead of 9; kSmallGradient 8; 16 and 32: the
/// hexapod's 12 to 21 variables). A box of more than kMaxGradient such variables has no
/// mean-value form (natural enclosures only, still sound): heap gradients would let a plant's
/// unnamed constants break it (interval.hpp).
inline constexpr int kPairGradient = 2;
inline constexpr int kTinyGradient = 4;
inline constexpr int kMediumGradient = 16;
inline constexpr int kMaxGradient = 32;

/// Degenerate box [x, x], into b (no allocation when b has x's size already).
inline void point_box_into(const Eigen::VectorXd& x, IntervalVector& b) {
  b.resize(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) b(i) = Interval(x(i));
}
inline IntervalVector point_box(const Eigen::VectorXd& x) {
  IntervalVector b;
  point_box_into(x, b);
  return b;
}
/// The box's midpoint, into c (no allocation when c has the box's size already).
inline void midpoint_into(const IntervalVector& box, Eigen::VectorXd& c) {
  c.resize(box.size());
  for (Eigen::Index i = 0; i < box.size(); ++i) c(i) = value_of(box(i));
}
inline Eigen::VectorXd midpoint(const IntervalVector& box) {
  Eigen::VectorXd c;
  midpoint_into(box, c);
  return c;
}

/// F: `template <class Scalar> void operator()(const Eigen::Matrix<Scalar, -1, 1>& v,
///     MarginSet<Scalar>& out) const` (must emit the same number of entries for every input),
///     plus optionally `SplitHint hint(const IntervalVector&) const`.
template <class F>
class MarginProperty : public Property {
 public:
  MarginProperty(F f, std::string name, std::vector<std::string> variables, IntervalVector domain,
                 bool strict)
      : f_(std::move(f)),
        name_(std::move(name)),
        variables_(std::move(variables)),
        domain_(std::move(domain)),
        strict_(strict) {}

  std::string name() const override { return name_; }
  std::vector<std::string> variables() const override { return variables_; }
  IntervalVector domain() const override { return domain_; }
  bool strict() const override { return strict_; }
  const F& functor() const { return f_; }

  BoxCheck check(const IntervalVector& box, EnclosureForm form) const override {
    BoxCheck out;
    check_into(box, form, out);
    return out;
  }

  void check_into(const IntervalVector& box, EnclosureForm form, BoxCheck& out) const override {
    out.verdict = BoxVerdict::Undecided;
    out.smear.clear();
    out.hint = {};
    out.mean_value_helped = out.midpoint_checked = out.midpoint_violated = false;
    if constexpr (requires { f_.hint(box); }) out.hint = f_.hint(box);
    Scratch& sc = scratch();
    MarginSet<Interval>& nat = sc.natural;
    nat.reset(false);
    try {
      f_(box, nat);
    } catch (const std::exception&) {
      return;  // an empty interval somewhere (division by [0, 0]...): undecided
    }
    std::vector<Interval>& m = sc.margins;
    m.resize(nat.entries.size());
    for (std::size_t j = 0; j < m.size(); ++j) m[j] = nat.entries[j].margin;
    bool have_grads = false;
    if (form != EnclosureForm::Natural && has_mean_value_form) {
      try {
        mean_value(box, m, form == EnclosureForm::MeanValue, out.mean_value_helped);
        have_grads = true;
        out.midpoint_checked = true;
        out.midpoint_violated = violated(sc.center);
      } catch (const std::exception&) {
        if (form == EnclosureForm::MeanValue) return;
      }
    }
    int worst = -1;
    out.verdict = judge(nat, m, worst);
    if (out.verdict == BoxVerdict::Undecided && worst >= 0 && have_grads) {
      out.smear.resize(box.size());
      for (Eigen::Index i = 0; i < box.size(); ++i) {
        const Interval& g = sc.grads[worst](i);
        const double mag = std::max(std::abs(g.lower()), std::abs(g.upper()));
        out.smear[i] = std::isfinite(mag) ? mag * boost::numeric::width(box(i)) : -1.0;
      }
    }
  }

  /// The enclosures of the margins over `box` in `form`: natural (one interval evaluation),
  /// mean value (f(c) + f'(box) (box - c), whole where a derivative is unbounded) or best
  /// (their intersection), as check() uses them; `asmc verify --enclose` prints them.
  std::vector<Interval> enclose(const IntervalVector& box, EnclosureForm form) const {
    MarginSet<Interval> nat;
    nat.evaluate_all = true;
    f_(box, nat);
    std::vector<Interval> m(nat.entries.size());
    for (std::size_t j = 0; j < m.size(); ++j) m[j] = nat.entries[j].margin;
    bool helped = false;
    if (form == EnclosureForm::Natural || !has_mean_value_form) return m;
    std::vector<Eigen::Index> active;
    active_variables(box, active);
    if (active.size() <= static_cast<std::size_t>(kMaxGradient))
      mean_value(box, m, form == EnclosureForm::MeanValue, helped);
    else if (form == EnclosureForm::MeanValue)
      for (Interval& x : m) x = Interval::whole();  // too many variables: no information
    return m;
  }

  /// A functor declaring `static constexpr bool natural_only = true` (e.g. one that
  /// differentiates internally) is only evaluated in double and Interval.
  static constexpr bool has_mean_value_form = [] {
    if constexpr (requires { F::natural_only; })
      return !F::natural_only;
    else
      return true;
  }();

  bool violated_at(const Eigen::VectorXd& x) const override {
    Scratch& sc = scratch();
    MarginSet<Interval>& at = sc.natural;
    at.reset(false);
    point_box_into(x, sc.point);
    try {
      f_(sc.point, at);
    } catch (const std::exception&) {
      return false;
    }
    return violated(at);
  }

  double margin_at(const Eigen::VectorXd& x) const override {
    MarginSet<double>& at = scratch().at_double;
    at.reset(false);
    f_(x, at);
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& e : at.entries)
      if (e.role != Role::Certify && certainly(e.applies)) worst = std::max(worst, e.margin);
    return worst;
  }

 private:
  /// Whether the margins of `at` (a point [x, x]) certainly refute the claim there: a
  /// refuting entry that certainly applies with a margin certainly > 0 (>= 0 when strict).
  /// The same whether `at` evaluated every entry or only the applicable ones.
  bool violated(const MarginSet<Interval>& at) const {
    for (const auto& e : at.entries) {
      if (e.role == Role::Certify || !certainly(e.applies)) continue;
      if (strict_ ? e.margin.lower() >= 0.0 : e.margin.lower() > 0.0) return true;
    }
    return false;
  }

  /// The verdict from the margins m of the entries of `set`; `worst`: the certifying entry
  /// with the largest upper bound among those that do not hold (-1: none).
  BoxVerdict judge(const MarginSet<Interval>& set, const std::vector<Interval>& m,
                   int& worst) const {
    bool all_hold = true, one_fails = false;
    double worst_upper = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < m.size(); ++j) {
      const auto& e = set.entries[j];
      if (!possibly(e.applies)) continue;
      if (e.role != Role::Refute) {
        const bool holds = strict_ ? m[j].upper() < 0.0 : m[j].upper() <= 0.0;
        if (!holds) {
          all_hold = false;
          if (m[j].upper() > worst_upper) worst_upper = m[j].upper(), worst = static_cast<int>(j);
        }
      }
      if (e.role != Role::Certify && certainly(e.applies)) {
        const bool fails = strict_ ? m[j].lower() >= 0.0 : m[j].lower() > 0.0;
        if (fails) one_fails = true;
      }
    }
    if (one_fails) return BoxVerdict::Refuted;
    return all_hold ? BoxVerdict::Certified : BoxVerdict::Undecided;
  }

  /// The AutoDiff variables and margins of one in-place gradient size N.
  template <int N>
  struct GradientTier {
    MarginSet<IntervalAutoDiffN<N>> margins;
    Eigen::Matrix<IntervalAutoDiffN<N>, Eigen::Dynamic, 1> vars;
  };
  /// Per-thread buffers of check(), violated_at() and margin_at(): sized by the first box,
  /// reused after (no allocation per box).
  struct Scratch {
    MarginSet<Interval> natural, center;
    MarginSet<double> at_double;
    std::tuple<GradientTier<kPairGradient>, GradientTier<kTinyGradient>,
               GradientTier<kSmallGradient>, GradientTier<kMediumGradient>,
               GradientTier<kMaxGradient>>
        tiers;
    std::vector<Eigen::Index> active;  // the box's variables of non-zero width
    std::vector<Interval> margins;
    std::vector<IntervalVector> grads;  // of every margin, as mean_value() leaves them
    Eigen::VectorXd centre;
    IntervalVector point;
  };
  static Scratch& scratch() {
    thread_local Scratch s;
    return s;
  }

  /// The variables of non-zero width of `box`, into `active`.
  static void active_variables(const IntervalVector& box, std::vector<Eigen::Index>& active) {
    active.clear();
    for (Eigen::Index i = 0; i < box.size(); ++i)
      if (box(i).lower() < box(i).upper()) active.push_back(i);
  }

  // Mean-value enclosures of every margin, intersected into m (replacing it when `replace`);
  // the gradients in scratch().grads. Throws std::length_error for a box of more than
  // kMaxGradient variables of non-zero width.
  void mean_value(const IntervalVector& box, std::vector<Interval>& m, bool replace,
                  bool& helped) const {
    if constexpr (!has_mean_value_form) {
      (void)box, (void)m, (void)replace, (void)helped;
    } else {
      Scratch& sc = scratch();
      active_variables(box, sc.active);
      if (sc.active.size() > static_cast<std::size_t>(kMaxGradient))
        throw std::length_error("the mean-value form takes boxes of at most " +
                                std::to_string(kMaxGradient) + " variables of non-zero width");
      // the smallest tier that holds the box's variables of non-zero width
      std::apply([&](auto&... tier) { (void)(gradients(box, sc.active, tier, sc.grads) || ...); },
                 sc.tiers);
      midpoint_into(box, sc.centre);
      point_box_into(sc.centre, sc.point);
      MarginSet<Interval>& at_center = sc.center;
      at_center.reset(true);
      f_(sc.point, at_center);
      for (std::size_t j = 0; j < m.size(); ++j)
        intersect_mean_value(box, sc.centre, at_center.entries[j].margin, sc.grads[j], replace,
                             m[j], helped);
    }
  }

  /// The gradient enclosure of every margin over `box` into grads (zero where a margin does
  /// not depend on a variable, and for the point variables) when the `active` variables fit
  /// gradients of N; false otherwise. Active variable r gets derivative e_r.
  template <int N>
  bool gradients(const IntervalVector& box, const std::vector<Eigen::Index>& active,
                 GradientTier<N>& tier, std::vector<IntervalVector>& grads) const {
    if (active.size() > static_cast<std::size_t>(N)) return false;
    tier.vars.resize(box.size());
    for (Eigen::Index i = 0; i < box.size(); ++i) {
      tier.vars(i).value() = box(i);
      tier.vars(i).derivatives().setZero();
    }
    for (std::size_t r = 0; r < active.size(); ++r)
      tier.vars(active[r]).derivatives()(static_cast<Eigen::Index>(r)) = Interval(1.0);
    tier.margins.reset(false);
    f_(tier.vars, tier.margins);
    grads.resize(tier.margins.entries.size());
    for (std::size_t j = 0; j < grads.size(); ++j) {
      const auto& d = tier.margins.entries[j].margin.derivatives();
      grads[j].resize(box.size());
      grads[j].setZero();
      for (std::size_t r = 0; r < active.size(); ++r)
        grads[j](active[r]) = d(static_cast<Eigen::Index>(r));
    }
    return true;
  }

  /// m(c) + g (box - c) intersected into (or, `replace`, put in) margin; the whole line when
  /// the gradient is unbounded and `replace`.
  static void intersect_mean_value(const IntervalVector& box, const Eigen::VectorXd& c,
                                   const Interval& at_centre, const IntervalVector& g, bool replace,
                                   Interval& margin, bool& helped) {
    Interval mv = at_centre;
    for (Eigen::Index i = 0; i < box.size(); ++i) {
      if (!isfinite(g(i))) {
        if (replace) margin = Interval::whole();
        return;
      }
      mv += g(i) * (box(i) - Interval(c(i)));
    }
    if (replace) {
      margin = mv;
      return;
    }
    const double lo = std::max(margin.lower(), mv.lower()),
                 hi = std::min(margin.upper(), mv.upper());
    if (lo > margin.lower() || hi < margin.upper()) helped = true;
    if (lo <= hi) margin = Interval(lo, hi);
  }

  F f_;
  std::string name_;
  std::vector<std::string> variables_;
  IntervalVector domain_;
  bool strict_;
};

}  // namespace asmc::lyapunov
