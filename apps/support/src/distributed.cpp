// SPDX-License-Identifier: GPL-3.0-or-later
// Cases across MPI ranks (optional at build time: ASMC_WITH_MPI, docs/check.md).
#include <cstdlib>

#include "asmc/app/suite.hpp"
#include "asmc/common/errors.hpp"
#ifdef ASMC_WITH_MPI
#include <mpi.h>
#endif

namespace asmc::app {

#ifdef ASMC_WITH_MPI
namespace {
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}
void finalize() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}
}  // namespace

Ranks mpi_ranks() {
  static const Ranks ranks = [] {
    Ranks r;
    if (!launched_by_mpirun()) return r;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit(finalize);
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
    return r;
  }();
  return ranks;
}

bool run_distributed(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                     int threads, std::vector<nlohmann::json>& results) {
  const Ranks ranks = mpi_ranks();
  if (ranks.size == 1) return run_parallel(n, work, threads, results);
  results.resize(n);
  // the indices of this rank, in order; the others are not ours
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(ranks.rank); i < n;
       i += static_cast<std::size_t>(ranks.size))
    mine.push_back(i);
  std::vector<nlohmann::json> local(mine.size());
  for (std::size_t k = 0; k < mine.size(); ++k) local[k] = results[mine[k]];
  std::exception_ptr error;
  try {
    run_parallel(
        mine.size(), [&](std::size_t k) { return work(mine[k]); }, threads, local);
  } catch (...) {
    error = std::current_exception();
  }
  // gather: every rank sends its results as one JSON text (an error as {"error": message})
  nlohmann::json packet;
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      packet = {{"error", e.what()}, {"input", dynamic_cast<const InputError*>(&e) != nullptr}};
    }
  } else {
    packet = {{"results", local}};
  }
  const std::string text = packet.dump();
  if (!ranks.root()) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, 7, MPI_COMM_WORLD);
    if (error) std::rethrow_exception(error);
    return true;
  }
  std::vector<nlohmann::json> packets{packet};
  for (int r = 1; r < ranks.size; ++r) {
    MPI_Status st;
    MPI_Probe(r, 7, MPI_COMM_WORLD, &st);
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    std::string buf(static_cast<std::size_t>(len), '\0');
    MPI_Recv(buf.data(), len, MPI_CHAR, r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    packets.push_back(nlohmann::json::parse(buf));
  }
  bool complete = true;
  for (int r = 0; r < ranks.size; ++r) {
    const auto& p = packets[static_cast<std::size_t>(r)];
    if (p.contains("error")) {
      const std::string what = p["error"];
      if (p["input"].get<bool>()) throw InputError("", what);
      throw NumericalFailure(what);
    }
    const auto& res = p["results"];
    for (std::size_t k = 0; k < res.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(r) + k * static_cast<std::size_t>(ranks.size);
      results[i] = res[k];
      if (res[k].is_null()) complete = false;
    }
  }
  return complete;
}

#else

Ranks mpi_ranks() {
  return {};
}

bool run_distributed(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work,
                     int threads, std::vector<nlohmann::json>& results) {
  return run_parallel(n, work, threads, results);
}

#endif

}  // namespace asmc::app
