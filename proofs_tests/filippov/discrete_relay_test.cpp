// SPDX-License-Identifier: GPL-3.0-or-later
// Discrete relays x' in -Sign(x) (and the double integrator under a relay on a sliding
// surface): explicit Euler chatters with an amplitude of order dt, implicit Euler in the
// set-valued part lands on the surface in finitely many steps and stays (discrete_relay.hpp).
#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/filippov/discrete_relay.hpp"
#include "asmc_test/rc.hpp"
#include "systems.hpp"

using namespace asmc::filippov;
using asmc_test::input_system;

namespace {
std::unique_ptr<DiscontinuousSystem> relay() {
  return make_formula_system(input_system({"x"}, {"x"}, {"u"}, {"u"}, {{"1", "-1"}}));
}
}  // namespace

TEST_CASE("(2.29) discrete relay x' in -Sign(x): implicit Euler reaches 0 in ceil(|x0|/dt) steps",
          "[eq2.29][filippov][relay]") {
  const auto sys = relay();
  rc::prop("random x0 and dt", [&] {
    const double x0 = *asmc_test::in_range(-2.0, 2.0);
    const double dt = *asmc_test::in_range(1e-3, 0.1);
    RC_PRE(std::abs(x0) > 2 * dt);
    const double steps = std::abs(x0) / dt;  // away from a whole number of steps (rounding)
    RC_PRE(steps - std::floor(steps) > 1e-6 && std::ceil(steps) - steps > 1e-6);
    const auto I = integrate_discrete_relay(*sys, RelayScheme::ImplicitEuler, Vec::Constant(1, x0),
                                            0.0, 3.0, dt);
    // |x| decreases by dt per step until the step that would cross: that one lands on 0
    const auto reach = static_cast<std::size_t>(std::ceil(steps));
    RC_ASSERT(reach < I.x.size());
    for (std::size_t k = 0; k + 1 < reach; ++k)
      RC_ASSERT(std::abs(std::abs(I.x[k + 1](0)) - (std::abs(x0) - (k + 1) * dt)) < 1e-12);
    for (std::size_t k = reach; k < I.x.size(); ++k) {
      RC_ASSERT(std::abs(I.x[k](0)) < 1e-15);
      RC_ASSERT(I.lambda[k] > 0.0);  // a weight inside the hull: u in Sign(0)
      RC_ASSERT(I.lambda[k] < 1.0);
    }
    RC_ASSERT(I.switches == 0);
    // explicit Euler: reaches the band |x| <= dt and then flips sides at every step
    const auto E = integrate_discrete_relay(*sys, RelayScheme::ExplicitEuler, Vec::Constant(1, x0),
                                            0.0, 3.0, dt);
    const std::size_t tail = E.x.size() - reach - 1;
    for (std::size_t k = reach + 1; k < E.x.size(); ++k) RC_ASSERT(std::abs(E.x[k](0)) <= dt);
    RC_ASSERT(E.switches >= static_cast<long>(tail) - 1);
    RC_ASSERT(std::abs(E.x_final(0)) > 1e-15);  // never settles on the surface
  });
}

TEST_CASE("discrete relay on the double integrator's sliding surface s = x2 + x1",
          "[eq2.29][filippov][relay]") {
  // x1' = x2, x2' = u, u = -2 Sign(x1 + x2): sliding on x2 = -x1 after the reaching phase
  const auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1 + x2"}, {"x2", "u"}, {"u"}, {{"2", "-2"}}));
  const Vec x0 = (Vec(2) << 1.0, 0.5).finished();
  const double dt = 0.01;
  const auto I = integrate_discrete_relay(*sys, RelayScheme::ImplicitEuler, x0, 0.0, 4.0, dt);
  const auto E = integrate_discrete_relay(*sys, RelayScheme::ExplicitEuler, x0, 0.0, 4.0, dt);
  // after reaching, implicit stays on the surface to rounding; explicit leaves a band of O(dt)
  double implicit_tail = 0, explicit_tail = 0;
  for (std::size_t k = I.t.size() / 2; k < I.t.size(); ++k) {
    implicit_tail = std::max(implicit_tail, std::abs(I.surface[k]));
    explicit_tail = std::max(explicit_tail, std::abs(E.surface[k]));
  }
  CHECK(implicit_tail < 1e-13);
  CHECK(explicit_tail > 0.1 * dt);
  CHECK(explicit_tail < 4 * dt);
  CHECK(E.switches > 100);
  CHECK(I.switches == 0);
  // on the surface both decay like x1' = -x1: x1(4) close to the continuous e^{-(4 - t_r)} x1(t_r)
  CHECK(std::abs(I.x_final(0) + I.x_final(1)) < 1e-13);
  CHECK(std::abs(I.x_final(0)) < 0.2);
}

TEST_CASE("discrete relay: bad arguments are refused", "[filippov][relay]") {
  const auto sys = relay();
  const Vec x0 = Vec::Constant(1, 1.0);
  CHECK_THROWS_AS(integrate_discrete_relay(*sys, RelayScheme::ImplicitEuler, x0, 0, 1, 0.0),
                  asmc::InputError);
  CHECK_THROWS_AS(integrate_discrete_relay(*sys, RelayScheme::ImplicitEuler, x0, 1, 0, 0.1),
                  asmc::InputError);
  CHECK_THROWS_AS(integrate_discrete_relay(*sys, RelayScheme::ImplicitEuler, x0, 0, 1e9, 1e-6, 100),
                  asmc::InputError);
  const auto two = make_formula_system(input_system({"x1", "x2"}, {"x1", "x2"}, {"u1", "u2"},
                                                    {"u1", "u2"}, {{"1", "-1"}, {"1", "-1"}}));
  CHECK_THROWS_AS(
      integrate_discrete_relay(*two, RelayScheme::ExplicitEuler, Vec::Zero(2), 0, 1, 0.1),
      asmc::InputError);
}

TEST_CASE("a discontinuous system's formulas are smooth: sign() and abs() are refused by key",
          "[filippov][trust]") {
  // a sign() inside the field would hide a discontinuity from the event detection
  const auto hidden = input_system({"x"}, {"x - 1"}, {"u - sign(x)"}, {"u"}, {{"1", "-1"}});
  CHECK_THROWS_WITH(make_formula_system(hidden),
                    Catch::Contains("system.field[0]") && Catch::Contains("sign() is not allowed"));
  const auto kinked = input_system({"x"}, {"abs(x) - 1"}, {"u"}, {"u"}, {{"1", "-1"}});
  CHECK_THROWS_WITH(make_formula_system(kinked), Catch::Contains("system.surfaces[0]") &&
                                                     Catch::Contains("abs() is not allowed"));
  const auto input = input_system({"x"}, {"x"}, {"u"}, {"u"}, {{"sign(x)", "-1"}});
  CHECK_THROWS_WITH(make_formula_system(input), Catch::Contains("inputs.minus"));
}
