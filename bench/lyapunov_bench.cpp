// SPDX-License-Identifier: GPL-3.0-or-later
// lyapunov/: boxes per second of the branch and bound, and the time to certify 99% of a
// known region. Problems:
//  - "disc": r^2 - 1 < 0 over [-1.2, 1.2]^2 (formula problem; the certified region is the
//    unit disc, pi / 5.76 = 54.5% of the box; 99% of it certified is the stopping rule);
//  - "di_gain": double-integrator sliding existence, pure law, k in [0.5, 3] against
//    x2 in [-1, 1] (certified region k > x2 + 1/2: known area);
//  - "tss_sliding": TSS (4.1)-(4.4), Table 1, sliding existence (2.4)-(2.6) over the 6-D box
//    of scenarios/verify/tss_sliding_existence.toml, a fixed budget of 4096 boxes: boxes per
//    second with 1 and 2 threads (the per-box work is large enough for threads to pay);
//  - one box of "di_gain" checked alone in each enclosure form (BM_di_gain_box), and the
//    synchronization of one 64-box batch on 2 threads (BM_pool_batch).
#include <benchmark/benchmark.h>

#include <cmath>

#include "asmc/exec/worker_pool.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: TssTpl for Interval and AutoDiff over Interval
#include "asmc/model/tss.hxx"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

struct DoubleIntegrator {
  template <class S>
  LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    MatN<S> z = MatN<S>::Zero(1, 1), g(1, 1);
    g(0, 0) = S(1);
    return LinearAffinePlantTpl<S>(z, z, g);
  }
};

MarginProperty<SmcMargins<DoubleIntegrator>> di_gain() {
  SmcMargins<DoubleIntegrator> f;
  f.n = 1;
  f.law.c = Eigen::VectorXd::Constant(1, 1.0);
  f.law.x1_target = Eigen::VectorXd::Zero(1);
  f.law.gain_from_bound = false;
  f.law.cancel_known = false;
  IntervalVector d(4);
  d << Interval(0.5), Interval(-1.0, 1.0), Interval(0.5), Interval(0.5, 3.0);
  return {f, "di_gain", smc_variable_names(1, {"k"}), d, true};
}

struct TssFactory {
  template <class S>
  TssTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return TssTpl<S>(TssParameters().template cast<S>());
  }
};

MarginProperty<SmcMargins<TssFactory>> tss_sliding() {
  SmcMargins<TssFactory> f;
  f.n = 2;
  f.law.c = Eigen::Vector2d(0.1, 6.0);
  f.law.x1_target = Eigen::Vector2d(5.0, 0.0);
  f.law.gain_from_bound = true;
  f.law.gain_param = 0;
  f.law.bound_param = 1;
  IntervalVector d(8);
  d << Interval(4.5, 5.5), Interval(-0.5, 0.5), Interval(-1.0, 1.0), Interval(-1.0, 1.0),
      Interval(-10.0, 10.0), Interval(-10.0, 10.0), Interval(1.0), Interval(10.0);
  return {f, "tss_sliding", smc_variable_names(2, {"rho", "L"}), d, true};
}

MarginProperty<FormulaMargins> disc() {
  IntervalVector box(2);
  box << Interval(-1.2, 1.2), Interval(-1.2, 1.2);
  return make_formula_property("disc", {"x", "y"}, box, {{"x^2 + y^2 - 1", ""}}, true, "bench");
}

// Certified area of the known region, as a fraction of the box.
constexpr double kDiscFraction = 3.14159265358979323846 / (2.4 * 2.4);
// di_gain: on sigma = x2 + 1/2 > 0 sliding needs k > x2 + 1/2, which fails on
// {0 <= x2 <= 1, 1/2 <= k <= x2 + 1/2} (area 1/2); on sigma < 0 it needs k > -x2 - 1/2 <= 1/2,
// which fails only at the corner (x2, k) = (-1, 1/2). Certified fraction = (5 - 1/2) / 5.
constexpr double kDiGainFraction = (5.0 - 0.5) / 5.0;

template <class P>
void run(benchmark::State& state, const P& prop, double known, int threads) {
  BnbSettings s;
  s.threads = threads;
  s.keep_leaves = false;
  s.min_width = 1e-4;
  long boxes = 0;
  double fraction = 0;
  // find the budget that certifies 99% of the known region (doubling), then time it
  long budget = 256;
  for (;; budget *= 2) {
    s.max_boxes = budget;
    const auto r = verify(prop, s);
    if (r.certified_fraction >= 0.99 * known || budget > (1L << 22)) break;
  }
  s.max_boxes = budget;
  for (auto _ : state) {
    const auto r = verify(prop, s);
    boxes = r.boxes;
    fraction = r.certified_fraction;
    benchmark::DoNotOptimize(r.boxes);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
  state.counters["boxes_per_s"] = benchmark::Counter(
      static_cast<double>(boxes) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["certified_of_known"] = fraction / known;
}

void BM_disc_99(benchmark::State& state) {
  run(state, disc(), kDiscFraction, static_cast<int>(state.range(0)));
}
void BM_di_gain_99(benchmark::State& state) {
  run(state, di_gain(), kDiGainFraction, static_cast<int>(state.range(0)));
}

void BM_tss_sliding_4096(benchmark::State& state) {
  const auto prop = tss_sliding();
  BnbSettings s;
  s.threads = static_cast<int>(state.range(0));
  s.keep_leaves = false;
  s.max_boxes = 4096;
  long boxes = 0;
  for (auto _ : state) {
    const auto r = verify(prop, s);
    boxes = r.boxes;
    benchmark::DoNotOptimize(r.boxes);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
  state.counters["boxes_per_s"] = benchmark::Counter(
      static_cast<double>(boxes) * state.iterations(), benchmark::Counter::kIsRate);
}

/// One box of the double-integrator gain problem checked alone, without the search around
/// it: the natural enclosure (one Interval evaluation of the law and plant), the mean-value
/// form (AutoDiff over intervals plus the centre) and both (Best, what verify runs). Their
/// times bound the search's boxes per second (docs/speed.md, "Interval branch and bound").
void BM_di_gain_box(benchmark::State& state) {
  const auto prop = di_gain();
  const auto form = static_cast<EnclosureForm>(state.range(0));
  IntervalVector box(4);  // undecided: k just above x2 + 1/2 on part of it
  box << Interval(0.5), Interval(0.3, 0.32), Interval(0.5), Interval(0.81, 0.83);
  BoxCheck out;
  for (auto _ : state) {
    prop.check_into(box, form, out);
    benchmark::DoNotOptimize(out.verdict);
  }
  state.SetLabel(to_string(form));
  state.counters["boxes_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The synchronization of one batch of the search on 2 threads: WorkerPool::run of 64
/// trivial jobs with one worker besides the caller (the search's batches are 64 boxes).
void BM_pool_batch(benchmark::State& state) {
  exec::WorkerPool pool(1);
  std::vector<double> slot(64);
  const std::function<void(std::size_t)> job = [&slot](std::size_t k) { slot[k] += 1.0; };
  for (auto _ : state) pool.run(slot.size(), job);
  benchmark::DoNotOptimize(slot.data());
}

}  // namespace

BENCHMARK(BM_pool_batch)->UseRealTime();
BENCHMARK(BM_di_gain_box)
    ->Arg(static_cast<int>(EnclosureForm::Natural))
    ->Arg(static_cast<int>(EnclosureForm::MeanValue))
    ->Arg(static_cast<int>(EnclosureForm::Best));
BENCHMARK(BM_tss_sliding_4096)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_disc_99)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_di_gain_99)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
