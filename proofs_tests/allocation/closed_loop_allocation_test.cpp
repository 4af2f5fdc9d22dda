// SPDX-License-Identifier: GPL-3.0-or-later
// Issue "speed": the closed loop allocates nothing per right-hand-side call in steady state.
// malloc is interposed in this executable (its own, so no other test pays for it) and counts
// only while `counting` is set; Eigen's dynamic storage and operator new both end in malloc.
// Two runs that differ only in t_end must allocate the same number of times (fixed-step
// RK4), although the longer one makes thousands more right-hand-side calls and samples.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "asmc/control/controllers.hpp"
#include "asmc/expr/formula_plant.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/simulate.hpp"

extern "C" void* __libc_malloc(std::size_t);  // glibc's own allocator

namespace {
thread_local bool counting = false;
long long allocations = 0;
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}

namespace {

struct Count {
  long long allocations = 0, rhs_calls = 0, samples = 0;
};

Count run(const asmc::SimProblem& p, asmc::SimSettings s, double t_end) {
  s.t_end = t_end;
  s.record_every = 1 << 30;  // the first and the last sample only: no recording in between
  allocations = 0;
  counting = true;
  const asmc::SimResult r = asmc::simulate(p, s);
  counting = false;
  REQUIRE_FALSE(r.diverged);
  return {allocations, r.counters.rhs_calls, r.counters.samples};
}

/// allocations(2 T) - allocations(T) for each mode and stepper the law runs in.
/// `smooth`: the law is continuous (Dormand-Prince's error control is tried too; on Sign
/// laws it shrinks its step to the round-off floor).
void check_no_allocation_per_call(const asmc::Controller& ctrl, const asmc::Plant& plant,
                                  double noise, bool smooth) {
  asmc::SimProblem p{&plant, &ctrl, asmc::NoDisturbance{}, {}, Eigen::Vector4d(1, 0.5, 0, 0)};
  p.noise.amplitude = noise;
  for (auto mode : {asmc::SimMode::Continuous, asmc::SimMode::Sampled}) {
    for (auto stepper : {asmc::Stepper::Rk4, asmc::Stepper::Dopri5}) {
      if (stepper == asmc::Stepper::Dopri5 && !smooth && mode == asmc::SimMode::Continuous)
        continue;
      asmc::SimSettings s;
      s.mode = mode;
      s.stepper = stepper;
      s.h = 1e-3;
      s.abs_tol = s.rel_tol = 1e-8;
      const Count a = run(p, s, 0.5), b = run(p, s, 1.0);
      INFO(ctrl.name() << " " << to_string(mode) << " " << to_string(stepper) << ": "
                       << a.allocations << " -> " << b.allocations << " allocations, "
                       << a.rhs_calls << " -> " << b.rhs_calls << " rhs calls");
      REQUIRE(b.rhs_calls > a.rhs_calls + 1000);  // the longer run did more work
      if (stepper == asmc::Stepper::Rk4) {
        CHECK(b.allocations == a.allocations);
      } else {
        // Not yet zero: odeint's controlled Dormand-Prince stepper allocates about 3 times
        // per step interval (about 0.5 per right-hand-side call; docs/speed.md). Our loop adds
        // nothing: fewer allocations than calls (the old loop made 7.8 per call).
        CHECK(b.allocations - a.allocations < (b.rhs_calls - a.rhs_calls) / 1.5);
      }
    }
  }
}

asmc::VecN<double> two(double a, double b) {
  return Eigen::Vector2d(a, b);
}

}  // namespace

TEST_CASE("closed loop: no heap allocation per right-hand-side call or sample", "[sim][speed]") {
  const auto plant = asmc::make_tss_plant(asmc::Tss{});
  const asmc::VecN<double> c = two(2, 2), target = two(0.5, 0);
  asmc::ConventionalSmcLaw smc;
  smc.c = c, smc.x1_target = target, smc.rho = 1, smc.boundary_layer = 0.05;
  asmc::ObserverSmcLaw obs;
  obs.params = {c, target, 0.2, 1, 1, 20, 5, 0.4, 0.5, 2, 20, 1};
  asmc::PidLaw pid{{}, two(10, 10), two(1, 1), two(5, 5), target};
  for (double noise : {0.0, 1e-4}) {
    check_no_allocation_per_call(asmc::ConventionalSmcController(*plant, smc), *plant, noise, true);
    check_no_allocation_per_call(asmc::ObserverSmcController(*plant, obs), *plant, noise, false);
    check_no_allocation_per_call(asmc::PidController(*plant, pid), *plant, noise, true);
  }
}

TEST_CASE("closed loop: a formula plant allocates nothing per right-hand-side call or sample",
          "[sim][speed][formula_plant]") {
  asmc::expr::FormulaPlantSpec spec;
  spec.dof = 2;
  spec.parameters = {{"k", 4.0}, {"b", 0.1}};
  spec.f = {{"-k*sin(q1) - b*v1 + q2*v2", "f[0]"}, {"-2*q2 - pi*v2/10 + cos(t)", "f[1]"}};
  spec.g = {{{"1/(2 + cos(q2))", "g[0][0]"}, {"0", "g[0][1]"}},
            {{"sin(q1)/10", "g[1][0]"}, {"e", "g[1][1]"}}};
  const asmc::PlantAdapter<asmc::expr::FormulaPlant> plant(
      asmc::expr::FormulaPlant(asmc::expr::compile_formula_plant(spec)), {"q1", "q2"});
  asmc::ConventionalSmcLaw smc;
  smc.c = two(2, 2), smc.x1_target = two(0.5, 0), smc.rho = 1, smc.boundary_layer = 0.05;
  check_no_allocation_per_call(asmc::ConventionalSmcController(plant, smc), plant, 0.0, true);
}
