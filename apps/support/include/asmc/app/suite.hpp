// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What `asmc check` and `asmc sweep` share (docs/check.md, docs/sweep.md): sampled scenario
/// parameters applied through the --set mechanism, seeded per-case draws, a threaded
/// runner whose results do not depend on the number of threads, interruption by
/// SIGINT/SIGTERM and a checkpoint that `--resume` continues from.
#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/app/claims.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

/// One parameter of a suite: a scenario key path (any key a scenario file has, e.g.
/// "disturbance.amplitude" or "initial.x1") and how its values are drawn.
struct ParameterSpec {
  std::string key;
  std::string distribution;            // uniform | log_uniform | choice
  Eigen::VectorXd low, high;           // componentwise range (size 1 for a scalar key)
  bool vector = false;                 // the key holds an array
  std::vector<nlohmann::json> values;  // choice / explicit sweep values
  int steps = 0;                       // grid points (sweep)
  std::string where;                   // "suite.toml: parameter[i]", for messages
};

/// The value of each parameter in one case (spec order); null = the scenario's own value.
using CaseValues = std::vector<nlohmann::json>;

/// Reads the `[[parameter]]` tables. `sweep` accepts `steps`/`scale` for grids.
std::vector<ParameterSpec> read_parameters(const TomlSection& suite, bool sweep);

/// The --set assignments of a case (null values are left out), then `extra`.
std::vector<std::string> case_overrides(const std::vector<ParameterSpec>& specs,
                                        const CaseValues& values,
                                        const std::vector<std::string>& extra = {});

/// Seeded draw of case `index`: depends only on (seed, index), not on other cases or threads.
CaseValues sample_case(const std::vector<ParameterSpec>& specs, std::uint64_t seed,
                       std::size_t index);

/// Uniform in [0, 1) determined by (seed, a, b, c) alone (portable splitmix64 draws).
double unit_draw(std::uint64_t seed, std::size_t a, std::size_t b, std::size_t c);

/// A value as text for CSV cells and reports ("0.25", "0.1;0.2", "implicit").
std::string value_text(const nlohmann::json& v);
std::string number_text(double v);
/// Finite doubles as JSON numbers, NaN and infinities as null (and back).
nlohmann::json finite_or_null(double v);
double number_or_nan(const nlohmann::json& v);

/// A scenario path given in a suite: relative paths are relative to the suite's folder.
std::filesystem::path resolve_scenario(const TomlSection& suite, const std::string& key,
                                       const std::filesystem::path& suite_file);

/// Loads a case: the scenario with the overrides, simulated. InputError names the case.
RunData run_case(const std::filesystem::path& scenario, const std::vector<std::string>& overrides);

/// Number of worker threads: `requested` > 0, or the hardware's.
int worker_threads(int requested);

/// Evaluates work(i) for every i in [0, n) whose `results[i]` is null, `threads` workers
/// pulling indices in order; results[i] = work(i). Once an interrupt arrives
/// (install_interrupt_handlers) no new index is started; unstarted entries stay null.
/// Returns false when interrupted. The first exception of a worker is rethrown.
bool run_parallel(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                  int threads, std::vector<nlohmann::json>& results);

/// This process's place among MPI ranks (rank 0 of 1 without MPI, or when not launched by
/// mpirun). MPI is initialized on the first call and finalized at exit.
struct Ranks {
  int rank = 0, size = 1;
  bool root() const { return rank == 0; }
};
Ranks mpi_ranks();
/// run_parallel over the ranks: rank r takes the indices i with i % size == r (threaded
/// within the rank), then rank 0 gathers every result. On rank 0 `results` is complete
/// (null entries only for an interrupt); other ranks must not write outputs.
bool run_distributed(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                     int threads, std::vector<nlohmann::json>& results);

/// SIGINT/SIGTERM set a flag that run_parallel polls (a second signal kills as usual).
void install_interrupt_handlers();
bool interrupt_requested();

/// Checkpoint of a run in its --out folder: the suite's fingerprint and the finished cases.
/// load_checkpoint returns the results (n entries, null = not done) or throws InputError when
/// the checkpoint is missing or belongs to another suite.
std::string fingerprint(const std::vector<std::string>& texts);
void write_checkpoint(OutputDir& out, const std::string& fingerprint,
                      const std::vector<nlohmann::json>& results);
std::vector<nlohmann::json> load_checkpoint(const std::filesystem::path& dir,
                                            const std::string& fingerprint, std::size_t n);
/// Removes a checkpoint left by an earlier interrupted run (after a complete commit).
void remove_checkpoint(const std::filesystem::path& dir);

}  // namespace asmc::app
