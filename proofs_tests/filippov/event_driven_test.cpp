// SPDX-License-Identifier: GPL-3.0-or-later
// Event-driven sliding against closed forms derived by hand (docs/filippov.md gives the
// derivations): event times and states to 1e-9 or better.
#include <cmath>
#include <numbers>

#include "asmc/filippov/event_driven.hpp"
#include "asmc/filippov/regularization.hpp"
#include "asmc_test/rc.hpp"
#include "systems.hpp"

using namespace asmc::filippov;
using asmc_test::input_system;
using asmc_test::piecewise_system;

namespace {
EventDrivenOptions options(double t_end) {
  EventDrivenOptions o;
  o.t_end = t_end;
  return o;
}
Vec v2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}
std::vector<const Event*> of_kind(const EventDrivenResult& r, EventKind k) {
  std::vector<const Event*> v;
  for (const auto& e : r.events)
    if (e.kind == k) v.push_back(&e);
  return v;
}
}  // namespace

TEST_CASE("(2.30) scalar relay with ramp forcing: entry, sliding, exit at weight 1",
          "[eq2.30][eq2.31][filippov]") {
  // x' = -sign(x) + t/4, x(0) = 1. Reaches 0 at t1 = 4 - 2 sqrt(2); slides with weight
  // (1 + t/4)/2 (2.31) until it reaches 1 at t = 4; then x = (t - 4)^2 / 8.
  auto input = make_formula_system(
      input_system({"x"}, {"x"}, {"u + c*t"}, {"u"}, {{"1", "-1"}}, {{"c", 0.25}}));
  auto pieces = make_formula_system(piecewise_system({"x"}, {"x"}, {{"1 + t/4"}, {"-1 + t/4"}}));
  const double t1 = 4 - 2 * std::sqrt(2.0);
  for (auto* sys : {input.get(), pieces.get()}) {
    for (Construction c : {Construction::Filippov, Construction::Utkin}) {
      if (c == Construction::Utkin && !sys->has_inputs()) continue;
      auto o = options(6.0);
      o.sample_dt = 0.5;
      const auto r = integrate_event_driven(*sys, c, Vec::Ones(1), o);
      REQUIRE(r.status == RunStatus::Completed);
      REQUIRE(r.events.size() == 2);
      CHECK(r.events[0].kind == EventKind::SlidingEntry);
      CHECK(std::abs(r.events[0].t - t1) < 1e-12);
      CHECK(r.events[1].kind == EventKind::SlidingExit);
      CHECK(std::abs(r.events[1].t - 4.0) < 1e-9);
      CHECK(r.events[1].pattern == 1u);  // left to h > 0
      CHECK(std::abs(r.x_final(0) - 0.5) < 1e-9);
      CHECK(r.counters.entries == 1);
      CHECK(r.counters.exits == 1);
      CHECK(r.counters.crossings == 0);
      // on the surface while sliding
      for (std::size_t i = 0; i < r.t.size(); ++i)
        if (r.t[i] > t1 + 1e-6 && r.t[i] < 4.0 - 1e-6) {
          CHECK(std::abs(r.x[i](0)) < 1e-12);
          CHECK(r.sliding[i] == 1u);
        }
    }
  }
}

TEST_CASE("(2.30) dry friction on a belt: slip, stick (sliding), slip",
          "[eq2.30][eq2.29][filippov]") {
  // x'' = -x - sign(v - 1/2): from rest, x = 1 - cos t until v = sin t = 1/2 at pi/6;
  // sticks (v = 1/2) while |x| < 1, i.e. until t2 = pi/6 + sqrt(3); slips again with
  // x = 1 + sin(t - t2)/2, v = cos(t - t2)/2.
  auto sys =
      make_formula_system(input_system({"x", "v"}, {"v - vb"}, {"v", "-k*x + u"}, {"u"},
                                       {{"mu", "-mu"}}, {{"k", 1.0}, {"mu", 1.0}, {"vb", 0.5}}));
  CHECK(sys->affine_in_inputs());
  const double pi = std::numbers::pi, t1 = pi / 6, t2 = pi / 6 + std::sqrt(3.0);
  for (Construction c : {Construction::Filippov, Construction::Utkin}) {
    const auto r = integrate_event_driven(*sys, c, Vec::Zero(2), options(t2 + pi));
    REQUIRE(r.status == RunStatus::Completed);
    REQUIRE(r.events.size() == 2);
    CHECK(r.events[0].kind == EventKind::SlidingEntry);
    CHECK(std::abs(r.events[0].t - t1) < 1e-10);
    CHECK(std::abs(r.events[0].x(0) - (1 - std::sqrt(3.0) / 2)) < 1e-10);
    CHECK(r.events[1].kind == EventKind::SlidingExit);
    CHECK(std::abs(r.events[1].t - t2) < 1e-9);
    CHECK(std::abs(r.events[1].x(0) - 1.0) < 1e-10);
    CHECK(r.events[1].pattern == 0u);  // weight 0: slips with v < vb
    CHECK(std::abs(r.x_final(0) - 1.0) < 1e-9);
    CHECK(std::abs(r.x_final(1) + 0.5) < 1e-9);
  }
}

TEST_CASE("(2.35) vs (2.33): quadratic in u, the trajectories differ as derived",
          "[eq2.35][eq2.33][filippov]") {
  // f = (u + 1/2, u^2 + u), x(0) = (-1, 0): reaches x1 = 0 at t = 2/3 with x2 = 4/3, then
  // Filippov slides with x2' = 1/2, Utkin with x2' = -1/4: x2(2) = 2 and 1.
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u + 1/2", "u^2 + u"}, {"u"}, {{"1", "-1"}}));
  const Vec x0 = (Vec(2) << -1.0, 0.0).finished();
  const auto F = integrate_event_driven(*sys, Construction::Filippov, x0, options(2.0));
  const auto U = integrate_event_driven(*sys, Construction::Utkin, x0, options(2.0));
  for (const auto* r : {&F, &U}) {
    REQUIRE(r->events.size() == 1);
    CHECK(r->events[0].kind == EventKind::SlidingEntry);
    CHECK(std::abs(r->events[0].t - 2.0 / 3.0) < 1e-12);
    CHECK(std::abs(r->x_final(0)) < 1e-12);
  }
  CHECK(std::abs(F.x_final(1) - 2.0) < 1e-10);
  CHECK(std::abs(U.x_final(1) - 1.0) < 1e-10);
}

TEST_CASE("codim 2: partial sliding, then sliding on the intersection",
          "[codim2][eq2.36][filippov]") {
  // x1' = u1 + 1/2, x2' = u2 - 1/2, x3' = u1 + 2 u2, u_j = -sign(x_j), x(0) = (1, 2, 0).
  // x2 reaches 0 first (t = 4/3, x = (1/3, 0, -4)), slides on it with u2 = 1/2 (x3' = 0);
  // x1 reaches 0 at t = 2: sliding on both, u = (-1/2, 1/2), x3' = 1/2; x3(3) = -7/2.
  auto sys = make_formula_system(input_system({"x1", "x2", "x3"}, {"x1", "x2"},
                                              {"u1 + 1/2", "u2 - 1/2", "u1 + 2*u2"}, {"u1", "u2"},
                                              {{"1", "-1"}, {"1", "-1"}}));
  const Vec x0 = (Vec(3) << 1.0, 2.0, 0.0).finished();
  for (Construction c : {Construction::Filippov, Construction::Utkin}) {
    const auto r = integrate_event_driven(*sys, c, x0, options(3.0));
    REQUIRE(r.status == RunStatus::Completed);
    const auto entries = of_kind(r, EventKind::SlidingEntry);
    REQUIRE(entries.size() == 2);
    CHECK(entries[0]->surface == 1);
    CHECK(std::abs(entries[0]->t - 4.0 / 3.0) < 1e-12);
    CHECK(std::abs(entries[0]->x(0) - 1.0 / 3.0) < 1e-12);
    CHECK(std::abs(entries[0]->x(2) + 4.0) < 1e-12);
    CHECK(entries[1]->surface == 0);
    CHECK(std::abs(entries[1]->t - 2.0) < 1e-12);
    CHECK(entries[1]->sliding == 3u);
    CHECK(of_kind(r, EventKind::NonUnique).empty());
    CHECK(std::abs(r.x_final(2) + 3.5) < 1e-10);
    CHECK(r.x_final.head(2).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("Zeno: twisting x'' = -2 sign(x) - sign(x') accumulates at the closed-form time",
          "[zeno][filippov]") {
  // Each half-turn scales the speed by q = sqrt((a-b)/(a+b)) and lasts v (1/(a+b) + q/(a-b)):
  // total time v0 (1/(a+b) + q/(a-b)) / (1 - q).
  auto sys = make_formula_system(piecewise_system(
      {"x", "v"}, {"x", "v"}, {{"v", "a + b"}, {"v", "-a + b"}, {"v", "a - b"}, {"v", "-a - b"}},
      {{"a", 2.0}, {"b", 1.0}}));
  const double a = 2, b = 1, q = std::sqrt((a - b) / (a + b));
  const double t_acc = (1 / (a + b) + q / (a - b)) / (1 - q);
  const Vec x0 = (Vec(2) << 0.0, 1.0).finished();
  auto stop = options(5.0);
  stop.zeno_continue = false;
  const auto r = integrate_event_driven(*sys, Construction::Filippov, x0, stop);
  REQUIRE(r.status == RunStatus::Zeno);
  CHECK_FALSE(r.zeno_continued);
  CHECK(r.events.back().kind == EventKind::Zeno);
  CHECK(std::abs(r.zeno_time - t_acc) < 1e-9);
  CHECK(r.t_final < t_acc);
  CHECK(r.counters.crossings >= 24);
  // the event's text carries the time in full (shortest round trip), not 6 digits
  const std::string& d = r.events.back().detail;
  const auto at = d.find("time ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(d.substr(at + 5)) == r.zeno_time);
  // first crossing of v = 0 at t = 1/3, of x = 0 at 1/3 + q
  REQUIRE(r.events.size() > 2);
  CHECK(std::abs(r.events[0].t - 1.0 / 3.0) < 1e-12);
  CHECK(r.events[0].surface == 1);
  CHECK(std::abs(r.events[1].t - (1.0 / 3.0 + q)) < 1e-12);
  // the guard: with Zeno detection off, the maximum number of events stops the run
  auto o = options(5.0);
  o.zeno_window = 1000000;
  o.max_events = 40;
  const auto m = integrate_event_driven(*sys, Construction::Filippov, x0, o);
  CHECK(m.status == RunStatus::MaxEvents);
  CHECK(m.events.size() == 41);
  CHECK(m.events.back().kind == EventKind::MaxEvents);
}

TEST_CASE("Zeno continuation: twisting goes on at the origin after the accumulation time",
          "[zeno][filippov]") {
  // The Filippov solution reaches the origin at t_acc (closed form above) and stays there:
  // at x = v = 0 the hull {(0, +-a +- b)} contains 0 (a > b), sliding on both surfaces.
  auto pieces = make_formula_system(piecewise_system(
      {"x", "v"}, {"x", "v"}, {{"v", "a + b"}, {"v", "-a + b"}, {"v", "a - b"}, {"v", "-a - b"}},
      {{"a", 2.0}, {"b", 1.0}}));
  auto inputs =
      make_formula_system(input_system({"x", "v"}, {"x", "v"}, {"v", "u1 + u2"}, {"u1", "u2"},
                                       {{"a", "-a"}, {"b", "-b"}}, {{"a", 2.0}, {"b", 1.0}}));
  const double q = std::sqrt(1.0 / 3.0), t_acc = (1.0 / 3.0 + q) / (1 - q);
  const Vec x0 = (Vec(2) << 0.0, 1.0).finished();
  struct Case {
    const DiscontinuousSystem* sys;
    Construction c;
  };
  for (const Case& k :
       {Case{pieces.get(), Construction::Filippov}, Case{inputs.get(), Construction::Filippov},
        Case{inputs.get(), Construction::Utkin}}) {
    auto o = options(5.0);
    o.sample_dt = 0.01;
    const auto r = integrate_event_driven(*k.sys, k.c, x0, o);
    INFO(to_string(k.c) << (k.sys->has_inputs() ? " input form" : " pieces"));
    REQUIRE(r.status == RunStatus::Completed);
    CHECK(r.zeno_continued);
    CHECK(std::abs(r.zeno_time - t_acc) < 1e-12);
    CHECK(r.t_final == 5.0);
    CHECK(r.final_sliding == 3u);
    CHECK(r.x_final.cwiseAbs().maxCoeff() < 1e-12);
    const auto z = of_kind(r, EventKind::Zeno);
    REQUIRE(z.size() == 1);
    const auto entries = of_kind(r, EventKind::SlidingEntry);
    REQUIRE(entries.size() == 1);
    CHECK(entries[0]->t == r.zeno_time);
    CHECK(entries[0]->sliding == 3u);
    // every sample past the accumulation sits at the origin, sliding on both surfaces
    int after = 0;
    for (std::size_t i = 0; i < r.t.size(); ++i)
      if (r.t[i] > t_acc) {
        ++after;
        CHECK(r.x[i].cwiseAbs().maxCoeff() < 1e-12);
        CHECK(r.sliding[i] == 3u);
      }
    CHECK(after >= 280);  // (5 - 2.1547) / 0.01 samples
  }
}

TEST_CASE("property (2.34)=(2.36): random affine-in-u systems, Filippov run == Utkin run",
          "[eq2.34][filippov]") {
  rc::prop("trajectories agree to integration tolerance", [] {
    const Vec p = *asmc_test::vector_in(5, -1.0, 1.0);
    const Vec x0 = *asmc_test::vector_in(2, -1.0, 1.0);
    std::vector<std::pair<std::string, double>> params;
    for (int i = 0; i < 5; ++i) params.push_back({"p" + std::to_string(i), p(i)});
    params.push_back({"K", 2.0 + p(4)});
    auto sys = make_formula_system(input_system({"x1", "x2"}, {"x2 + (3/2 + p3)*x1"},
                                                {"x2", "p0*x1 + p1*sin(x2) + (1 + p2*cos(x1)/2)*u"},
                                                {"u"}, {{"K", "-K"}}, params));
    auto o = options(3.0);
    o.sample_dt = 0.05;
    const auto F = integrate_event_driven(*sys, Construction::Filippov, x0, o);
    const auto U = integrate_event_driven(*sys, Construction::Utkin, x0, o);
    RC_ASSERT(F.status == U.status);
    RC_ASSERT(F.events.size() == U.events.size());
    RC_ASSERT(F.t.size() == U.t.size());
    double d = 0;
    for (std::size_t i = 0; i < F.t.size(); ++i)
      d = std::max(d, (F.x[i] - U.x[i]).cwiseAbs().maxCoeff());
    RC_ASSERT(d < 1e-8);
  });
}

namespace {
/// Events of two runs: the same kinds on the same surfaces, times within tol.
void require_same_events(const EventDrivenResult& F, const EventDrivenResult& U, double tol) {
  RC_ASSERT(F.events.size() == U.events.size());
  for (std::size_t i = 0; i < F.events.size(); ++i) {
    RC_ASSERT(F.events[i].kind == U.events[i].kind);
    RC_ASSERT(F.events[i].surface == U.events[i].surface);
    RC_ASSERT(std::abs(F.events[i].t - U.events[i].t) <= tol);
  }
}
}  // namespace

TEST_CASE("touch rule: affine systems give the same event list in both constructions",
          "[eq2.34][filippov][touch]") {
  // jointly affine f(t, x, u): Filippov's and Utkin's fields coincide identically, so the two
  // runs must report the same events (kinds, surfaces; times to 1e-12). The ramp forcing c t
  // makes sliding end with lambda reaching 0 or 1, where the solution leaves the surface
  // tangentially (h has a double zero at the exit: the case where a rounding-level dip after
  // the exit was reported as a `touch` in one construction only).
  rc::prop("same kinds, surfaces, times", [] {
    const Vec p = *asmc_test::vector_in(4, -1.0, 1.0);
    const Vec x0 = *asmc_test::vector_in(2, -1.0, 1.0);
    std::vector<std::pair<std::string, double>> params;
    for (int i = 0; i < 4; ++i) params.push_back({"p" + std::to_string(i), p(i)});
    auto sys = make_formula_system(input_system(
        {"x1", "x2"}, {"x1"}, {"u + p0*t + p1*x2", "p2 + p3*u"}, {"u"}, {{"1", "-1"}}, params));
    auto o = options(4.0);
    o.sample_dt = 0.05;
    const auto F = integrate_event_driven(*sys, Construction::Filippov, x0, o);
    const auto U = integrate_event_driven(*sys, Construction::Utkin, x0, o);
    RC_ASSERT(F.status == U.status);
    require_same_events(F, U, 1e-12);
  });
  SECTION("the ramp relay (test problem 1) and the weight touch (test problem 9)") {
    auto ramp = make_formula_system(input_system({"x"}, {"x"}, {"u + t/4"}, {"u"}, {{"1", "-1"}}));
    auto touch = make_formula_system(
        input_system({"x"}, {"x"}, {"u + 1 - (t - 2)^2/4"}, {"u"}, {{"1", "-1"}}));
    for (double max_dt : {0.0, 0.7, 5.0}) {
      auto o = options(6.0);
      o.max_dt = max_dt;
      for (const auto& [sys, x] :
           {std::make_pair(ramp.get(), 1.0), std::make_pair(touch.get(), 0.0)}) {
        const auto F = integrate_event_driven(*sys, Construction::Filippov, Vec::Constant(1, x), o);
        const auto U = integrate_event_driven(*sys, Construction::Utkin, Vec::Constant(1, x), o);
        INFO("max_dt " << max_dt << " x0 " << x);
        REQUIRE(F.events.size() == U.events.size());
        CHECK(of_kind(F, EventKind::Touch).empty());
        for (std::size_t i = 0; i < F.events.size(); ++i) {
          CHECK(F.events[i].kind == U.events[i].kind);
          CHECK(std::abs(F.events[i].t - U.events[i].t) <= 1e-12);
        }
      }
    }
  }
}

TEST_CASE("regularizations: hysteresis -> Filippov, boundary layer -> Utkin",
          "[eq2.33][eq2.35][filippov]") {
  // the quadratic example: Filippov x2(2) = 2, Utkin x2(2) = 1
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u + 1/2", "u^2 + u"}, {"u"}, {{"1", "-1"}}));
  const Vec x0 = (Vec(2) << -1.0, 0.0).finished();
  double last_b = 1e9;
  for (double w : {1e-1, 1e-2, 1e-3}) {
    const auto H = integrate_hysteresis(*sys, x0, w, 0.0, 2.0);
    const auto B = integrate_boundary_layer(*sys, x0, w, 0.0, 2.0);
    const double eh = std::abs(H.x_final(1) - 2.0), eb = std::abs(B.x_final(1) - 1.0);
    // on the relay values u = +-1, x2' = u^2 + u = x1' + 1/2, so x2 = x1 + t/2 + 1 exactly
    // and the hysteresis error is |x1(2)| <= width
    CHECK(eh <= w * (1 + 1e-9));
    CHECK(eb < last_b);
    CHECK(eb < 4 * w);                          // O(width)
    CHECK(std::abs(H.x_final(1) - 1.0) > 0.9);  // far from the other solution
    CHECK(std::abs(B.x_final(1) - 2.0) > 0.9);
    CHECK(H.switches > 0);
    last_b = eb;
  }
}

TEST_CASE("(2.29) repelling start: the non-uniqueness is reported, a side is taken",
          "[eq2.29][filippov]") {
  // x' = sign(x) from x = 0: sigma_minus = -1 < 0 < 1 = sigma_plus, both x = t and x = -t are
  // solutions
  auto sys = make_formula_system(piecewise_system({"x"}, {"x"}, {{"-1"}, {"1"}}));
  const auto r = integrate_event_driven(*sys, Construction::Filippov, Vec::Zero(1), options(1.0));
  REQUIRE(r.events.size() == 1);
  CHECK(r.events[0].kind == EventKind::RepellingStart);
  CHECK(std::abs(r.x_final(0) - 1.0) < 1e-12);
}

TEST_CASE("tangential crossing (zero normal velocity) is a grazing event", "[filippov]") {
  // x1' = 1, x2' = -3 (x1 - 1)^2, x(0) = (0, 1): x2 = -(t - 1)^3 crosses x2 = 0 at t = 1 with
  // zero speed (a triple zero: the event time is only determined to ~(1e-16)^(1/3))
  auto sys = make_formula_system(
      piecewise_system({"x1", "x2"}, {"x2"}, {{"1", "-3*(x1 - 1)^2"}, {"1", "-3*(x1 - 1)^2"}}));
  const Vec x0 = (Vec(2) << 0.0, 1.0).finished();
  const auto r = integrate_event_driven(*sys, Construction::Filippov, x0, options(2.0));
  REQUIRE(r.status == RunStatus::Completed);
  REQUIRE(r.events.size() == 1);
  CHECK(r.events[0].kind == EventKind::Grazing);
  CHECK(std::abs(r.events[0].t - 1.0) < 1e-4);
  CHECK(r.events[0].pattern == 0u);
  CHECK(r.counters.grazings == 1);
  CHECK(std::abs(r.x_final(1) + 1.0) < 1e-9);
}

TEST_CASE("(2.36) Utkin entry with three equivalent controls: reported, first selected",
          "[eq2.36][filippov]") {
  // x1' = u^3 - u/4, x2' = u, u = 1 below x1 = 0, -1 above; x(0) = (-1, 0): entry at t = 4/3,
  // x2 = 4/3. n.f = u (u - 1/2)(u + 1/2): u_eq in {1/2, 0, -1/2}, weights 1/4, 1/2, 3/4.
  // Filippov: weight 1/2, x2' = 0. Utkin selects the first weight (1/4): x2' = 1/2.
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u^3 - u/4", "u"}, {"u"}, {{"1", "-1"}}));
  const Vec x0 = (Vec(2) << -1.0, 0.0).finished();
  const auto U = integrate_event_driven(*sys, Construction::Utkin, x0, options(2.0));
  const auto F = integrate_event_driven(*sys, Construction::Filippov, x0, options(2.0));
  const auto nu = of_kind(U, EventKind::NonUnique);
  REQUIRE(nu.size() == 1);
  CHECK(nu[0]->detail.find("3 weights") != std::string::npos);
  CHECK(std::abs(nu[0]->t - 4.0 / 3.0) < 1e-12);
  CHECK(U.counters.nonunique == 1);
  CHECK(of_kind(F, EventKind::NonUnique).empty());
  CHECK(std::abs(U.x_final(1) - 5.0 / 3.0) < 1e-10);
  CHECK(std::abs(F.x_final(1) - 4.0 / 3.0) < 1e-10);
}

TEST_CASE("touch-and-return: h reaches 0 tangentially without a sign change",
          "[eq2.29][filippov][touch]") {
  // x1' = 1, x2' = x1 + u, h = x2, u = 0 on h > 0 (and -1 below), x(0) = (-1, 1/2):
  // x1 = t - 1, x2 = (t - 1)^2 / 2 touches 0 at t = 1 (x = 0) and returns; the field below
  // (x2' = x1 - 1 = -1 there) points away, so this is no sliding and no crossing.
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x2"}, {"1", "x1 + u"}, {"u"}, {{"-1", "0"}}));
  for (double max_dt : {0.0, 0.5, 2.0}) {  // the touch inside a short, a long, the whole step
    EventDrivenOptions o = options(2.0);
    o.max_dt = max_dt;
    const auto r = integrate_event_driven(*sys, Construction::Filippov, v2(-1.0, 0.5), o);
    INFO("max_dt " << max_dt);
    REQUIRE(r.status == RunStatus::Completed);
    const auto touch = of_kind(r, EventKind::Touch);
    REQUIRE(touch.size() == 1);
    CHECK(touch[0]->t == Approx(1.0).margin(1e-9));
    CHECK(touch[0]->x.norm() <= 1e-9);
    CHECK(touch[0]->surface == 0);
    CHECK(r.counters.touches == 1);
    CHECK(r.counters.crossings == 0);
    CHECK(r.counters.entries == 0);
    CHECK(r.counters.grazings == 0);
    CHECK((r.x_final - v2(1.0, 0.5)).norm() <= 1e-10);
  }
  // lowered by 1e-3 the same path crosses twice (t = 1 -+ sqrt(2e-3)) inside one step:
  // both crossings are found, none is a touch
  EventDrivenOptions o = options(2.0);
  o.max_dt = 2.0;
  const auto r = integrate_event_driven(*sys, Construction::Filippov, v2(-1.0, 0.5 - 1e-3), o);
  const auto cross = of_kind(r, EventKind::Crossing);
  CHECK(of_kind(r, EventKind::Touch).empty());
  REQUIRE(cross.size() >= 1);
  CHECK(cross[0]->t == Approx(1.0 - std::sqrt(2e-3)).margin(1e-9));
}

TEST_CASE("moving surface h = x - t^2/4: entry, sliding with h_t, exit at weight 0",
          "[eq2.31][eq2.36][filippov][moving]") {
  // x' = -sign(x - t^2/4), x(0) = 1: x = 1 - t reaches h = 0 at t1 = 2 sqrt(2) - 2; sliding
  // needs x' = t/2, i.e. weight (2.31) with h_t: lambda = (1 - t/2)/2, which reaches 0 at
  // t2 = 2 (x = 1): exit to h < 0, x = t - 1 (h = -(t - 2)^2 / 4 < 0), x(3) = 2.
  auto sys = make_formula_system(input_system({"x"}, {"x - t^2/4"}, {"u"}, {"u"}, {{"1", "-1"}}));
  const double t1 = 2 * std::sqrt(2.0) - 2;
  for (Construction c : {Construction::Filippov, Construction::Utkin}) {
    INFO(to_string(c));
    const auto r = integrate_event_driven(*sys, c, Vec::Constant(1, 1.0), options(3.0));
    REQUIRE(r.status == RunStatus::Completed);
    const auto in = of_kind(r, EventKind::SlidingEntry);
    const auto out = of_kind(r, EventKind::SlidingExit);
    REQUIRE(in.size() == 1);
    REQUIRE(out.size() == 1);
    CHECK(in[0]->t == Approx(t1).margin(1e-10));
    CHECK(in[0]->x(0) == Approx(1 - t1).margin(1e-10));
    CHECK(out[0]->t == Approx(2.0).margin(1e-9));  // lambda crosses 0 linearly
    CHECK(out[0]->x(0) == Approx(1.0).margin(1e-9));
    CHECK(r.x_final(0) == Approx(2.0).margin(1e-9));
    CHECK(r.max_drift <= 1e-10);
  }
}

TEST_CASE("(2.31) weight touch: lambda reaches 1 and returns, sliding goes on",
          "[eq2.31][eq2.36][filippov][touch]") {
  // x' = u + a(t), a = 1 - (t - 2)^2 / 4, u = 1 on x < 0 and -1 on x > 0, x(0) = 0: sliding
  // from t = 0 (f- = 1 + a = 1 > 0 > f+ = -1), weight (2.31) lambda = (1 + a)/2 =
  // 1 - (t - 2)^2 / 8: touches 1 at t = 2 (f+ tangent) and returns; reaches 0 at
  // t2 = 2 + 2 sqrt 2 (exit to x < 0), then x' = 1 + a: x(5) = 2 (5 - t2) - (27 - 16 sqrt 2) / 12.
  auto sys = make_formula_system(
      input_system({"x"}, {"x"}, {"u + 1 - (t - 2)^2/4"}, {"u"}, {{"1", "-1"}}));
  const double t2 = 2 + 2 * std::sqrt(2.0);
  const double x5 = 2 * (5 - t2) - (27 - 16 * std::sqrt(2.0)) / 12;
  for (Construction c : {Construction::Filippov, Construction::Utkin}) {
    for (double max_dt : {0.0, 0.7, 5.0}) {  // the touch inside a short, a long, the first step
      INFO(to_string(c) << ", max_dt " << max_dt);
      EventDrivenOptions o = options(5.0);
      o.max_dt = max_dt;
      const auto r = integrate_event_driven(*sys, c, Vec::Zero(1), o);
      REQUIRE(r.status == RunStatus::Completed);
      const auto touch = of_kind(r, EventKind::WeightTouch);
      REQUIRE(touch.size() == 1);
      CHECK(touch[0]->t == Approx(2.0).margin(1e-7));  // Brent: a touch time to ~sqrt(eps)
      CHECK(touch[0]->surface == 0);
      CHECK(touch[0]->sliding == 1u);  // still sliding
      CHECK(std::abs(touch[0]->x(0)) <= 1e-12);
      CHECK(r.counters.weight_touches == 1);
      CHECK(r.counters.entries == 1);
      CHECK(r.counters.exits == 1);
      const auto out = of_kind(r, EventKind::SlidingExit);
      REQUIRE(out.size() == 1);
      CHECK(out[0]->t == Approx(t2).margin(1e-9));
      CHECK(out[0]->pattern == 0u);  // weight 0: to x < 0
      CHECK(r.x_final(0) == Approx(x5).margin(1e-9));
    }
  }
}

TEST_CASE("narrow graze: a dip under a surface of 1/500 of a step is found, both crossings",
          "[eq2.29][filippov][touch]") {
  // x1' = 1, x2' = 0 on both sides; h = (x1 - 0.05)^2 - d^2 < 0 exactly on
  // t in (0.05 - d, 0.05 + d), d = 1e-3, inside the first sixteenth of one step of length 1:
  // no sample of the step is below both ends, only the rate of h changes sign (-0.1 at 0,
  // +1.9 at 1). With d = 0 the surface is touched at t = 0.05 and the sign never changes.
  for (double d : {1e-3, 0.0}) {
    INFO("d = " << d);
    auto sys = make_formula_system(piecewise_system({"x1", "x2"}, {"(x1 - 0.05)^2 - dd"},
                                                    {{"1", "0"}, {"1", "0"}}, {{"dd", d * d}}));
    EventDrivenOptions o = options(2.0);
    o.dt0 = 1.0;
    o.max_dt = 1.0;
    const auto r = integrate_event_driven(*sys, Construction::Filippov, v2(0.0, 0.0), o);
    REQUIRE(r.status == RunStatus::Completed);
    CHECK(r.counters.grazings == 0);
    CHECK(r.counters.entries == 0);
    if (d > 0) {
      const auto cross = of_kind(r, EventKind::Crossing);
      REQUIRE(cross.size() == 2);
      CHECK(cross[0]->t == Approx(0.05 - d).margin(1e-12));
      CHECK(cross[0]->pattern == 0u);
      CHECK(cross[1]->t == Approx(0.05 + d).margin(1e-12));
      CHECK(cross[1]->pattern == 1u);
      CHECK(r.counters.touches == 0);
    } else {
      const auto touch = of_kind(r, EventKind::Touch);
      REQUIRE(touch.size() == 1);
      CHECK(touch[0]->t == Approx(0.05).margin(1e-12));
      CHECK(r.counters.crossings == 0);
    }
    CHECK(r.x_final(0) == Approx(2.0).margin(1e-12));
  }
}

TEST_CASE("codim 2: the sliding entry on an intersection carries the Filippov set",
          "[codim2][filippov_set][filippov]") {
  // Corner fields f_00 = (1, 1, 2), f_01 = (-1, 1, 0), f_10 = (1, -1, 0), f_11 = (-1, -1, 0)
  // (bit 0: x1 > 0, bit 1: x2 > 0), x(0) = (1, 2, 0): x1 = 0 at t = 1 (x = (0, 1, 0)), sliding
  // on x1 with weight 1/2 and velocity (0, -1, 0), x2 = 0 at t = 2 at the origin. There
  // tangency forces w_00 = w_11 = s, w_01 = w_10 = 1/2 - s: x3' = 2 s in [0, 1], a segment;
  // the bilinear selection is lambda = (1/2, 1/2), x3' = 1/2, so x3(3) = 1/2.
  auto sys = make_formula_system(
      piecewise_system({"x1", "x2", "x3"}, {"x1", "x2"},
                       {{"1", "1", "2"}, {"-1", "1", "0"}, {"1", "-1", "0"}, {"-1", "-1", "0"}}));
  const Vec x0 = (Vec(3) << 1.0, 2.0, 0.0).finished();
  auto o = options(3.0);
  o.filippov_sets = true;
  const auto r = integrate_event_driven(*sys, Construction::Filippov, x0, o);
  REQUIRE(r.status == RunStatus::Completed);
  const auto entries = of_kind(r, EventKind::SlidingEntry);
  REQUIRE(entries.size() == 2);
  CHECK_FALSE(entries[0]->filippov_set.has_value());  // one surface: always a point
  REQUIRE(entries[1]->filippov_set.has_value());
  CHECK(std::abs(entries[1]->t - 2.0) < 1e-12);
  const FilippovSet& F = *entries[1]->filippov_set;
  CHECK(F.dimension == 1);
  CHECK(std::abs(F.min(2)) < 1e-12);
  CHECK(std::abs(F.max(2) - 1.0) < 1e-12);
  CHECK(std::abs(r.x_final(2) - 0.5) < 1e-10);
}

TEST_CASE("event-driven default: no step cap, error control and event location decide",
          "[filippov][step_cap]") {
  // The quadratic example (test problem 3): x1 = -1 + 3t/2 until 2/3, then 0; x2 piecewise
  // linear, x2(2) = 2 (Filippov). Dormand-Prince is exact on polynomial pieces, so the steps
  // grow to the span: with the old default cap of span/100 this took 105 steps and 668 RHS
  // calls; a cap given explicitly is still honoured.
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u + 1/2", "u^2 + u"}, {"u"}, {{"1", "-1"}}));
  const Vec x0 = (Vec(2) << -1.0, 0.0).finished();
  const auto r = integrate_event_driven(*sys, Construction::Filippov, x0, options(2.0));
  REQUIRE(r.status == RunStatus::Completed);
  CHECK(r.counters.steps <= 20);
  CHECK(r.counters.rhs_calls <= 150);
  CHECK(std::abs(r.x_final(1) - 2.0) < 1e-13);
  CHECK(std::abs(r.events.at(0).t - 2.0 / 3.0) < 1e-13);
  auto capped = options(2.0);
  capped.max_dt = 0.02;
  const auto c = integrate_event_driven(*sys, Construction::Filippov, x0, capped);
  CHECK(c.counters.steps >= 100);
  CHECK(std::abs(c.x_final(1) - 2.0) < 1e-12);
}
