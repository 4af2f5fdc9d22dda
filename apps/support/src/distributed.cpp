// SPDX-License-Identifier: GPL-3.0-or-later
// Threads, MPI ranks (optional at build time: ASMC_WITH_MPI), interruption and checkpoints,
// shared by check, sweep, singularity map and verify (asmc/app/distributed.hpp).
#include "asmc/app/distributed.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "asmc/common/errors.hpp"
#ifdef ASMC_WITH_MPI
#include <mpi.h>
#endif

namespace fs = std::filesystem;
using nlohmann::json;

namespace asmc::app {
namespace {

volatile std::sig_atomic_t g_interrupt = 0;

extern "C" void on_interrupt(int sig) {
  g_interrupt = 1;
  std::signal(sig, SIG_DFL);  // a second signal ends the process as usual
}

#ifdef ASMC_WITH_MPI
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}
void finalize() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}
#endif

/// A rank's results (or its error) as one JSON packet for rank 0.
json packet_of(std::vector<json>&& local, const std::exception_ptr& error) {
  json p;
  if (!error) {
    p["results"] = std::move(local);
    return p;
  }
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return {{"error", e.what()}, {"input", dynamic_cast<const InputError*>(&e) != nullptr}};
  } catch (...) {
  }
  return {{"error", "unknown error"}, {"input", false}};
}

#ifdef ASMC_WITH_MPI
// A packet travels as binary: a CBOR skeleton (binary JSON: doubles bit for bit, nothing
// formatted or parsed as text) in which every string of kBlobBytes or more (a map block's
// CSV text, ~100 bytes a pose) is replaced by {"asmc-blob": length}, then those strings as
// raw bytes, in depth-first order, sent from and received into their own memory (no copy).
constexpr std::size_t kBlobBytes = std::size_t{1} << 14;
const char* const kBlobKey = "asmc-blob";

/// Moves the long strings of `j` into `blobs` (depth first), leaving placeholders.
void take_blobs(json& j, std::vector<std::string>& blobs) {
  if (j.is_string()) {
    if (j.get_ref<const std::string&>().size() < kBlobBytes) return;
    blobs.push_back(std::move(j.get_ref<std::string&>()));
    j = json{{kBlobKey, blobs.back().size()}};
  } else if (j.is_structured()) {
    for (auto& v : j) take_blobs(v, blobs);
  }
}

/// Puts the long strings back, in the order take_blobs took them; `receive` fills one.
void put_blobs(json& j, const std::function<void(std::string&)>& receive) {
  if (j.is_object() && j.size() == 1 && j.contains(kBlobKey)) {
    std::string text(j[kBlobKey].get<std::size_t>(), '\0');
    receive(text);
    j = std::move(text);
  } else if (j.is_structured()) {
    for (auto& v : j) put_blobs(v, receive);
  }
}

#endif

/// Rank r > 0: sends its packet to rank 0. Rank 0: every other rank's packet, in rank order.
/// (Collective in effect: every rank calls one of them once per run_distributed.)
void send_to_root(json packet);
std::vector<json> receive_from_ranks();

}  // namespace

int worker_threads(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void test_interrupt_tick() {
  static const long after = [] {
    const char* hook = std::getenv("ASMC_TEST_INTERRUPT_AFTER");
    return hook != nullptr ? std::atol(hook) : -1L;
  }();
  static std::atomic<long> ticks{0};
  if (after >= 0 && ticks.fetch_add(1) + 1 == after) std::raise(SIGINT);
}

bool run_parallel(std::size_t n, const std::function<json(std::size_t)>& work, int threads,
                  std::vector<json>& results, const std::function<void(std::size_t)>& done) {
  results.resize(n);
  std::size_t next = 0, finished = 0;
  for (const auto& r : results) finished += r.is_null() ? 0 : 1;
  std::exception_ptr error;
  // One lock guards next, error, finished, `done` and the test hook's tick, so an interrupt
  // raised after the N-th finished index is seen before any further index starts (a worker
  // preempted between finishing and raising cannot let the others run to the end).
  std::mutex mutex;
  auto worker = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (g_interrupt != 0 || error) return;
        i = next++;
      }
      if (i >= n) return;
      if (!results[i].is_null()) continue;
      try {
        results[i] = work(i);
        std::lock_guard<std::mutex> lock(mutex);
        ++finished;
        if (done) done(finished);
        test_interrupt_tick();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int k = std::max(1, std::min(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < k; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (const auto& r : results)
    if (r.is_null()) return false;
  return true;
}

#ifdef ASMC_WITH_MPI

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

std::vector<std::string> all_gather(const std::string& mine) {
  const Ranks ranks = mpi_ranks();
  if (ranks.size == 1) return {mine};
  const auto size = static_cast<std::size_t>(ranks.size);
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(size), offsets(size);
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (std::size_t r = 0; r < size; ++r) {
    offsets[r] = static_cast<int>(total);
    total += static_cast<std::size_t>(lens[r]);
  }
  std::string buf(total, '\0');
  MPI_Allgatherv(mine.data(), len, MPI_CHAR, buf.data(), lens.data(), offsets.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < size; ++r)
    out.push_back(
        buf.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lens[r])));
  return out;
}

namespace {
constexpr int kPacketTag = 7101;

void send_bytes(const char* data, std::size_t size) {
  MPI_Send(data, static_cast<int>(size), MPI_CHAR, 0, kPacketTag, MPI_COMM_WORLD);
}

void send_to_root(json packet) {
  std::vector<std::string> blobs;
  take_blobs(packet, blobs);
  std::string skeleton;
  json::to_cbor(packet, skeleton);
  send_bytes(skeleton.data(), skeleton.size());
  for (const auto& b : blobs) send_bytes(b.data(), b.size());  // in order (MPI keeps it)
}

std::vector<json> receive_from_ranks() {
  std::vector<json> packets;
  for (int r = 1; r < mpi_ranks().size; ++r) {
    MPI_Status status;
    MPI_Probe(r, kPacketTag, MPI_COMM_WORLD, &status);
    int size = 0;
    MPI_Get_count(&status, MPI_CHAR, &size);
    std::string skeleton(static_cast<std::size_t>(size), '\0');
    MPI_Recv(skeleton.data(), size, MPI_CHAR, r, kPacketTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    json p = json::from_cbor(skeleton);
    put_blobs(p, [r](std::string& text) {
      MPI_Recv(text.data(), static_cast<int>(text.size()), MPI_CHAR, r, kPacketTag, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
    });
    packets.push_back(std::move(p));
  }
  return packets;
}
}  // namespace

bool interrupt_requested_anywhere() {
  if (mpi_ranks().size == 1) return interrupt_requested();
  int mine = interrupt_requested() ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return any != 0;
}

#else

Ranks mpi_ranks() {
  return {};
}
std::vector<std::string> all_gather(const std::string& mine) {
  return {mine};
}
namespace {
// without MPI there is one rank: run_distributed never gets here
void send_to_root(json) {}
std::vector<json> receive_from_ranks() {
  return {};
}
}  // namespace
bool interrupt_requested_anywhere() {
  return interrupt_requested();
}

#endif

bool run_distributed(std::size_t n, const std::function<json(std::size_t)>& work, int threads,
                     std::vector<json>& results, const std::function<void(std::size_t)>& done) {
  const Ranks ranks = mpi_ranks();
  if (ranks.size == 1) return run_parallel(n, work, threads, results, done);
  results.resize(n);
  const auto size = static_cast<std::size_t>(ranks.size);
  // the indices of this rank, in order; the others are not ours
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(ranks.rank); i < n; i += size) mine.push_back(i);
  std::vector<json> local(mine.size());
  for (std::size_t k = 0; k < mine.size(); ++k) local[k] = results[mine[k]];
  std::exception_ptr error;
  try {
    run_parallel(
        mine.size(), [&](std::size_t k) { return work(mine[k]); }, threads, local,
        ranks.root() ? done : std::function<void(std::size_t)>{});
  } catch (...) {
    error = std::current_exception();
  }
  // rank 0 keeps its own results; the others send theirs to it
  if (!ranks.root()) {
    send_to_root(packet_of(std::move(local), error));
    if (error) std::rethrow_exception(error);
    return true;
  }
  std::vector<json> packets = receive_from_ranks();  // every rank's, before any error is thrown
  if (error) std::rethrow_exception(error);          // rank 0 is the first rank
  bool complete = true;
  for (std::size_t k = 0; k < local.size(); ++k) {
    if (local[k].is_null()) complete = false;
    results[k * size] = std::move(local[k]);
  }
  for (std::size_t r = 1; r < size; ++r) {
    json& p = packets[r - 1];
    if (p.contains("error")) {
      const std::string what = p["error"];
      if (p["input"].get<bool>()) throw InputError("", what);
      throw NumericalFailure(what);
    }
    auto& res = p["results"];
    for (std::size_t k = 0; k < res.size(); ++k) {
      if (res[k].is_null()) complete = false;
      results[r + k * size] = std::move(res[k]);
    }
  }
  return complete;
}

std::vector<std::vector<double>> all_gather_packets(std::size_t count,
                                                    const std::vector<std::vector<double>>& mine) {
  // one text per rank: for each packet its length, then its doubles, all as raw bytes
  std::string text;
  for (const auto& p : mine) {
    const double len = static_cast<double>(p.size());
    text.append(reinterpret_cast<const char*>(&len), sizeof len);
    text.append(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(double));
  }
  const auto texts = all_gather(text);
  const std::size_t size = texts.size();
  std::vector<std::vector<double>> out(count);
  for (std::size_t r = 0; r < size; ++r) {
    std::size_t at = 0;
    for (std::size_t k = r; k < count; k += size) {
      double len = 0;
      std::memcpy(&len, texts[r].data() + at, sizeof len);
      at += sizeof len;
      out[k].resize(static_cast<std::size_t>(len));
      std::memcpy(out[k].data(), texts[r].data() + at, out[k].size() * sizeof(double));
      at += out[k].size() * sizeof(double);
    }
  }
  return out;
}

void install_interrupt_handlers() {
  g_interrupt = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

bool interrupt_requested() {
  return g_interrupt != 0;
}

std::string fingerprint(const std::vector<std::string>& texts) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a 64
  for (const auto& t : texts) {
    for (unsigned char c : t) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xffu) * 1099511628211ULL;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void write_checkpoint(OutputDir& out, const std::string& fp, const json& state,
                      const std::string& prefix) {
  json j;
  j["fingerprint"] = fp;
  j["state"] = state;
  std::ofstream(out.file(prefix + "checkpoint.json")) << j.dump() << "\n";
}

json load_checkpoint(const fs::path& dir, const std::string& fp) {
  const fs::path file = dir / "checkpoint.json";
  if (!fs::is_regular_file(file))
    throw InputError(file.string(), "--resume: no checkpoint here (nothing to resume)");
  json j;
  try {
    std::ifstream in(file);
    j = json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(file.string(), std::string("--resume: unreadable checkpoint: ") + e.what());
  }
  if (!j.contains("fingerprint") || j["fingerprint"] != fp || !j.contains("state"))
    throw InputError(file.string() + ": fingerprint",
                     "--resume: the checkpoint belongs to other inputs (file, scenario or --set)");
  return j["state"];
}

std::vector<json> load_checkpoint(const fs::path& dir, const std::string& fp, std::size_t n) {
  const json r = load_checkpoint(dir, fp);
  if (!r.is_array() || r.size() != n)
    throw InputError((dir / "checkpoint.json").string() + ": state",
                     "--resume: expected " + std::to_string(n) + " entries");
  return r.get<std::vector<json>>();
}

int commit_resumable(OutputDir& out, bool complete, const std::string& fp,
                     const std::vector<json>& units, const std::string& command) {
  if (!complete) write_checkpoint(out, fp, units);
  return commit_resumable(out, complete, command);
}

int commit_resumable(OutputDir& out, bool complete, const std::string& command) {
  out.commit();
  if (complete) {
    std::error_code ec;
    fs::remove(out.dir() / "checkpoint.json", ec);
    return 0;
  }
  std::cerr << "asmc " << command << ": interrupted; partial result written to "
            << out.dir().string() << ", continue with --resume\n";
  return 130;
}

json exact_number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}
double exact_number(const json& v) {
  if (v.is_number()) return v.get<double>();
  const std::string s = v.is_string() ? v.get<std::string>() : "nan";
  if (s == "inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  return std::nan("");
}

}  // namespace asmc::app
