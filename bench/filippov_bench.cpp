// SPDX-License-Identifier: GPL-3.0-or-later
// Event-driven sliding (filippov/) vs fixed-step RK4 with sign() in the RHS, on the belt
// stick-slip problem x'' = -x - sign(x' - 1/2), x(0) = x'(0) = 0, whose state at
// T = pi/6 + sqrt(3) + pi is (1, -1/2) exactly (docs/filippov.md). Counters: RHS calls and
// the final-state error; match rows of equal error to compare costs.
//   cmake --preset bench && cmake --build build/bench --target filippov_bench
//   build/bench/bench/filippov_bench
#include <benchmark/benchmark.h>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <numbers>

#include "asmc/filippov/event_driven.hpp"

namespace {

namespace fl = asmc::filippov;

std::unique_ptr<fl::DiscontinuousSystem> belt() {
  fl::FormulaSystemSpec s;
  s.where = "bench";
  s.states = {"x", "v"};
  s.parameters = {{"k", 1.0}, {"mu", 1.0}, {"vb", 0.5}};
  s.surfaces = {{"v - vb", "bench: h"}};
  s.field = {{"v", "bench: f0"}, {"-k*x + u", "bench: f1"}};
  s.inputs = {{"u", 0, {"mu", "bench: u-"}, {"-mu", "bench: u+"}}};
  return fl::make_formula_system(s);
}

const double T = std::numbers::pi / 6 + std::sqrt(3.0) + std::numbers::pi;
const Eigen::Vector2d exact(1.0, -0.5);

void BM_event_driven(benchmark::State& st) {
  const auto sys = belt();
  const double tol = std::pow(10.0, -static_cast<double>(st.range(0)));
  fl::EventDrivenOptions o;
  o.t_end = T;
  o.abs_tol = o.rel_tol = tol;
  o.max_dt = T;  // let the tolerance alone set the steps (the default caps them at span/100)
  fl::EventDrivenResult r;
  for (auto _ : st) {
    r = fl::integrate_event_driven(*sys, fl::Construction::Filippov, Eigen::Vector2d::Zero(), o);
    benchmark::DoNotOptimize(r.x_final.data());
  }
  st.counters["rhs_calls"] = static_cast<double>(r.counters.rhs_calls);
  st.counters["steps"] = static_cast<double>(r.counters.steps);
  st.counters["error"] = (r.x_final - exact).norm();
}
BENCHMARK(BM_event_driven)->DenseRange(6, 12, 3)->Unit(benchmark::kMicrosecond);

void BM_rk4_sign(benchmark::State& st) {
  const auto sys = belt();
  const long n = st.range(0);  // steps
  const double h = T / static_cast<double>(n);
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<Eigen::VectorXd, double, Eigen::VectorXd, double,
                       odeint::vector_space_algebra>
      rk4;
  long calls = 0;
  Eigen::VectorXd x(2), hh;
  auto rhs = [&](const Eigen::VectorXd& xs, Eigen::VectorXd& dx, double t) {
    ++calls;
    sys->surfaces(t, xs, hh);
    sys->field(t, xs, hh(0) > 0 ? 1u : 0u, dx);  // sign() inside the RHS
  };
  for (auto _ : st) {
    calls = 0;
    x.setZero();
    double t = 0;
    for (long i = 0; i < n; ++i, t = h * static_cast<double>(i)) rk4.do_step(rhs, x, t, h);
    benchmark::DoNotOptimize(x.data());
  }
  st.counters["rhs_calls"] = static_cast<double>(calls);
  st.counters["error"] = (x - exact).norm();
}
BENCHMARK(BM_rk4_sign)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
