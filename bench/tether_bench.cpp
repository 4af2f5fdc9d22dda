// SPDX-License-Identifier: GPL-3.0-or-later
// Scale of the flexible tether (issue 8): one ROS2 step (two RHS calls, one analytic sparse
// Jacobian, one KLU numeric factorization with the reused symbolic analysis, two solves) for
// N = 10 ... 100000 segments, against the same step with a dense Eigen LU of W (small N).
// Counters: states, Jacobian non-zeros, KLU bytes and bytes per state (memory linear in N).
#include <benchmark/benchmark.h>

#include <Eigen/LU>

#include "asmc/model/flexible_tether.hpp"
#include "asmc/sim/sparse_implicit.hpp"

namespace {

asmc::FlexibleTether tether(int n) {
  asmc::FlexibleTetherParameters p;
  p.segments = n;
  p.damping = 1e4;
  return asmc::FlexibleTether(p);
}

void sparse_step(benchmark::State& state) {
  const int n = int(state.range(0));
  const auto m = tether(n);
  asmc::SparseOdeSystem sys;
  sys.pattern = m.jacobian_pattern();
  sys.rhs = [&m](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { m.derivative(x, dx); };
  sys.jacobian = [&m](double, const Eigen::VectorXd& x, asmc::SparseOdeSystem::Sparse& J) {
    m.jacobian(x, J);
  };
  const long nnz = sys.pattern.nonZeros();
  asmc::SparseRosenbrock stepper(std::move(sys));
  Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0.1, 0.05, 0, 0.1));
  Eigen::VectorXd next;
  double t = 0;
  const double h = 1e-4;
  for (auto _ : state) {
    stepper.step(t, x, h, next, 1e-8, 1e-6);  // a new point every time: full Jacobian + LU
    x.swap(next);
    t += h;
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(n);
  state.counters["states"] = double(m.size());
  state.counters["nnz"] = double(nnz);
  state.counters["klu_bytes"] = double(stepper.factorization_bytes());
  state.counters["klu_bytes_per_state"] = double(stepper.factorization_bytes()) / double(m.size());
  state.counters["ns_per_state"] =
      benchmark::Counter(double(m.size()), benchmark::Counter::kIsIterationInvariantRate |
                                               benchmark::Counter::kInvert);
}

/// The same ROS2 step with W = I - gamma h J dense and Eigen's PartialPivLU.
void dense_step(benchmark::State& state) {
  const int n = int(state.range(0));
  const auto m = tether(n);
  auto J = m.jacobian_pattern();
  Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0.1, 0.05, 0, 0.1));
  Eigen::VectorXd f0, f1;
  const double h = 1e-4, gamma = 1.0 + 1.0 / std::sqrt(2.0);
  for (auto _ : state) {
    m.derivative(x, f0);
    m.jacobian(x, J);
    const Eigen::MatrixXd W =
        Eigen::MatrixXd::Identity(m.size(), m.size()) - gamma * h * Eigen::MatrixXd(J);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(W);
    const Eigen::VectorXd k1 = lu.solve(f0);
    m.derivative(x + h * k1, f1);
    const Eigen::VectorXd k2 = lu.solve(f1 - 2.0 * k1);
    x += 1.5 * h * k1 + 0.5 * h * k2;
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(n);
  state.counters["states"] = double(m.size());
}

}  // namespace

// Small N (1 ... 7) for both: the crossover of sparse and dense lies there
// (docs/flexible-tether.md).
BENCHMARK(sparse_step)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(5)
    ->Arg(7)
    ->RangeMultiplier(10)
    ->Range(10, 100000)
    ->Arg(30)
    ->Arg(300)
    ->Arg(3000)
    ->Arg(30000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);
BENCHMARK(dense_step)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(5)
    ->Arg(7)
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oNCubed);

BENCHMARK_MAIN();
