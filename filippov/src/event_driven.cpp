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
using Stepper = odeint::runge_kutta_dopri5<Vec, double, Vec, double, odeint::vector_space_algebra>;

struct Mode {
  unsigned pattern = 0, sliding = 0;
  Vec lambda;  // continuation guess for the sliding weights
};

bool bit(unsigned m, int j) {
  return (m >> j) & 1u;
}

/// The mode's field at the two most recent step ends (a step's end is the next one's start),
/// cleared when the mode changes.
class FieldCache {
 public:
  template <class Eval>
  Vec at(double t, const Eval& eval) {
    for (const auto& [te, f] : entries_)
      if (te == t) return f;
    if (entries_.size() == 2) entries_.erase(entries_.begin());
    entries_.emplace_back(t, eval(t));
    return entries_.back().second;
  }
  void clear() { entries_.clear(); }

 private:
  std::vector<std::pair<double, Vec>> entries_;
};

class Integrator {
 public:
  Integrator(const DiscontinuousSystem& sys, Construction c, const EventDrivenOptions& opt)
      : sys_(sys), c_(c), opt_(opt), k_(sys.surface_count()), fresh_(k_, false) {}

  /// The field of `mode` (continuation solve: no hull search, roots nearest the guess).
  void field(const Mode& mode, double t, const Vec& x, Vec& dx) const {
    if (mode.sliding == 0) {
      sys_.field(t, x, mode.pattern, dx);
      return;
    }
    SlidingOptions so;
    so.find_all = false;
    so.guess = &mode.lambda;
    SlidingSolution s = compute_sliding(sys_, c_, t, x, mode.pattern, mode.sliding, so);
    if (s.status == RootStatus::None) {
      // beyond the continuation range (trial stages past an exit): the one-sided field
      sys_.field(t, x, mode.pattern, dx);
      return;
    }
    dx = s.field;
  }

  /// Sliding weights of the mode at x (NaN where none), for the exit witnesses.
  Vec weights(const Mode& mode, double t, const Vec& x) const {
    const int m = std::popcount(mode.sliding);
    SlidingOptions so;
    so.find_all = false;
    so.guess = &mode.lambda;
    SlidingSolution s = compute_sliding(sys_, c_, t, x, mode.pattern, mode.sliding, so);
    if (s.status == RootStatus::None)
      return Vec::Constant(m, std::numeric_limits<double>::quiet_NaN());
    return s.lambda;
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

  EventDrivenResult run(const Vec& x0);

 private:
  /// d/dt of the witness of surface w (signed to be >= 0 inside the mode) given the mode's
  /// field f at (t, x): grad h_w . f + h_t.
  double surface_rate(const Mode& mode, int w, double t, const Vec& x, const Vec& f) const {
    Mat G;
    Vec ht;
    sys_.surface_gradients(t, x, G);
    sys_.surface_rates(t, x, ht);
    const double v = G.row(w).dot(f) + ht(w);
    return bit(mode.pattern, w) ? v : -v;
  }
  /// A bracket [a, b] of an interior minimum of witness w on [t0, t1] where it is positive at
  /// both ends: an interior sample (eight per step) below both ends, or a slope that is
  /// negative at t0 and positive at t1 (exact for surfaces, from the mode's field; for
  /// weights the difference over 1/1024 of the step on the dense interpolant).
  template <class Witness, class SlopeAt>
  std::optional<std::pair<double, double>> minimum_bracket(int w, double t0, double t1, double g0,
                                                           double g1, const Witness& witness,
                                                           const SlopeAt& slope) const {
    constexpr int N = 8;
    double gmin = std::min(g0, g1);
    int imin = -1;
    for (int i = 1; i < N; ++i) {
      const double g = witness(w, t0 + (t1 - t0) * i / N);
      if (g < gmin) {
        gmin = g;
        imin = i;
      }
    }
    if (imin >= 0)
      return std::make_pair(t0 + (t1 - t0) * (imin - 1) / N, t0 + (t1 - t0) * (imin + 1) / N);
    if (slope(w, t0, +1) < 0.0 && slope(w, t1, -1) > 0.0) return std::make_pair(t0, t1);
    return std::nullopt;
  }
  /// The time of the minimum of witness w in [a, b]: for a surface the zero of its rate
  /// (TOMS 748, to ~1e-15) when the rate brackets, else Brent's minimizer on the dense
  /// interpolant (Boost.Math brent_find_minima: time to ~sqrt(eps), value to ~eps).
  template <class Witness, class Rate>
  double locate_minimum(int w, double a, double b, const Witness& witness, const Rate& rate) const {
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
    return boost::math::tools::brent_find_minima(g, a, b, std::numeric_limits<double>::digits,
                                                 iters)
        .first;
  }

  void emit(EventDrivenResult& r, double t, EventKind kind, int j, const Vec& x, const Mode& mode,
            std::string detail = {}) {
    Event e{t, kind, j, x, mode.pattern, mode.sliding, std::move(detail)};
    r.events.push_back(std::move(e));
  }
  /// Enters sliding on j (arrival at h_j = 0 with (2.29)); solves the new mode's weights
  /// over the hull and reports non-uniqueness or a missing weight.
  void enter(EventDrivenResult& r, Mode& mode, int j, double t, const Vec& x);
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
  std::vector<bool> fresh_;
};

void Integrator::enter(EventDrivenResult& r, Mode& mode, int j, double t, const Vec& x) {
  const unsigned old = mode.sliding;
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
    SlidingSolution s = compute_sliding(sys_, c_, t, x, mode.pattern, S, so);
    if (s.status == RootStatus::None) continue;
    // surfaces dropped from the old set leave to the side their weight points to
    for (int i = 0; i < k_; ++i)
      if (bit(old, i) && !bit(sub, i)) {
        ++r.counters.exits;
        fresh_[i] = true;
      }
    if (sub != old)
      emit(r, t, EventKind::NoSlidingWeight, j, x, mode, "joint weight outside the hull");
    mode.sliding = S;
    mode.lambda = s.lambda;
    ++r.counters.entries;
    emit(r, t, EventKind::SlidingEntry, j, x, mode);
    if (s.status == RootStatus::Multiple) {
      ++r.counters.nonunique;
      std::string d = std::to_string(s.roots.size()) + " weights in the hull:";
      for (const Vec& l : s.roots) {
        d += " (";
        for (int a = 0; a < l.size(); ++a) d += (a ? ", " : "") + std::to_string(l(a));
        d += ")";
      }
      emit(r, t, EventKind::NonUnique, j, x, mode, d);
    }
    return;
  }
  emit(r, t, EventKind::NoSlidingWeight, j, x, mode,
       "no weight in the hull even on this surface alone");
}

EventDrivenResult Integrator::run(const Vec& x0) {
  if (!(opt_.t_end > opt_.t0)) throw InputError("t_end", "must be greater than t0");
  if (!(opt_.abs_tol > 0) || !(opt_.rel_tol > 0))
    throw InputError("tolerances", "must be positive");
  if (x0.size() != sys_.dimension())
    throw InputError("x0", "has " + std::to_string(x0.size()) + " components, the system " +
                               std::to_string(sys_.dimension()));
  EventDrivenResult r;
  double t = opt_.t0;
  Vec x = x0;
  Mode mode;
  // initial mode: sides from h(x0); on a surface, (2.29) decides
  Vec h;
  sys_.surfaces(t, x, h);
  for (int j = 0; j < k_; ++j)
    if (h(j) > 0) mode.pattern |= 1u << j;
  for (int j = 0; j < k_; ++j) {
    if (h(j) != 0.0) continue;
    const auto [sm, sp, scale] = sides(mode, j, t, x);
    const double tol = opt_.tangency_tol * scale;
    switch (classify_surface_point(sm, sp, tol)) {
      case SurfaceRegion::AttractingSliding:
        enter(r, mode, j, t, x);
        break;
      case SurfaceRegion::CrossingToPlus:
        mode.pattern |= 1u << j;
        break;
      case SurfaceRegion::CrossingToMinus:
        break;
      case SurfaceRegion::RepellingSliding:
        mode.pattern |= 1u << j;
        emit(r, t, EventKind::RepellingStart, j, x, mode,
             "repelling: the solution is not unique, took h > 0");
        break;
      case SurfaceRegion::Tangent:
        if (sp > 0) mode.pattern |= 1u << j;
        break;
    }
    fresh_[j] = true;
  }

  const double span = opt_.t_end - opt_.t0;
  const double max_dt = opt_.max_dt > 0 ? opt_.max_dt : span / 100.0;
  auto dense = odeint::make_dense_output(opt_.abs_tol, opt_.rel_tol, max_dt, Stepper());
  long* calls = &r.counters.rhs_calls;
  const Integrator* self = this;
  const Mode* live = &mode;
  auto rhs = [self, live, calls](const Vec& xs, Vec& dx, double ts) {
    ++*calls;
    self->field(*live, ts, xs, dx);
  };
  dense.initialize(x, t, std::min(opt_.dt0, max_dt));

  long next_sample = 0;
  auto sample_time = [&](long i) { return opt_.t0 + static_cast<double>(i) * opt_.sample_dt; };
  auto record = [&](double ts, const Vec& xs) {
    r.t.push_back(ts);
    r.x.push_back(xs);
    r.sliding.push_back(mode.sliding);
  };
  if (opt_.sample_dt > 0) {
    record(t, x);
    next_sample = 1;
  } else {
    record(t, x);
  }
  std::vector<double> event_times;
  FieldCache ends;  // the mode's field at the step ends

  while (t < opt_.t_end) {
    const auto step = dense.do_step(rhs);  // no structured binding: lambdas below capture t0
    const double t0 = step.first, t1 = step.second;  // (clang 14, the fuzz preset, cannot)
    ++r.counters.steps;
    const double te = std::min(t1, opt_.t_end);
    Vec xt(sys_.dimension());
    auto state_at = [&](double ts) {
      dense.calc_state(ts, xt);
      return xt;
    };
    // witnesses: g >= 0 inside the current mode
    const int m = std::popcount(mode.sliding);
    std::vector<int> sl;
    for (int j = 0; j < k_; ++j)
      if (bit(mode.sliding, j)) sl.push_back(j);
    auto witness = [&](int w, double ts) -> double {
      const Vec xs = state_at(ts);
      if (w < k_) {
        Vec hh;
        sys_.surfaces(ts, xs, hh);
        return bit(mode.pattern, w) ? hh(w) : -hh(w);
      }
      const int a = (w - k_) / 2;
      const Vec l = weights(mode, ts, xs);
      if (!std::isfinite(l(a))) return -1.0;
      return (w - k_) % 2 == 0 ? l(a) : 1.0 - l(a);
    };
    // touch-and-return of witness w inside the step (both ends on the mode's side)
    struct Touch {
      double t, g, threshold;
    };
    // the witness's rate: exact for surfaces (the mode's field, cached at the step ends)
    auto rate = [&](int w, double ts) {
      const Vec xs = state_at(ts);
      const bool end = ts == t0 || ts == te;
      auto eval = [&](double tt) {
        Vec f;
        ++r.counters.rhs_calls;
        field(mode, tt, xs, f);
        return f;
      };
      return surface_rate(mode, w, ts, xs, end ? ends.at(ts, eval) : eval(ts));
    };
    // the slope at a step end, looking into the step (dir +1 at t0, -1 at the far end)
    auto slope = [&](int w, double ts, int dir) {
      if (w < k_) return rate(w, ts);
      const double d = (te - t0) / 1024.0;
      return dir * (witness(w, ts + dir * d) - witness(w, ts)) / d;
    };
    auto interior_minimum = [&](int w, double ga, double gb) -> std::optional<Touch> {
      const auto b = minimum_bracket(w, t0, te, ga, gb, witness, slope);
      if (!b) return std::nullopt;
      const double tm = locate_minimum(w, b->first, b->second, witness, rate);
      const double gm = witness(w, tm);
      if (w >= k_) return Touch{tm, gm, opt_.touch_tol};  // a weight: dimensionless
      Mat G;
      const Vec xm = state_at(tm);
      sys_.surface_gradients(tm, xm, G);
      return Touch{tm, gm, opt_.touch_tol * (1.0 + G.row(w).norm() * xm.norm())};
    };
    std::vector<std::pair<double, int>> touches;
    double best_t = std::numeric_limits<double>::infinity();
    int best_w = -1;
    const int nw = k_ + 2 * m;
    for (int w = 0; w < nw; ++w) {
      if (w < k_ && bit(mode.sliding, w)) continue;
      const double g1 = witness(w, te);
      double a = t0;
      double ga = witness(w, t0);
      if (!(g1 < 0.0)) {
        if (!(ga > 0.0) || !(g1 > 0.0)) continue;
        const auto tm = interior_minimum(w, ga, g1);
        if (!tm || tm->g > tm->threshold) continue;
        if (tm->g >= -tm->threshold) {
          touches.emplace_back(tm->t, w);
          continue;
        }
        // a double crossing hidden inside the step: the first one is the event
        boost::uintmax_t iters = 200;
        auto g = [&](double ts) { return witness(w, ts); };
        const auto root = boost::math::tools::toms748_solve(
            g, t0, tm->t, ga, tm->g, boost::math::tools::eps_tolerance<double>(52), iters);
        if (root.second < best_t) {
          best_t = root.second;
          best_w = w;
        }
        continue;
      }
      const int surf = w < k_ ? w : sl[(w - k_) / 2];
      if (!(ga > 0.0)) {
        // just switched on this witness: find where it is positive first
        bool found = false;
        for (int i = 1; i < 16 && !found; ++i) {
          const double ts = t0 + (te - t0) * i / 16.0;
          const double g = witness(w, ts);
          if (g > 0.0) {
            a = ts;
            ga = g;
            found = true;
          }
        }
        if (!found && w < k_ && rate(w, t0) > 0.0) {
          // positive only for less than a sixteenth of the step (a narrow graze): its maximum
          boost::uintmax_t it = 200;
          auto neg = [&](double ts) { return -witness(w, ts); };
          const auto mx = boost::math::tools::brent_find_minima(
              neg, t0, te, std::numeric_limits<double>::digits, it);
          if (-mx.second > 0.0) {
            a = mx.first;
            ga = -mx.second;
            found = true;
          }
        }
        if (!found) {
          if (fresh_[surf] && t0 < best_t) {
            best_t = t0;
            best_w = w;
          }
          continue;
        }
        // the crossing must come after a
        if (!(witness(w, te) < 0.0)) continue;
      }
      boost::uintmax_t iters = 200;
      auto g = [&](double ts) { return witness(w, ts); };
      auto root = boost::math::tools::toms748_solve(
          g, a, te, ga, g1, boost::math::tools::eps_tolerance<double>(52), iters);
      const double tr = root.second;  // the end where g <= 0: just past the event
      if (tr < best_t) {
        best_t = tr;
        best_w = w;
      }
    }
    const double stop = best_w >= 0 ? best_t : te;
    std::sort(touches.begin(), touches.end());
    for (const auto& [tt, w] : touches) {
      if (tt >= stop) break;
      if (w < k_) {
        ++r.counters.touches;
        emit(r, tt, EventKind::Touch, w, state_at(tt), mode,
             "touch-and-return: h reaches 0 tangentially, no sign change");
        continue;
      }
      ++r.counters.weight_touches;
      const bool one = (w - k_) % 2 == 1;
      emit(r, tt, EventKind::WeightTouch, sl[(w - k_) / 2], state_at(tt), mode,
           one ? "sliding weight touches 1 and returns: sliding continues"
               : "sliding weight touches 0 and returns: sliding continues");
    }
    if (opt_.sample_dt > 0) {
      while (sample_time(next_sample) <= stop && sample_time(next_sample) < opt_.t_end) {
        record(sample_time(next_sample), state_at(sample_time(next_sample)));
        ++next_sample;
      }
    }
    if (best_w < 0) {
      t = te;
      x = state_at(te);
      if (!x.allFinite()) throw NumericalFailure("state not finite at t = " + std::to_string(t));
      if (opt_.sample_dt <= 0 || t >= opt_.t_end) record(t, x);
      if (mode.sliding) {
        Vec hh;
        sys_.surfaces(t, x, hh);
        for (int j : sl) r.max_drift = std::max(r.max_drift, std::abs(hh(j)));
        const Vec l = weights(mode, t, x);
        if (l.allFinite()) mode.lambda = l;
      }
      std::fill(fresh_.begin(), fresh_.end(), false);
      continue;
    }
    // an event at best_t
    ends.clear();
    t = best_t;
    x = state_at(t);
    std::fill(fresh_.begin(), fresh_.end(), false);
    if (best_w < k_) {
      const int j = best_w;
      const bool from_plus = bit(mode.pattern, j);
      const auto [sm, sp, scale] = sides(mode, j, t, x);
      const double arrive = from_plus ? sp : sm;  // < 0 from plus / > 0 from minus when arriving
      const double tol = opt_.tangency_tol * scale;
      const SurfaceRegion reg = classify_surface_point(sm, sp, tol);
      if (reg == SurfaceRegion::AttractingSliding) {
        enter(r, mode, j, t, x);
      } else if ((reg == SurfaceRegion::CrossingToPlus && !from_plus) ||
                 (reg == SurfaceRegion::CrossingToMinus && from_plus)) {
        mode.pattern ^= 1u << j;
        ++r.counters.crossings;
        emit(r, t, EventKind::Crossing, j, x, mode);
      } else if (std::abs(arrive) <= tol && (from_plus ? sm > tol : sp < -tol)) {
        // tangential arrival where the other side pushes back: sliding boundary (lambda 0 or 1)
        enter(r, mode, j, t, x);
      } else if (std::abs(arrive) <= tol) {
        // h_j changed sign (that is how the event was found) with zero normal velocity: an
        // odd-order tangency, the solution passes to the other side
        mode.pattern ^= 1u << j;
        ++r.counters.grazings;
        emit(r, t, EventKind::Grazing, j, x, mode, "tangential crossing (zero normal velocity)");
      } else {
        // the arrival side points away (numerically a graze): cross to the side the field points
        mode.pattern ^= 1u << j;
        ++r.counters.grazings;
        emit(r, t, EventKind::Grazing, j, x, mode,
             "arrival against its own field: treated as a crossing");
      }
      fresh_[j] = true;
    } else {
      const int a = (best_w - k_) / 2;
      const int j = sl[a];
      const bool to_plus =
          (best_w - k_) % 2 == 1;  // lambda reached 1: the f_2 (h > 0) field is tangent
      mode.sliding &= ~(1u << j);
      mode.pattern = to_plus ? (mode.pattern | (1u << j)) : (mode.pattern & ~(1u << j));
      resolve(mode, t, x);
      ++r.counters.exits;
      emit(r, t, EventKind::SlidingExit, j, x, mode,
           to_plus ? "weight 1: leaves to h > 0" : "weight 0: leaves to h < 0");
      fresh_[j] = true;
    }
    event_times.push_back(t);
    // Zeno: consecutive event spacings shrinking geometrically (per two events, which covers
    // alternating surfaces)
    const std::size_t ne = event_times.size();
    const std::size_t W = static_cast<std::size_t>(opt_.zeno_window);
    if (ne >= W + 3) {
      bool shrinking = true;
      for (std::size_t i = ne - W; i < ne && shrinking; ++i) {
        const double d = event_times[i] - event_times[i - 1],
                     d2 = event_times[i - 2] - event_times[i - 3];
        shrinking = d > 0 && d2 > 0 && d <= opt_.zeno_ratio * d2;
      }
      if (shrinking) {
        // the spacings form two interleaved geometric sequences of ratio q (one per
        // alternating surface or half-cycle): the remaining time is q (dn + dn1) / (1 - q)
        const double dn = event_times[ne - 1] - event_times[ne - 2];
        const double dn1 = event_times[ne - 2] - event_times[ne - 3];
        const double dn2 = event_times[ne - 3] - event_times[ne - 4];
        const double q = dn / dn2;
        r.zeno_time = t + q * (dn + dn1) / (1.0 - q);
        r.status = RunStatus::Zeno;
        emit(r, t, EventKind::Zeno, best_w < k_ ? best_w : sl[(best_w - k_) / 2], x, mode,
             "accumulating events, extrapolated accumulation time " + std::to_string(r.zeno_time));
        break;
      }
    }
    if (static_cast<long>(r.events.size()) >= opt_.max_events) {
      r.status = RunStatus::MaxEvents;
      emit(r, t, EventKind::MaxEvents, -1, x, mode, "maximum number of events reached");
      break;
    }
    dense.initialize(x, t, std::min(dense.current_time_step(), max_dt));
  }
  r.t_final = t;
  r.x_final = x;
  r.final_pattern = mode.pattern;
  r.final_sliding = mode.sliding;
  if (r.status != RunStatus::Completed) record(t, x);
  r.message = to_string(r.status);
  return r;
}

}  // namespace

EventDrivenResult integrate_event_driven(const DiscontinuousSystem& sys, Construction c,
                                         const Vec& x0, const EventDrivenOptions& opt) {
  Integrator in(sys, c, opt);
  return in.run(x0);
}

}  // namespace asmc::filippov
