// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc check` and `asmc sweep` on 1 and 2 threads (real time): the speed-up of the threaded
// case runner (docs/check.md). Ranks: see docs/check.md for the mpirun command.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "asmc/app/check.hpp"

namespace fs = std::filesystem;

namespace {

fs::path suite_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "asmc-check-bench";
  fs::create_directories(dir);
  std::ofstream(dir / name) << "scenario = \"" << ASMC_SOURCE_DIR
                            << "/scenarios/chapter5/tss_5_1_1_smc.toml\"\n"
                            << text;
  return dir / name;
}

void BM_check(benchmark::State& state) {
  asmc::app::SuiteRunOptions o;
  o.suite = suite_file("check.toml", R"(cases = 16
set = ["sim.t_end=2.0"]
[[parameter]]
key = "disturbance.amplitude"
low = 0.0
high = 2.0
[[property]]
type = "reaching_time"
bound = "2.5"
)");
  o.out = fs::temp_directory_path() / "asmc-check-bench" / "check-out";
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(asmc::app::run_check(o));
}

void BM_sweep(benchmark::State& state) {
  asmc::app::SuiteRunOptions o;
  o.suite = suite_file("sweep.toml", R"(set = ["sim.t_end=2.0"]
metrics = ["total_variation_per_second"]
[[parameter]]
key = "sim.h"
low = 1e-3
high = 1e-2
steps = 8
scale = "log"
)");
  o.out = fs::temp_directory_path() / "asmc-check-bench" / "sweep-out";
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(asmc::app::run_sweep(o));
}

}  // namespace

BENCHMARK(BM_check)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
