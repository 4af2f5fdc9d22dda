// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Event-driven integration of a discontinuous system (the `ideal` mode of sim/): exact
/// sliding, no chattering. Boost.Odeint dense-output Dormand-Prince 5(4) between events;
/// every surface and every sliding weight is a witness function, its zero located with
/// TOMS 748 on the dense interpolant (time to ~1e-15 relative of the interpolant).
///
/// Modes: a sign pattern (which side of each surface) and a sliding set S. At a zero of
/// h_j the two one-sided normal velocities decide (2.29): crossing (flip the side),
/// attracting sliding (j joins S; the sliding field comes from constructions.hpp), or
/// grazing (tangential crossing). An interior minimum of a witness (surface or sliding
/// weight) inside a step reaching 0 without a sign change at the step ends is a
/// touch-and-return (`touch` of a surface, `weight_touch` of a weight: reported, mode kept),
/// or, when it goes below 0, a double crossing or an exit hidden in the step (located and
/// processed). Such minima are bracketed by eight samples per step or, for a surface, by its
/// exact rate changing sign between the step ends (so a graze narrower than any sample
/// spacing is not missed), and located by TOMS 748 on the rate or Brent's minimizer. While sliding,
/// lambda_j leaving [0,1] is a sliding exit to the side whose field has become tangent (lambda_j =
/// 0: h_j < 0 side). A run stops on a Zeno accumulation (events whose spacing shrinks
/// geometrically, the accumulation time extrapolated; by default it continues on the sliding set
/// after the accumulation point) or on the maximum number of events, and says so.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "asmc/filippov/constructions.hpp"
#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

enum class EventKind {
  Crossing,         ///< h_j changed sign, the solution passed through
  SlidingEntry,     ///< h_j = 0 reached where (2.29) holds: j joins the sliding set
  SlidingExit,      ///< a sliding weight reached 0 or 1: j leaves the sliding set
  Grazing,          ///< h_j changed sign with (nearly) zero normal velocity: a tangential crossing
  Touch,            ///< touch-and-return: h_j reached 0 tangentially without changing sign
  WeightTouch,      ///< a sliding weight reached 0 or 1 and returned inside: sliding goes on
  NonUnique,        ///< several sliding weights in the hull at an entry (codimension > 1, or Utkin)
  NoSlidingWeight,  ///< attracting by (2.29) but no weight in the hull: surfaces dropped
  RepellingStart,   ///< started on a repelling part of a surface: a side was chosen (plus)
  Zeno,             ///< accumulating events: the run stops, see zeno_time
  MaxEvents         ///< the maximum number of events was reached: the run stops
};
std::string to_string(EventKind k);

struct Event {
  double t = 0.0;
  EventKind kind = EventKind::Crossing;
  int surface = -1;
  Vec x;
  unsigned pattern = 0, sliding = 0;  ///< the mode after the event
  std::string detail;
  /// with EventDrivenOptions::filippov_sets, sliding entries on an intersection (2 to 4
  /// surfaces): Filippov's set of sliding vectors there (constructions.hpp), whichever
  /// construction is followed
  std::optional<FilippovSet> filippov_set;
};

struct Counters {
  long steps = 0, rhs_calls = 0, crossings = 0, entries = 0, exits = 0, grazings = 0, nonunique = 0,
       touches = 0, weight_touches = 0;
};

enum class RunStatus { Completed, Zeno, MaxEvents };
std::string to_string(RunStatus s);

struct EventDrivenOptions {
  double t0 = 0.0, t_end = 1.0;
  double abs_tol = 1e-12, rel_tol = 1e-12;
  double dt0 = 1e-4;
  /// largest step; 0 (the default): no cap, error control and event location decide the
  /// steps (touches and double crossings inside a step are bracketed by samples and exact
  /// rates, docs/filippov.md, so a long step does not hide them)
  double max_dt = 0.0;
  /// uniform output grid (0: record the state at every step end)
  double sample_dt = 0.0;
  long max_events = 100000;
  /// Zeno: this many consecutive events whose spacing shrinks by the ratio below
  int zeno_window = 24;
  double zeno_ratio = 0.98;
  /// after a Zeno accumulation, continue on the sliding set of the surfaces the accumulating
  /// events were on (the state projected onto it at the extrapolated accumulation time), as
  /// the Filippov solution does; false: stop there with status Zeno
  bool zeno_continue = true;
  /// record the sliding weights at every sample (EventDrivenResult::lambda; one weight solve
  /// per sample while sliding)
  bool record_weights = false;
  /// attach Filippov's set (compute_filippov_set: 2^m corner field evaluations) to every
  /// sliding entry into an intersection of 2 to 4 surfaces (Event::filippov_set)
  bool filippov_sets = false;
  /// normal velocities below this times |grad h_j| max(|f_1|, |f_2|) count as zero (tangency)
  double tangency_tol = 1e-9;
  /// touch-and-return: an interior minimum of |h_j| within a step counts as a touch (h_j = 0
  /// without a sign change) when it is below touch_tol (1 + |grad h_j| |x|); below minus that
  /// it is a double crossing hidden inside the step, located like any other crossing
  double touch_tol = 1e-9;
};

struct EventDrivenResult {
  RunStatus status = RunStatus::Completed;
  double t_final = 0.0;
  Vec x_final;
  unsigned final_pattern = 0, final_sliding = 0;
  std::vector<double> t;  ///< samples
  std::vector<Vec> x;
  std::vector<unsigned> sliding;  ///< sliding set at each sample
  /// with record_weights, the weight of each surface at each sample (k entries): lambda_j
  /// (2.31)/(2.36) of the followed construction on the sliding surfaces, NaN on the others
  std::vector<Vec> lambda;
  std::vector<Event> events;
  Counters counters;
  double zeno_time = std::numeric_limits<double>::quiet_NaN();  ///< extrapolated accumulation time
  bool zeno_continued = false;  ///< the run went on past the accumulation on the sliding set
  double max_drift = 0.0;       ///< largest |h_j| on a sliding surface at a step end
  std::string message;
};

/// Integrates from x0 at opt.t0 to opt.t_end with the sliding field of construction c.
/// Throws InputError for inconsistent options (t_end <= t0, non-positive tolerances) or a
/// state of the wrong dimension; NumericalFailure if the state becomes non-finite.
EventDrivenResult integrate_event_driven(const DiscontinuousSystem& sys, Construction c,
                                         const Vec& x0, const EventDrivenOptions& opt);

}  // namespace asmc::filippov
