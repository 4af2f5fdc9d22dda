// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// One deterministic parallel map for every long workload (`asmc check`, `asmc sweep`,
/// `asmc singularity map`, `asmc verify`; docs/check.md "Threads, MPI, interruption"): a
/// threaded runner whose results do not depend on the number of threads, the split of its
/// indices over MPI ranks (built with ASMC_WITH_MPI), interruption by SIGINT/SIGTERM/SIGUSR1,
/// and what a checkpoint needs (a fingerprint of the inputs, doubles that read back bit for
/// bit). No asmc dependency: results are JSON values (nlohmann::json).
#include <chrono>
#include <exception>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace asmc::exec {

/// The most worker threads a run takes.
inline constexpr int kMaxThreads = 256;

/// How errors cross MPI ranks and how the executor reports its own (a thread that cannot
/// start): `kind` classifies a worker's exception (0: any), `raise` throws a kind with its
/// message on rank 0. Without a codec: kind 0, std::runtime_error.
struct ErrorCodec {
  std::function<int(const std::exception&)> kind;
  std::function<void(int, const std::string&)> raise;
};
void set_error_codec(ErrorCodec codec);

/// Number of worker threads: `requested` > 0, or the hardware's.
int worker_threads(int requested);

/// Evaluates work(i) for every i in [0, n) whose `results[i]` is null, `threads` workers
/// pulling indices in order; results[i] = work(i). Once an interrupt arrives
/// (install_interrupt_handlers) no new index is started; unstarted entries stay null.
/// Returns false when interrupted. The first exception of a worker is rethrown.
/// `done` (may be empty) is called, serialized, with the number of finished indices.
bool run_parallel(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                  int threads, std::vector<nlohmann::json>& results,
                  const std::function<void(std::size_t)>& done = {});

/// This process's place among MPI ranks (rank 0 of 1 without MPI, or when not launched by
/// mpirun). MPI is initialized on the first call and finalized at exit.
struct Ranks {
  int rank = 0, size = 1;
  bool root() const { return rank == 0; }
};
Ranks mpi_ranks();
/// run_parallel over the ranks: rank 0 deals the indices in order on demand (its own
/// workers take the next one; every other rank asks for ~30 ms of work ahead per worker and sends
/// back its results with each request), so a rank that draws cheap indices takes more of
/// them. Every rank's main thread talks MPI while `threads` workers compute (MPI calls come
/// from the main thread only: MPI_THREAD_FUNNELED). Results travel as CBOR packets (binary
/// JSON, strings as raw bytes, doubles bit for bit) and land by index, so `results` on rank 0
/// does not depend on who computed what: it is complete (null entries only for an interrupt);
/// other ranks must not write outputs. An interrupt or error on any rank stops the dealing; an
/// error is rethrown on rank 0 (InputError stays InputError). `done` is called on rank 0 with
/// the number of indices finished on all ranks.
bool run_distributed(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                     int threads, std::vector<nlohmann::json>& results,
                     const std::function<void(std::size_t)>& done = {});
/// Every rank's `mine`, in rank order, on every rank (one rank: {mine}).
std::vector<std::string> all_gather(const std::string& mine);
/// Batches of indices split over the ranks in proportion to each rank's speed (indices per
/// second of its work in the batches so far, exchanged with the packets, so every rank
/// computes the same split): a rank slowed by a busy core or by costly indices takes fewer
/// next time. The split decides only who computes what; every rank receives every packet.
class RankShares {
 public:
  /// This rank's indices of a batch of `count`, increasing (equal speeds: k % size == rank);
  /// starts timing this rank's work on them.
  std::vector<std::size_t> share(std::size_t count);
  /// `mine`: the packets of share(count), in order. Every index's packet, in order, on every
  /// rank; doubles travel bit for bit (a collective call: every rank makes it).
  std::vector<std::vector<double>> all_gather(std::size_t count,
                                              const std::vector<std::vector<double>>& mine);

 private:
  std::vector<double> rate_;  ///< indices per second by rank, 0 before the first measure
  std::vector<int> owner_;    ///< the rank of each index of the current batch
  std::chrono::steady_clock::time_point start_;
};

/// SIGINT, SIGTERM and SIGUSR1 set a flag that run_parallel polls (a second signal kills as
/// usual).
void install_interrupt_handlers();
bool interrupt_requested();
/// interrupt_requested() on any rank (a collective call: every rank must make it).
bool interrupt_requested_anywhere();
/// Test hook (docs/check.md): with ASMC_TEST_INTERRUPT_AFTER=N in the environment the N-th
/// call raises SIGINT (callers tick once per finished case, row block or batch); with
/// ASMC_TEST_REPORT_TICKS set, every call writes the line "asmc: test tick N" to stderr.
void test_interrupt_tick();

/// The inputs' fingerprint a checkpoint carries (FNV-1a 64 of the texts, hex).
std::string fingerprint(const std::vector<std::string>& texts);

/// A double as JSON that reads back bit for bit, infinities and NaN included.
nlohmann::json exact_number(double v);
double exact_number(const nlohmann::json& v);

}  // namespace asmc::exec
