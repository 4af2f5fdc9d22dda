// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/filippov/event_driven.hpp"

#include <algorithm>
#include <bit>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <optional>

#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/filippov/predicates.hpp"

namespace asmc::filippov {

std::string to_string(EventKind k) {
  switch (k) {
    case EventKind::Crossing:
      return "crossing";
    case EventKind::SlidingEntry:
      return "sliding_entry";
    case EventKind::SlidingExit:
      return "sliding_exit";
    case EventKind::Grazing:
      return "grazing";
    case EventKind::Touch:
      return "touch";
    case EventKind::WeightTouch:
      return "weight_touch";
    case EventKind::NonUnique:
      return "non_unique";
    case EventKind::NoSlidingWeight:
      return "no_sliding_weight";
    case EventKind::RepellingStart:
      return "repelling_start";
    case EventKind::Zeno:
      return "zeno";
    case EventKind::MaxEvents:
      return "max_events";
  }
  return "?";
}

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Completed:
      return "completed";
    case RunStatus::Zeno:
      return "zeno";
    case RunStatus::MaxEvents:
      return "max_events";
  }
  return "?";
}

namespace {

namespace odeint = boost::numeric::odeint;

/// odeint's default operations, but a step's relative error is computed on the error vector in
/// place: the default rel_error goes through get_unit_value, which copies its three Eigen
/// vectors (three allocations per step). The same expression, element by element.
struct Operations : odeint::default_operations {
  template <class Fac1 = double>
  struct rel_error {
    const Fac1 m_eps_abs, m_eps_rel, m_a_x, m_a_dxdt;
    rel_error(Fac1 eps_abs, Fac1 eps_rel, Fac1 a_x, Fac1 a_dxdt)
        : m_eps_abs(eps_abs), m_eps_rel(eps_rel), m_a_x(a_x), m_a_dxdt(a_dxdt) {}
    template <class T1, class T2, class T3>
    void operator()(T3& t3, const T1& t1, const T2& t2) const {
      using std::abs;
      t3 = abs(t3) / (m_eps_abs + m_eps_rel * (m_a_x * abs(t1) + m_a_dxdt * abs(t2)));
    }
    typedef void result_type;
  };
};

using Stepper =
    odeint::runge_kutta_dopri5<Vec, double, Vec, double, odeint::vector_space_algebra, Operations>;

struct Mode {
  unsigned pattern = 0, sliding = 0;
  Vec lambda;  // continuation guess for the sliding weights
};

bool bit(unsigned m, int j) {
  return (m >> j) & 1u;
}

/// The mode's field at the two most recent step ends (a step's end is the next one's start),
/// cleared when the mode changes. Two fixed slots: a new end replaces the older one in place
/// (eval(t, f) writes the field into f), so the cache allocates only when it first fills.
class FieldCache {
 public:
  template <class Eval>
  const Vec& at(double t, const Eval& eval) {
    if (const Vec* f = find(t)) return *f;
    Vec& f = slot(t);
    eval(t, f);
    return f;
  }
  /// Stores the field the stepper evaluated at a step end (no extra evaluation).
  void put(double t, const Vec& f) {
    if (!find(t)) slot(t) = f;
  }
  void clear() { n_ = 0; }

 private:
  const Vec* find(double t) const {
    for (int i = 0; i < n_; ++i)
      if (t_[i] == t) return &f_[i];
    return nullptr;
  }
  Vec& slot(double t) {
    if (n_ == 2) {
      std::swap(t_[0], t_[1]);
      f_[0].swap(f_[1]);
      n_ = 1;
    }
    t_[n_] = t;
    return f_[n_++];
  }
  double t_[2] = {0.0, 0.0};
  Vec f_[2];
  int n_ = 0;
};

using Dense = odeint::result_of::make_dense_output<Stepper>::type;

/// What one step's witness scan found: the earliest event (witness best_w at best_t) and the
/// touch-and-return minima before it.
struct Scan {
  double best_t = std::numeric_limits<double>::infinity();
  int best_w = -1;
  std::vector<std::pair<double, int>> touches;
  void consider(double t, int w) {
    if (t < best_t) {
      best_t = t;
      best_w = w;
    }
  }
};

/// An interior minimum of a witness inside a step: time, value, touch threshold.
struct Minimum {
  double t, g, threshold;
};

/// The largest step: opt.max_dt, 0 (odeint: no limit) by default.
double step_cap(const EventDrivenOptions& opt) {
  return opt.max_dt > 0 ? opt.max_dt : 0.0;
}

class Integrator {
 public:
  Integrator(const DiscontinuousSystem& sys, Construction c, const EventDrivenOptions& opt)
      : sys_(sys),
        c_(c),
        opt_(opt),
        k_(sys.surface_count()),
        fresh_(k_, false),
        cap_(step_cap(opt)),
        dense_(odeint::make_dense_output(opt.abs_tol, opt.rel_tol, cap_, Stepper())) {}

  EventDrivenResult run(const Vec& x0);

 private:
  // --- fields, weights and normal velocities of a mode ---------------------------------
  /// The field of `mode` (continuation solve: no hull search, roots nearest the guess).
  void field(const Mode& mode, double t, const Vec& x, Vec& dx) const {
    if (mode.sliding == 0) {
      sys_.field(t, x, mode.pattern, dx);
      return;
    }
    SlidingOptions so;
    so.find_all = false;
    so.guess = &mode.lambda;
    const SlidingSolution& s = ws_.solve(sys_, c_, t, x, mode.pattern, mode.sliding, so);
    if (s.status == RootStatus::None) {
      // beyond the continuation range (trial stages past an exit): the one-sided field
      sys_.field(t, x, mode.pattern, dx);
      return;
    }
    dx = s.field;
  }
  /// Sliding weights of the mode at x (NaN where none), for the exit witnesses: into l.
  void weights(const Mode& mode, double t, const Vec& x, Vec& l) const {
    const int m = std::popcount(mode.sliding);
    SlidingOptions so;
    so.find_all = false;
    so.guess = &mode.lambda;
    const SlidingSolution& s = ws_.solve(sys_, c_, t, x, mode.pattern, mode.sliding, so);
    if (s.status == RootStatus::None)
      l.setConstant(m, std::numeric_limits<double>::quiet_NaN());
    else
      l = s.lambda;
  }
  /// The weight of every surface at a sample: lambda_j on the sliding ones, NaN elsewhere.
  Vec sample_weights(double t, const Vec& x) {
    Vec full = Vec::Constant(k_, std::numeric_limits<double>::quiet_NaN());
    if (mode_.sliding == 0) return full;
    weights(mode_, t, x, l_);
    for (int j = 0, a = 0; j < k_; ++j)
      if (bit(mode_.sliding, j)) full(j) = l_(a++);
    return full;
  }
  /// Normal velocities grad h_j . F on both sides of surface j, the rest of the mode fixed,
  /// and the scale |grad h_j| max |F| that tangency is judged against.
  struct Sides {
    double minus, plus, scale;
  };
  Sides sides(const Mode& mode, int j, double t, const Vec& x) const {
    Mat G;
    Vec ht;
    sys_.surface_gradients(t, x, G);
    sys_.surface_rates(t, x, ht);
    double s[2], fn = 0.0;
    for (int side = 0; side < 2; ++side) {
      Mode m = mode;
      m.pattern = side ? (mode.pattern | (1u << j)) : (mode.pattern & ~(1u << j));
      Vec f;
      field(m, t, x, f);
      s[side] = G.row(j).dot(f) + ht(j);
      fn = std::max(fn, f.norm());
    }
    return {s[0], s[1], G.row(j).norm() * fn + std::abs(ht(j))};
  }
  /// d/dt of the witness of surface w (signed to be >= 0 inside the mode) given the mode's
  /// field f at (t, x): grad h_w . f + h_t.
  double surface_rate(int w, double t, const Vec& x, const Vec& f) {
    sys_.surface_gradients(t, x, G_);
    sys_.surface_rates(t, x, ht_);
    const double v = G_.row(w).dot(f) + ht_(w);
    return bit(mode_.pattern, w) ? v : -v;
  }

  // --- witnesses on the current step [t0_, te_] (dense output) --------------------------
  /// The dense interpolant at ts (in xt_: valid until the next call).
  const Vec& state_at(double ts) {
    dense_.calc_state(ts, xt_);
    return xt_;
  }
  /// Witness w at ts: g >= 0 inside the mode (surfaces 0..k-1 signed by their side; then
  /// lambda_a and 1 - lambda_a of each sliding surface).
  double witness(int w, double ts) {
    const Vec& xs = state_at(ts);
    if (w < k_) {
      sys_.surfaces(ts, xs, hh_);
      return bit(mode_.pattern, w) ? hh_(w) : -hh_(w);
    }
    const int a = (w - k_) / 2;
    weights(mode_, ts, xs, l_);
    if (!std::isfinite(l_(a))) return -1.0;
    return (w - k_) % 2 == 0 ? l_(a) : 1.0 - l_(a);
  }
  /// The surface a witness belongs to.
  int surface_of(int w) const { return w < k_ ? w : sl_[(w - k_) / 2]; }
  /// The rate of surface witness w: exact, from the mode's field (at the step ends the
  /// stepper's own evaluations, FieldCache; inside the step one evaluation).
  double rate(int w, double ts) {
    const Vec& xs = state_at(ts);
    auto eval = [&](double tt, Vec& f) {
      ++r_.counters.rhs_calls;
      field(mode_, tt, xs, f);
    };
    if (ts == t0_ || ts == te_) return surface_rate(w, ts, xs, ends_.at(ts, eval));
    eval(ts, f_);
    return surface_rate(w, ts, xs, f_);
  }
  /// The slope at a step end, looking into the step (dir +1 at t0, -1 at the far end): exact
  /// for surfaces, the difference over 1/1024 of the step for weights.
  double slope(int w, double ts, int dir) {
    if (w < k_) return rate(w, ts);
    const double d = (te_ - t0_) / 1024.0;
    return dir * (witness(w, ts + dir * d) - witness(w, ts)) / d;
  }
  std::optional<std::pair<double, double>> minimum_bracket(int w, double g0, double g1);
  double locate_minimum(int w, double a, double b);
  std::optional<Minimum> interior_minimum(int w, double ga, double gb);
  std::optional<std::pair<double, double>> first_positive(int w);
  double first_zero(int w, double a, double b, double ga, double gb);
  void scan_minimum(int w, double ga, double g1, Scan& s);
  void scan_witness(int w, Scan& s);
  Scan scan_step();

  // --- the run -------------------------------------------------------------------------
  void validate(const Vec& x0) const;
  void initial_mode();
  void record(double ts, const Vec& xs) {
    r_.t.push_back(ts);
    r_.x.push_back(xs);
    r_.sliding.push_back(mode_.sliding);
    if (opt_.record_weights) r_.lambda.push_back(sample_weights(ts, xs));
  }
  double sample_time(long i) const { return opt_.t0 + static_cast<double>(i) * opt_.sample_dt; }
  void record_samples(double stop);
  void report_touches(const Scan& s, double stop);
  void advance();
  void surface_event(int j);
  void weight_event(int w);
  bool zeno_detected();
  bool continue_after_zeno(int surface);
  /// A step size limited by the cap (if any).
  double capped(double dt) const { return cap_ > 0 ? std::min(dt, cap_) : dt; }
  void emit(double t, EventKind kind, int j, const Vec& x, const Mode& mode,
            std::string detail = {}) {
    r_.events.push_back(Event{t, kind, j, x, mode.pattern, mode.sliding, std::move(detail), {}});
  }
  /// Enters sliding on j (arrival at h_j = 0 with (2.29)); solves the new mode's weights
  /// over the hull and reports non-uniqueness or a missing weight.
  void enter(int j);
  /// The sliding entry into S (weights s): the event, Filippov's set on an intersection and
  /// every weight when they are not unique.
  void report_entry(int j, unsigned S, const SlidingSolution& s, std::string detail = {});
  void resolve(Mode& mode, double t, const Vec& x) const {
    if (mode.sliding == 0) {
      mode.lambda = Vec(0);
      return;
    }
    SlidingOptions so;
    so.find_all = true;
    SlidingSolution s = compute_sliding(sys_, c_, t, x, mode.pattern, mode.sliding, so);
    if (s.status != RootStatus::None) mode.lambda = s.lambda;
  }

  const DiscontinuousSystem& sys_;
  Construction c_;
  EventDrivenOptions opt_;
  int k_;
  std::vector<bool> fresh_;  // surfaces whose side or sliding state changed at the last event
  double cap_;               // the largest step (0: none)
  Dense dense_;
  EventDrivenResult r_;
  Mode mode_;
  double t_ = 0.0;
  Vec x_;
  long next_sample_ = 0;
  std::vector<double> event_times_;
  std::vector<int> event_surfaces_;
  FieldCache ends_;       // the mode's field at the step ends
  bool at_start_ = true;  // the next right-hand-side call is at the step start (after initialize)
  double last_t_ = 0.0;   // the last right-hand-side call: time and field
  Vec last_f_;
  // the current step
  double t0_ = 0.0, te_ = 0.0;
  Vec xt_;
  std::vector<int> sl_;  // the sliding surfaces at the step start
  // buffers reused across steps (no allocation per step once they have the mode's sizes)
  mutable SlidingWorkspace ws_;  // the weights of the mode (right-hand side, witnesses)
  Vec hh_, ht_, l_, f_;          // surfaces, surface rates, weights, a field inside the step
  Mat G_;                        // surface gradients
};

/// A bracket [a, b] of an interior minimum of witness w on [t0, te] where it is positive at
/// both ends: an interior sample (eight per step) below both ends, or a slope that is
/// negative at t0 and positive at te (exact for surfaces, from the mode's field; for
/// weights the difference over 1/1024 of the step on the dense interpolant).
std::optional<std::pair<double, double>> Integrator::minimum_bracket(int w, double g0, double g1) {
  constexpr int N = 8;
  double gmin = std::min(g0, g1);
  int imin = -1;
  for (int i = 1; i < N; ++i) {
    const double g = witness(w, t0_ + (te_ - t0_) * i / N);
    if (g < gmin) {
      gmin = g;
      imin = i;
    }
  }
  if (imin >= 0)
    return std::make_pair(t0_ + (te_ - t0_) * (imin - 1) / N, t0_ + (te_ - t0_) * (imin + 1) / N);
  if (slope(w, t0_, +1) < 0.0 && slope(w, te_, -1) > 0.0) return std::make_pair(t0_, te_);
  return std::nullopt;
}

/// The time of the minimum of witness w in [a, b]: for a surface the zero of its rate
/// (TOMS 748, to ~1e-15) when the rate brackets, else Brent's minimizer on the dense
/// interpolant (Boost.Math brent_find_minima: time to ~sqrt(eps), value to ~eps).
double Integrator::locate_minimum(int w, double a, double b) {
  if (w < k_) {
    const double ra = rate(w, a), rb = rate(w, b);
    if (ra < 0.0 && rb > 0.0) {
      boost::uintmax_t iters = 200;
      auto r = [&](double ts) { return rate(w, ts); };
      const auto root = boost::math::tools::toms748_solve(
          r, a, b, ra, rb, boost::math::tools::eps_tolerance<double>(52), iters);
      return 0.5 * (root.first + root.second);
    }
  }
  boost::uintmax_t iters = 200;
  auto g = [&](double ts) { return witness(w, ts); };
  return boost::math::tools::brent_find_minima(g, a, b, std::numeric_limits<double>::digits, iters)
      .first;
}

/// The interior minimum of witness w (positive at both step ends) and its touch threshold:
/// touch_tol for a weight (dimensionless), touch_tol (1 + |grad h_w| |x|) for a surface.
std::optional<Minimum> Integrator::interior_minimum(int w, double ga, double gb) {
  const auto b = minimum_bracket(w, ga, gb);
  if (!b) return std::nullopt;
  const double tm = locate_minimum(w, b->first, b->second);
  const double gm = witness(w, tm);
  if (w >= k_) return Minimum{tm, gm, opt_.touch_tol};
  const Vec& xm = state_at(tm);
  sys_.surface_gradients(tm, xm, G_);
  return Minimum{tm, gm, opt_.touch_tol * (1.0 + G_.row(w).norm() * xm.norm())};
}

/// For a witness not positive at the step start (it just switched on): the first time it is
/// positive, from 16 samples or, for a surface whose exact rate is positive at the start
/// (positive for less than a sixteenth of the step: a narrow graze), its maximum.
std::optional<std::pair<double, double>> Integrator::first_positive(int w) {
  for (int i = 1; i < 16; ++i) {
    const double ts = t0_ + (te_ - t0_) * i / 16.0;
    const double g = witness(w, ts);
    if (g > 0.0) return std::make_pair(ts, g);
  }
  if (w < k_ && rate(w, t0_) > 0.0) {
    boost::uintmax_t it = 200;
    auto neg = [&](double ts) { return -witness(w, ts); };
    const auto mx = boost::math::tools::brent_find_minima(neg, t0_, te_,
                                                          std::numeric_limits<double>::digits, it);
    if (-mx.second > 0.0) return std::make_pair(mx.first, -mx.second);
  }
  return std::nullopt;
}

/// The zero of witness w in [a, b] (ga > 0 > gb) by TOMS 748: the end where g <= 0, just past
/// the event.
double Integrator::first_zero(int w, double a, double b, double ga, double gb) {
  boost::uintmax_t iters = 200;
  auto g = [&](double ts) { return witness(w, ts); };
  return boost::math::tools::toms748_solve(g, a, b, ga, gb,
                                           boost::math::tools::eps_tolerance<double>(52), iters)
      .second;
}

/// A witness positive at both step ends: a touch-and-return or a double crossing hidden
/// inside the step (classify_witness_minimum, the same rule for both constructions).
void Integrator::scan_minimum(int w, double ga, double g1, Scan& s) {
  if (!(ga > 0.0) || !(g1 > 0.0)) return;
  const auto tm = interior_minimum(w, ga, g1);
  if (!tm) return;
  switch (classify_witness_minimum(ga, tm->g, tm->threshold)) {
    case WitnessMinimum::Clear:
      return;
    case WitnessMinimum::Touch:
      s.touches.emplace_back(tm->t, w);
      return;
    case WitnessMinimum::HiddenCrossing:  // the first of the two zeros is the event
      s.consider(first_zero(w, t0_, tm->t, ga, tm->g), w);
      return;
  }
}

/// One witness over the current step: its first zero, or an interior minimum.
void Integrator::scan_witness(int w, Scan& s) {
  const double g1 = witness(w, te_);
  double a = t0_;
  double ga = witness(w, t0_);
  if (!(g1 < 0.0)) {
    scan_minimum(w, ga, g1, s);
    return;
  }
  if (!(ga > 0.0)) {
    // just switched on this witness: find where it is positive first
    const auto p = first_positive(w);
    if (!p) {
      if (fresh_[surface_of(w)]) s.consider(t0_, w);
      return;
    }
    a = p->first;
    ga = p->second;
    if (!(witness(w, te_) < 0.0)) return;  // the crossing must come after a
  }
  s.consider(first_zero(w, a, te_, ga, g1), w);
}

/// Every witness of the mode over the current step.
Scan Integrator::scan_step() {
  sl_.clear();
  for (int j = 0; j < k_; ++j)
    if (bit(mode_.sliding, j)) sl_.push_back(j);
  Scan s;
  const int nw = k_ + 2 * static_cast<int>(sl_.size());
  for (int w = 0; w < nw; ++w) {
    if (w < k_ && bit(mode_.sliding, w)) continue;
    scan_witness(w, s);
  }
  std::sort(s.touches.begin(), s.touches.end());
  return s;
}

void Integrator::validate(const Vec& x0) const {
  if (!(opt_.t_end > opt_.t0)) throw InputError("t_end", "must be greater than t0");
  if (!(opt_.abs_tol > 0) || !(opt_.rel_tol > 0))
    throw InputError("tolerances", "must be positive");
  if (x0.size() != sys_.dimension())
    throw InputError("x0", "has " + std::to_string(x0.size()) + " components, the system " +
                               std::to_string(sys_.dimension()));
}

/// The initial mode: sides from h(x0); on a surface, (2.29) decides.
void Integrator::initial_mode() {
  Vec h;
  sys_.surfaces(t_, x_, h);
  for (int j = 0; j < k_; ++j)
    if (h(j) > 0) mode_.pattern |= 1u << j;
  for (int j = 0; j < k_; ++j) {
    if (h(j) != 0.0) continue;
    const auto [sm, sp, scale] = sides(mode_, j, t_, x_);
    switch (classify_surface_point(sm, sp, opt_.tangency_tol * scale)) {
      case SurfaceRegion::AttractingSliding:
        enter(j);
        break;
      case SurfaceRegion::CrossingToPlus:
        mode_.pattern |= 1u << j;
        break;
      case SurfaceRegion::CrossingToMinus:
        break;
      case SurfaceRegion::RepellingSliding:
        mode_.pattern |= 1u << j;
        emit(t_, EventKind::RepellingStart, j, x_, mode_,
             "repelling: the solution is not unique, took h > 0");
        break;
      case SurfaceRegion::Tangent:
        if (sp > 0) mode_.pattern |= 1u << j;
        break;
    }
    fresh_[j] = true;
  }
}

void Integrator::report_entry(int j, unsigned S, const SlidingSolution& s, std::string detail) {
  ++r_.counters.entries;
  emit(t_, EventKind::SlidingEntry, j, x_, mode_, std::move(detail));
  if (opt_.filippov_sets && std::popcount(S) >= 2 && std::popcount(S) <= 4)
    r_.events.back().filippov_set = compute_filippov_set(sys_, t_, x_, mode_.pattern, S);
  if (s.status != RootStatus::Multiple) return;
  ++r_.counters.nonunique;
  std::string d = std::to_string(s.roots.size()) + " weights in the hull:";
  for (const Vec& l : s.roots) {
    d += " (";
    for (int a = 0; a < l.size(); ++a) d += (a ? ", " : "") + shortest_text(l(a));
    d += ")";
  }
  emit(t_, EventKind::NonUnique, j, x_, mode_, d);
}

void Integrator::enter(int j) {
  const unsigned old = mode_.sliding;
  // try the largest sliding set containing j that has a weight in the hull
  std::vector<unsigned> subsets;
  for (unsigned sub = old;; sub = (sub - 1) & old) {
    subsets.push_back(sub);
    if (sub == 0) break;
  }
  std::stable_sort(subsets.begin(), subsets.end(),
                   [](unsigned a, unsigned b) { return std::popcount(a) > std::popcount(b); });
  for (unsigned sub : subsets) {
    const unsigned S = sub | (1u << j);
    SlidingOptions so;
    so.find_all = true;
    SlidingSolution s = compute_sliding(sys_, c_, t_, x_, mode_.pattern, S, so);
    if (s.status == RootStatus::None) continue;
    // surfaces dropped from the old set leave to the side their weight points to
    for (int i = 0; i < k_; ++i)
      if (bit(old, i) && !bit(sub, i)) {
        ++r_.counters.exits;
        fresh_[i] = true;
      }
    if (sub != old)
      emit(t_, EventKind::NoSlidingWeight, j, x_, mode_, "joint weight outside the hull");
    mode_.sliding = S;
    mode_.lambda = s.lambda;
    report_entry(j, S, s);
    return;
  }
  emit(t_, EventKind::NoSlidingWeight, j, x_, mode_,
       "no weight in the hull even on this surface alone");
}

/// The samples of the uniform grid up to `stop` (none past t_end: it is recorded at the end).
void Integrator::record_samples(double stop) {
  if (opt_.sample_dt <= 0) return;
  while (sample_time(next_sample_) <= stop && sample_time(next_sample_) < opt_.t_end) {
    record(sample_time(next_sample_), state_at(sample_time(next_sample_)));
    ++next_sample_;
  }
}

/// The touch-and-return minima before `stop`: `touch` of a surface, `weight_touch` of a weight.
void Integrator::report_touches(const Scan& s, double stop) {
  for (const auto& [tt, w] : s.touches) {
    if (tt >= stop) break;
    if (w < k_) {
      ++r_.counters.touches;
      emit(tt, EventKind::Touch, w, state_at(tt), mode_,
           "touch-and-return: h reaches 0 tangentially, no sign change");
      continue;
    }
    ++r_.counters.weight_touches;
    const bool one = (w - k_) % 2 == 1;
    emit(tt, EventKind::WeightTouch, sl_[(w - k_) / 2], state_at(tt), mode_,
         one ? "sliding weight touches 1 and returns: sliding continues"
             : "sliding weight touches 0 and returns: sliding continues");
  }
}

/// No event in the step: move to its end, track the drift off the sliding surfaces and the
/// weights (continuation guess).
void Integrator::advance() {
  t_ = te_;
  x_ = state_at(te_);
  if (!x_.allFinite()) throw NumericalFailure("state not finite at t = " + shortest_text(t_));
  if (opt_.sample_dt <= 0 || t_ >= opt_.t_end) record(t_, x_);
  if (mode_.sliding) {
    sys_.surfaces(t_, x_, hh_);
    for (int j : sl_) r_.max_drift = std::max(r_.max_drift, std::abs(hh_(j)));
    weights(mode_, t_, x_, l_);
    if (l_.allFinite()) mode_.lambda = l_;
  }
  std::fill(fresh_.begin(), fresh_.end(), false);
}

/// h_j reached 0: (2.29) at the point decides crossing, sliding entry or grazing.
void Integrator::surface_event(int j) {
  const bool from_plus = bit(mode_.pattern, j);
  const auto [sm, sp, scale] = sides(mode_, j, t_, x_);
  const double arrive = from_plus ? sp : sm;  // < 0 from plus / > 0 from minus when arriving
  const double tol = opt_.tangency_tol * scale;
  const SurfaceRegion reg = classify_surface_point(sm, sp, tol);
  if (reg == SurfaceRegion::AttractingSliding) {
    enter(j);
  } else if ((reg == SurfaceRegion::CrossingToPlus && !from_plus) ||
             (reg == SurfaceRegion::CrossingToMinus && from_plus)) {
    mode_.pattern ^= 1u << j;
    ++r_.counters.crossings;
    emit(t_, EventKind::Crossing, j, x_, mode_);
  } else if (std::abs(arrive) <= tol && (from_plus ? sm > tol : sp < -tol)) {
    // tangential arrival where the other side pushes back: sliding boundary (lambda 0 or 1)
    enter(j);
  } else if (std::abs(arrive) <= tol) {
    // h_j changed sign (that is how the event was found) with zero normal velocity: an
    // odd-order tangency, the solution passes to the other side
    mode_.pattern ^= 1u << j;
    ++r_.counters.grazings;
    emit(t_, EventKind::Grazing, j, x_, mode_, "tangential crossing (zero normal velocity)");
  } else {
    // the arrival side points away (numerically a graze): cross to the side the field points
    mode_.pattern ^= 1u << j;
    ++r_.counters.grazings;
    emit(t_, EventKind::Grazing, j, x_, mode_,
         "arrival against its own field: treated as a crossing");
  }
  fresh_[j] = true;
}

/// A sliding weight reached 0 or 1: its surface leaves the sliding set to the side whose
/// field became tangent (lambda = 1: the h > 0 field).
void Integrator::weight_event(int w) {
  const int j = surface_of(w);
  const bool to_plus = (w - k_) % 2 == 1;
  mode_.sliding &= ~(1u << j);
  mode_.pattern = to_plus ? (mode_.pattern | (1u << j)) : (mode_.pattern & ~(1u << j));
  resolve(mode_, t_, x_);
  ++r_.counters.exits;
  emit(t_, EventKind::SlidingExit, j, x_, mode_,
       to_plus ? "weight 1: leaves to h > 0" : "weight 0: leaves to h < 0");
  fresh_[j] = true;
}

/// Zeno: zeno_window consecutive event spacings each shrinking by zeno_ratio against the
/// spacing two events before (per two events, which covers alternating surfaces). Sets
/// zeno_time, extrapolated from the two interleaved geometric sequences of ratio q (one per
/// alternating surface or half-cycle): the remaining time is q (dn + dn1) / (1 - q).
bool Integrator::zeno_detected() {
  const auto& et = event_times_;
  const std::size_t ne = et.size();
  const std::size_t W = static_cast<std::size_t>(opt_.zeno_window);
  if (ne < W + 3) return false;
  for (std::size_t i = ne - W; i < ne; ++i) {
    const double d = et[i] - et[i - 1], d2 = et[i - 2] - et[i - 3];
    if (!(d > 0 && d2 > 0 && d <= opt_.zeno_ratio * d2)) return false;
  }
  const double dn = et[ne - 1] - et[ne - 2], dn1 = et[ne - 2] - et[ne - 3],
               dn2 = et[ne - 3] - et[ne - 4];
  const double q = dn / dn2;
  r_.zeno_time = t_ + q * (dn + dn1) / (1.0 - q);
  return true;
}

/// The state projected onto {h_j(t, x) = 0, j in S} (Gauss-Newton, minimum-norm steps); nullopt
/// when it does not converge.
std::optional<Vec> project_onto(const DiscontinuousSystem& sys, unsigned S, double t, Vec x) {
  std::vector<int> idx;
  for (int j = 0; j < sys.surface_count(); ++j)
    if (bit(S, j)) idx.push_back(j);
  const int m = static_cast<int>(idx.size());
  for (int it = 0; it < 30; ++it) {
    Vec h;
    Mat G;
    sys.surfaces(t, x, h);
    sys.surface_gradients(t, x, G);
    Vec hS(m);
    Mat GS(m, x.size());
    for (int a = 0; a < m; ++a) {
      hS(a) = h(idx[a]);
      GS.row(a) = G.row(idx[a]);
    }
    if (hS.cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + GS.norm() * x.norm())) return x;
    x -= GS.completeOrthogonalDecomposition().solve(hS);
    if (!x.allFinite()) return std::nullopt;
  }
  return std::nullopt;
}

/// After a Zeno accumulation (zeno_continue): the Filippov solution continues on the sliding
/// set of the surfaces the accumulating events were on. The state is projected onto them at
/// the extrapolated accumulation time and the run goes on from there in that sliding mode.
/// False (the run stops with status zeno) when the accumulation time is past t_end, the
/// projection fails or no sliding weight lies in the hull there.
bool Integrator::continue_after_zeno(int surface) {
  const double tz = r_.zeno_time;
  if (!(tz >= t_) || !(tz < opt_.t_end)) return false;
  unsigned S = mode_.sliding;
  const std::size_t W = static_cast<std::size_t>(opt_.zeno_window) + 3;
  for (std::size_t i = event_surfaces_.size() - W; i < event_surfaces_.size(); ++i)
    if (event_surfaces_[i] >= 0) S |= 1u << event_surfaces_[i];
  const auto xp = project_onto(sys_, S, tz, x_);
  if (!xp) return false;
  SlidingOptions so;
  so.find_all = true;
  const SlidingSolution s = compute_sliding(sys_, c_, tz, *xp, mode_.pattern, S, so);
  if (s.status == RootStatus::None) return false;
  std::string on;
  for (int j = 0; j < k_; ++j)
    if (bit(S, j)) on += (on.empty() ? "" : ", ") + std::to_string(j);
  emit(t_, EventKind::Zeno, surface, x_, mode_,
       "accumulating events, extrapolated accumulation time " + shortest_text(tz) +
           ": continued on the sliding set of surfaces {" + on + "}");
  while (opt_.sample_dt > 0 && sample_time(next_sample_) < tz) {  // the gap [t, tz]
    record(sample_time(next_sample_), x_);
    ++next_sample_;
  }
  t_ = tz;
  x_ = *xp;
  mode_.sliding = S;
  mode_.lambda = s.lambda;
  report_entry(surface, S, s, "after the Zeno accumulation");
  r_.zeno_continued = true;
  event_times_.clear();
  event_surfaces_.clear();
  std::fill(fresh_.begin(), fresh_.end(), false);
  return true;
}

EventDrivenResult Integrator::run(const Vec& x0) {
  validate(x0);
  t_ = opt_.t0;
  x_ = x0;
  xt_.resize(sys_.dimension());
  initial_mode();
  // the stepper's own evaluations at the step ends serve the exact rates there: the first
  // call after initialize is at the step's start (x_), the last of an accepted step is the
  // FSAL stage at its end
  auto rhs = [this](const Vec& xs, Vec& dx, double ts) {
    ++r_.counters.rhs_calls;
    field(mode_, ts, xs, dx);
    if (at_start_) ends_.put(ts, dx);
    at_start_ = false;
    last_t_ = ts;
    last_f_ = dx;
  };
  dense_.initialize(x_, t_, capped(opt_.dt0));
  record(t_, x_);
  if (opt_.sample_dt > 0) next_sample_ = 1;

  while (t_ < opt_.t_end) {
    const auto step = dense_.do_step(rhs);
    t0_ = step.first;
    te_ = std::min(step.second, opt_.t_end);
    if (last_t_ == te_) ends_.put(te_, last_f_);
    ++r_.counters.steps;
    const Scan s = scan_step();
    const double stop = s.best_w >= 0 ? s.best_t : te_;
    report_touches(s, stop);
    record_samples(stop);
    if (s.best_w < 0) {
      advance();
      continue;
    }
    // an event at best_t
    ends_.clear();
    t_ = s.best_t;
    x_ = state_at(t_);
    std::fill(fresh_.begin(), fresh_.end(), false);
    const int surface = surface_of(s.best_w);
    if (s.best_w < k_)
      surface_event(s.best_w);
    else
      weight_event(s.best_w);
    event_times_.push_back(t_);
    event_surfaces_.push_back(surface);
    if (zeno_detected()) {
      if (opt_.zeno_continue && continue_after_zeno(surface)) {
        dense_.initialize(x_, t_, capped(opt_.dt0));
        at_start_ = true;
        continue;
      }
      r_.status = RunStatus::Zeno;
      emit(t_, EventKind::Zeno, surface, x_, mode_,
           "accumulating events, extrapolated accumulation time " + shortest_text(r_.zeno_time));
      break;
    }
    if (static_cast<long>(r_.events.size()) >= opt_.max_events) {
      r_.status = RunStatus::MaxEvents;
      emit(t_, EventKind::MaxEvents, -1, x_, mode_, "maximum number of events reached");
      break;
    }
    dense_.initialize(x_, t_, capped(dense_.current_time_step()));
    at_start_ = true;
  }
  r_.t_final = t_;
  r_.x_final = x_;
  r_.final_pattern = mode_.pattern;
  r_.final_sliding = mode_.sliding;
  if (r_.status != RunStatus::Completed) record(t_, x_);
  r_.message = to_string(r_.status);
  return std::move(r_);
}

}  // namespace

EventDrivenResult integrate_event_driven(const DiscontinuousSystem& sys, Construction c,
                                         const Vec& x0, const EventDrivenOptions& opt) {
  Integrator in(sys, c, opt);
  return in.run(x0);
}

}  // namespace asmc::filippov
