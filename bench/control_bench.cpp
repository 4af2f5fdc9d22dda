// SPDX-License-Identifier: GPL-3.0-or-later
// Cost of each control law (one evaluate() or sample() call) and of a full 5.1.2-like study
// (TSS, adaptive SMC with the super-twisting observer, sampled at h = 1e-3 for 5 s).
#include <benchmark/benchmark.h>

#include "asmc/control/controllers.hpp"
#include "asmc/control/metrics.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/simulate.hpp"

namespace {

asmc::PlantAdapter<asmc::LinearAffinePlant> plant(int n) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) g(i, i + 1) = 0.3;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("q" + std::to_string(i));
  return {asmc::LinearAffinePlant(Eigen::MatrixXd::Identity(n, n),
                                  0.1 * Eigen::MatrixXd::Identity(n, n), g),
          names};
}

asmc::Measurement measurement(int n) {
  Eigen::VectorXd x(2 * n);
  for (int i = 0; i < 2 * n; ++i) x(i) = 0.1 * (i + 1) * (i % 2 ? -1 : 1);
  return {0.5, x};
}

std::unique_ptr<asmc::Controller> make(int which, const asmc::Plant& p) {
  const int n = p.dof();
  const Eigen::VectorXd c = Eigen::VectorXd::Ones(n), t = Eigen::VectorXd::Zero(n);
  switch (which) {
    case 0:
      return std::make_unique<asmc::ConventionalSmcController>(p, asmc::SmcConfig{c, t});
    case 1: {
      asmc::SmcConfig s{c, t};
      s.boundary_layer = 0.05;
      return std::make_unique<asmc::ConventionalSmcController>(p, s);
    }
    case 2: {
      asmc::EquivalentAdaptiveConfig e;
      e.c = c;
      e.x1_target = t;
      e.k_min = Eigen::VectorXd::Constant(n, 0.04);
      e.k_max = Eigen::VectorXd::Constant(n, 10);
      e.k0 = Eigen::VectorXd::Constant(n, 2.8);
      return std::make_unique<asmc::EquivalentAdaptiveSmcController>(p, e);
    }
    case 3:
      return std::make_unique<asmc::RegularizedSmcController>(p, asmc::RegularizedConfig{c, t});
    case 4: {
      asmc::ObserverSmcConfig o;
      o.params = {c, t, 0.2, 0.4, 0.4, 50, 70, 1, 0.5, 40, 20, 10};
      return std::make_unique<asmc::ObserverSmcController>(p, o);
    }
    case 5:
      return std::make_unique<asmc::PidController>(p,
                                                   asmc::PidConfig{{},
                                                                   Eigen::VectorXd::Constant(n, 10),
                                                                   Eigen::VectorXd::Ones(n),
                                                                   Eigen::VectorXd::Constant(n, 5),
                                                                   t});
    case 6: {
      asmc::AdaptivePidConfig a;
      a.x1_target = t;
      return std::make_unique<asmc::AdaptivePidController>(p, a);
    }
    default: {
      asmc::LowpassDifferentiatorConfig l;
      l.smc = {c, t};
      return std::make_unique<asmc::LowpassDifferentiatorSmcController>(p, l);
    }
  }
}

const char* kNames[] = {"smc",
                        "smc_boundary_layer",
                        "smc_equivalent_adaptive",
                        "regularized_smc",
                        "adaptive_smc_observer",
                        "pid",
                        "adaptive_pid",
                        "smc_lowpass_differentiator"};

void BM_evaluate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(1));
  const auto p = plant(n);
  const auto ctrl = make(static_cast<int>(state.range(0)), p);
  const auto m = measurement(n);
  const Eigen::VectorXd z = ctrl->initial_state();
  Eigen::VectorXd u, dz;
  for (auto _ : state) {
    ctrl->evaluate(m, z, u, dz);
    benchmark::DoNotOptimize(u.data());
  }
  state.SetLabel(std::string(kNames[state.range(0)]) + " n=" + std::to_string(n));
}
BENCHMARK(BM_evaluate)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {2, 6}});

void BM_sample_implicit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto p = plant(n);
  asmc::SmcConfig s{Eigen::VectorXd::Ones(n), Eigen::VectorXd::Zero(n)};
  s.discretization = asmc::Discretization::Implicit;
  const asmc::ConventionalSmcController ctrl(p, s);
  const auto m = measurement(n);
  Eigen::VectorXd z, u;
  for (auto _ : state) {
    ctrl.sample(m, 1e-3, z, u);
    benchmark::DoNotOptimize(u.data());
  }
}
BENCHMARK(BM_sample_implicit)->Arg(2)->Arg(6);

void BM_study_5_1_2(benchmark::State& state) {
  const asmc::Tss tss{};
  const auto p = asmc::make_tss_plant(tss);
  asmc::ObserverSmcConfig o;
  o.params = {
      Eigen::Vector2d(0.1, 6), Eigen::Vector2d(5, 0), 0.2, 1, 1, 200, 90, 0.32, 1, 40, 20, 10};
  const asmc::ObserverSmcController ctrl(*p, o);
  asmc::SimProblem prob;
  prob.plant = p.get();
  prob.controller = &ctrl;
  prob.disturbance = asmc::SinusoidDisturbance{};
  prob.x0 = Eigen::Vector4d(1, 0.5, 0, 0);
  asmc::SimSettings s;
  s.t_end = 5.0;
  s.h = 1e-3;
  s.stepper = asmc::Stepper::Rk4;
  for (auto _ : state) {
    auto r = asmc::simulate(prob, s);
    benchmark::DoNotOptimize(r.t_final);
  }
}
BENCHMARK(BM_study_5_1_2)->Unit(benchmark::kMillisecond);

// The chattering metrics of one recorded run (2 inputs) of N samples: the FFT's cost for a
// power of two (131072), a prime (131071) and a 10-s run recorded at h = 1e-5 (1000001 samples).
void BM_metrics(benchmark::State& state) {
  const auto N = static_cast<Eigen::Index>(state.range(0));
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(N, 0.0, 1e-5 * double(N - 1));
  Eigen::MatrixXd u(N, 2), sigma(N, 2);
  for (Eigen::Index j = 0; j < N; ++j) {
    u(j, 0) = std::sin(3e4 * t(j)) + 0.1 * t(j);
    u(j, 1) = std::cos(1e3 * t(j));
    sigma(j, 0) = sigma(j, 1) = std::exp(-t(j));
  }
  asmc::MetricsOptions o;
  o.sampling_period = 1e-4;
  for (auto _ : state) benchmark::DoNotOptimize(asmc::compute_metrics(t, u, sigma, o));
}
BENCHMARK(BM_metrics)->Arg(131072)->Arg(131071)->Arg(1000001)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
