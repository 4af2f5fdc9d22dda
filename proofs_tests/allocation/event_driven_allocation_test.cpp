// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17 "event-driven": integrate_event_driven allocates nothing per step. malloc is
// interposed in this executable (its own, so no other test pays for it) and counts only
// while `counting` is set. Two runs that differ only in t_end (the same events, the first and
// the last sample only) must allocate the same number of times although the longer one makes
// four times as many steps: between events, neither the witness scan, the field cache, the
// sliding weights nor the right-hand side allocates.
#include <catch2/catch.hpp>

#include "asmc/filippov/event_driven.hpp"

#include "malloc_counter.hpp"

namespace {

using malloc_counter::allocations;
using malloc_counter::counting;

using asmc::filippov::Construction;
using asmc::filippov::Mat;
using asmc::filippov::Vec;

/// The quadratic example of docs/filippov.md, written by hand so that the system itself
/// allocates nothing: x1' = u + a, x2' = u^2 + u, u = 1 below h = x1 - c and -1 above (input
/// form, so Utkin applies). c = 0: sliding from t = 2/3 on (lambda 3/4 for both
/// constructions); c = 100: the surface is never reached (no event at all).
class Quadratic final : public asmc::filippov::DiscontinuousSystem {
 public:
  explicit Quadratic(double c) : c_(c) {}
  int dimension() const override { return 2; }
  int surface_count() const override { return 1; }
  void surfaces(double, const Vec& x, Vec& h) const override {
    h.resize(1);
    h(0) = x(0) - c_;
  }
  void surface_gradients(double, const Vec&, Mat& G) const override {
    G.resize(1, 2);
    G << 1.0, 0.0;
  }
  void field(double, const Vec&, unsigned pattern, Vec& dx) const override {
    eval(pattern & 1u ? -1.0 : 1.0, dx);
  }
  bool has_inputs() const override { return true; }
  void blended_field(double, const Vec&, const Vec& lambda, Vec& dx, Mat* dfdl) const override {
    const double u = 1.0 - 2.0 * lambda(0);
    eval(u, dx);
    if (!dfdl) return;
    dfdl->resize(2, 1);
    (*dfdl) << -2.0, -2.0 * (2.0 * u + 1.0);
  }

 private:
  static void eval(double u, Vec& dx) {
    dx.resize(2);
    dx << u + 0.5, u * u + u;
  }
  double c_;
};

/// The intersection scenario (scenarios/compare/intersection.toml), by hand: x1' = u1,
/// x2' = u2, x3' = (1 + u1)(1 + u2)/2, u_j = -sign(x_j); from (1, 2, 0) sliding on x1 from
/// t = 1 and on both surfaces from t = 2 (Newton on the bilinear weights, m = 2).
class Intersection final : public asmc::filippov::DiscontinuousSystem {
 public:
  int dimension() const override { return 3; }
  int surface_count() const override { return 2; }
  void surfaces(double, const Vec& x, Vec& h) const override { h = x.head(2); }
  void surface_gradients(double, const Vec&, Mat& G) const override {
    G.resize(2, 3);
    G << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  }
  void field(double, const Vec&, unsigned pattern, Vec& dx) const override {
    eval(pattern & 1u ? -1.0 : 1.0, pattern & 2u ? -1.0 : 1.0, dx);
  }
  bool has_inputs() const override { return true; }
  void blended_field(double, const Vec&, const Vec& lambda, Vec& dx, Mat* dfdl) const override {
    const double u1 = 1.0 - 2.0 * lambda(0), u2 = 1.0 - 2.0 * lambda(1);
    eval(u1, u2, dx);
    if (!dfdl) return;
    dfdl->resize(3, 2);
    (*dfdl) << -2.0, 0.0, 0.0, -2.0, -(1.0 + u2), -(1.0 + u1);
  }

 private:
  static void eval(double u1, double u2, Vec& dx) {
    dx.resize(3);
    dx << u1, u2, (1.0 + u1) * (1.0 + u2) / 2.0;
  }
};

struct Count {
  long long allocations = 0;
  long steps = 0, events = 0;
};

Count run(const asmc::filippov::DiscontinuousSystem& sys, Construction c, const Vec& x0,
          double t_end) {
  asmc::filippov::EventDrivenOptions o;
  o.t_end = t_end;
  o.max_dt = 1e-3;     // many steps: the count must not grow with them
  o.sample_dt = 1e30;  // the first and the last sample only
  allocations = 0;
  counting = true;
  const auto r = asmc::filippov::integrate_event_driven(sys, c, x0, o);
  counting = false;
  REQUIRE(r.status == asmc::filippov::RunStatus::Completed);
  return {allocations, r.counters.steps, static_cast<long>(r.events.size())};
}

/// Runs to t1 and t2 (more than four times the steps) with the same events.
void check_no_allocation_per_step(const asmc::filippov::DiscontinuousSystem& sys,
                                  Construction construction, const Vec& x0, double t1, double t2,
                                  long events) {
  const Count a = run(sys, construction, x0, t1), b = run(sys, construction, x0, t2);
  INFO(to_string(construction) << ": " << a.steps << " -> " << b.steps << " steps, "
                               << a.allocations << " -> " << b.allocations << " allocations");
  CHECK(a.events == events);
  CHECK(b.events == events);
  REQUIRE(b.steps > 4 * a.steps);  // more than four times the steps (a: ~2000)
  CHECK(b.allocations == a.allocations);
}

}  // namespace

TEST_CASE("event-driven: no heap allocation per step between events", "[event_driven][speed]") {
  const Vec x0 = Eigen::Vector2d(-1.0, 0.0);
  SECTION("no surface reached") {
    check_no_allocation_per_step(Quadratic(100.0), Construction::Filippov, x0, 2.0, 9.0, 0);
  }
  SECTION("sliding on one surface, Filippov (closed-form weight)") {
    check_no_allocation_per_step(Quadratic(0.0), Construction::Filippov, x0, 2.0, 9.0, 1);
  }
  SECTION("sliding on one surface, Utkin (scalar root)") {
    check_no_allocation_per_step(Quadratic(0.0), Construction::Utkin, x0, 2.0, 9.0, 1);
  }
  const Vec y0 = Eigen::Vector3d(1.0, 2.0, 0.0);
  for (auto c : {Construction::Filippov, Construction::Utkin}) {
    DYNAMIC_SECTION("sliding on an intersection, " << to_string(c) << " (Newton)") {
      check_no_allocation_per_step(Intersection(), c, y0, 2.2, 9.0, 2);
    }
  }
}
