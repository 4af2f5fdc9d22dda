// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc check` and `asmc sweep` on 1 and 2 threads (real time): the speed-up of the threaded
// case runner (docs/check.md). Ranks and the other workloads: bench/scale_bench.sh.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "asmc/app/check.hpp"
#include "asmc_test/suites.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "asmc-check-bench";

void BM_check(benchmark::State& state) {
  asmc::app::SuiteRunOptions o;
  o.suite = asmc_test::write_text(kDir, "check.toml",
                                  asmc_test::tss_suite_head(16, 1, "2.0") +
                                      asmc_test::parameter("disturbance.amplitude", "0.0", "2.0") +
                                      "[[property]]\ntype = \"reaching_time\"\nbound = \"2.5\"\n");
  o.out = kDir / "check-out";
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(asmc::app::run_check(o));
}

/// The sweep `asmc reproduce` runs (scenarios/suites/tss_chattering_vs_h.toml: explicit vs
/// implicit chattering against h) at the study's own horizon t_end = 10 s with 8 values of h:
/// 16 runs. The figure (gnuplot, ~70 ms) and the CSV are serial; a sweep of 2-s runs is too
/// short for them to be a small share (docs/check.md, "Speed-ups").
void BM_sweep(benchmark::State& state) {
  asmc::app::SuiteRunOptions o;
  o.suite = asmc_test::write_text(
      kDir, "sweep.toml",
      asmc_test::tss_scenario_line() +
          "metrics = [\"total_variation_per_second\", \"sigma_rms\"]\n" +
          asmc_test::parameter("sim.h", "1e-3", "1e-2", "steps = 8\nscale = \"log\"\n") +
          "[[series]]\nlabel = \"explicit\"\n[[series]]\nlabel = \"implicit\"\n"
          "set = [\"controller.discretization=implicit\"]\n");
  o.out = kDir / "sweep-out";
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(asmc::app::run_sweep(o));
}

}  // namespace

BENCHMARK(BM_check)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
