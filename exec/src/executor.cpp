// SPDX-License-Identifier: GPL-3.0-or-later
// Threads, MPI ranks (optional at build time: ASMC_WITH_MPI) and interruption, shared by
// check, sweep, singularity map and verify (asmc/exec/executor.hpp).
#include "asmc/exec/executor.hpp"

#include "asmc/exec/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>

#ifdef ASMC_WITH_MPI
#include <mpi.h>
#endif

using nlohmann::json;

namespace asmc::exec {
namespace {

ErrorCodec& codec() {
  static ErrorCodec c;
  return c;
}

[[noreturn]] void raise(int kind, const std::string& what) {
  if (codec().raise) codec().raise(kind, what);
  throw std::runtime_error(what);
}

std::exception_ptr failure(const std::string& what) {
  try {
    raise(0, what);
  } catch (...) {
    return std::current_exception();
  }
}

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

#ifdef ASMC_WITH_MPI
/// An error as JSON for rank 0: {"error": what, "kind": ErrorCodec::kind}; {} for none.
json error_fields(const std::exception_ptr& error) {
  if (!error) return json::object();
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return {{"error", e.what()}, {"kind", codec().kind ? codec().kind(e) : 0}};
  } catch (...) {
  }
  return {{"error", "unknown error"}, {"kind", 0}};
}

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

/// Worker threads evaluating indices: `take` hands out the next one (none: the worker
/// leaves; it may wait on `wake`), `store` keeps a result. Both run under `mutex`, as does the
/// test hook's tick, so an interrupt raised after the N-th finished index is seen before any
/// further index starts (a worker preempted between finishing and raising cannot let the
/// others run on). The first exception stops every worker.
class Pool {
 public:
  using Take = std::function<std::optional<std::size_t>(std::unique_lock<std::mutex>&)>;
  using Store = std::function<void(std::size_t, json&&)>;
  Pool(const std::function<json(std::size_t)>& work, Take take, Store store)
      : work_(work), take_(std::move(take)), store_(std::move(store)) {}
  ~Pool() { join(); }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  /// Starts `threads` workers on exec's WorkerPool (the caller may work too: work()).
  /// A thread that cannot start is an error (ErrorCodec::raise, kind 0), never a hang: the
  /// pool stops the threads it started, and the caller's work() returns at once.
  void start(int threads) {
    if (threads <= 0) return;
    try {
      threads_ = std::make_unique<WorkerPool>(threads);
    } catch (const ThreadStartFailure& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error)
        error = failure("could not start worker thread " + std::to_string(e.started()) + " of " +
                        std::to_string(threads) + ": " + e.what());
      wake.notify_all();
      changed.notify_all();
      return;
    }
    alive = threads;
    threads_->launch(static_cast<std::size_t>(threads), loop_);
  }
  void work() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      if (g_interrupt != 0 || error) return;
      const std::optional<std::size_t> i = take_(lock);
      if (!i || g_interrupt != 0 || error) return;
      ++busy;
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      try {
        json r = work_(*i);
        const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
        lock.lock();
        seconds_ += took.count();
        ++units_;
        store_(*i, std::move(r));
        test_interrupt_tick();
      } catch (...) {
        if (!lock.owns_lock()) lock.lock();
        if (!error) error = std::current_exception();
      }
      --busy;
      changed.notify_all();
    }
  }
  void join() {
    if (threads_) threads_->wait();
  }
  /// Mean duration of a unit on this rank so far (0 before the first).
  double mean_seconds() const { return units_ > 0 ? seconds_ / static_cast<double>(units_) : 0; }

  std::mutex mutex;
  std::condition_variable wake, changed;  // to workers; to the thread that feeds them
  int alive = 0, busy = 0;                // started workers still running; workers computing
  std::exception_ptr error;

 private:
  const std::function<json(std::size_t)>& work_;
  Take take_;
  Store store_;
  /// One worker's life: work until no index is left, then tell the feeding thread.
  const std::function<void(std::size_t)> loop_ = [this](std::size_t) {
    work();
    std::lock_guard<std::mutex> lock(mutex);
    --alive;
    changed.notify_all();
  };
  std::unique_ptr<WorkerPool> threads_;
  double seconds_ = 0;
  long units_ = 0;
};

/// The first index from `next` on whose result is still null (advancing `next` past it).
std::optional<std::size_t> next_unfinished(const std::vector<json>& results, std::size_t& next) {
  while (next < results.size() && !results[next].is_null()) ++next;
  if (next >= results.size()) return std::nullopt;
  return next++;
}

bool complete(const std::vector<json>& results) {
  for (const auto& r : results)
    if (r.is_null()) return false;
  return true;
}

}  // namespace

int worker_threads(int requested) {
  if (requested > 0) return std::min(requested, kMaxThreads);
  return static_cast<int>(
      std::clamp(std::thread::hardware_concurrency(), 1u, static_cast<unsigned>(kMaxThreads)));
}

void test_interrupt_tick() {
  static const long after = [] {
    const char* hook = std::getenv("ASMC_TEST_INTERRUPT_AFTER");
    return hook != nullptr ? std::atol(hook) : -1L;
  }();
  // ASMC_TEST_REPORT_TICKS: each tick is a line on stderr, an event tests wait for
  static const bool report = std::getenv("ASMC_TEST_REPORT_TICKS") != nullptr;
  static std::atomic<long> ticks{0};
  const long tick = ticks.fetch_add(1) + 1;
  if (report) std::fprintf(stderr, "asmc: test tick %ld\n", tick);  // one write per line
  if (after >= 0 && tick == after) std::raise(SIGINT);
}

bool run_parallel(std::size_t n, const std::function<json(std::size_t)>& work, int threads,
                  std::vector<json>& results, const std::function<void(std::size_t)>& done) {
  results.resize(n);
  std::size_t next = 0, finished = 0;
  for (const auto& r : results) finished += r.is_null() ? 0 : 1;
  Pool pool(
      work, [&](std::unique_lock<std::mutex>&) { return next_unfinished(results, next); },
      [&](std::size_t i, json&& r) {
        results[i] = std::move(r);
        ++finished;
        if (done) done(finished);
      });
  pool.start(std::max(1, std::min(threads, static_cast<int>(n))) - 1);
  pool.work();  // the calling thread is a worker too
  pool.join();
  if (pool.error) std::rethrow_exception(pool.error);
  return complete(results);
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
// A report (rank r > 0 to rank 0): the results finished since its last report, and how many
// more indices it wants or that it has finished (with its error or interrupt, if any). A deal
// (0 to r): the indices to evaluate, none when there are no more.
constexpr int kReportTag = 7101;
constexpr int kBlobTag = 7102;  // the long strings of a report, right after it
constexpr int kDealTag = 7103;

/// Reports on their way to rank 0, sent without waiting: a blocking send of a map block's CSV
/// text would spin in MPI until rank 0 looks, on a core that a worker needs. Each report's
/// bytes stay here until MPI is done with them.
class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  ~Outbox() { flush(); }

  void send(json report) {
    Parcel& p = parcels_.emplace_back();  // a deque: earlier parcels stay where they are
    take_blobs(report, p.blobs);
    json::to_cbor(report, p.skeleton);
    p.requests.resize(1 + p.blobs.size());
    MPI_Isend(p.skeleton.data(), static_cast<int>(p.skeleton.size()), MPI_CHAR, 0, kReportTag,
              MPI_COMM_WORLD, &p.requests[0]);
    for (std::size_t b = 0; b < p.blobs.size(); ++b)  // in order (MPI keeps it)
      MPI_Isend(p.blobs[b].data(), static_cast<int>(p.blobs[b].size()), MPI_CHAR, 0, kBlobTag,
                MPI_COMM_WORLD, &p.requests[b + 1]);
  }
  /// Lets MPI move the parcels on; drops those that arrived.
  void progress() {
    while (!parcels_.empty()) {
      Parcel& p = parcels_.front();
      int sent = 0;
      MPI_Testall(static_cast<int>(p.requests.size()), p.requests.data(), &sent,
                  MPI_STATUSES_IGNORE);
      if (sent == 0) return;
      parcels_.pop_front();
    }
  }
  bool empty() const { return parcels_.empty(); }
  void flush() {
    for (Parcel& p : parcels_)
      MPI_Waitall(static_cast<int>(p.requests.size()), p.requests.data(), MPI_STATUSES_IGNORE);
    parcels_.clear();
  }

 private:
  struct Parcel {
    std::string skeleton;
    std::vector<std::string> blobs;
    std::vector<MPI_Request> requests;
  };
  std::deque<Parcel> parcels_;
};

/// The report of rank `source` that MPI_Iprobe found (`status`), its blobs put back.
json receive_report(const MPI_Status& status) {
  const int source = status.MPI_SOURCE;
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string skeleton(static_cast<std::size_t>(size), '\0');
  MPI_Recv(skeleton.data(), size, MPI_CHAR, source, kReportTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  json report = json::from_cbor(skeleton);
  put_blobs(report, [source](std::string& text) {
    MPI_Recv(text.data(), static_cast<int>(text.size()), MPI_CHAR, source, kBlobTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
  });
  return report;
}

/// How long a main thread sleeps between looks for MPI messages: waking costs ~20-30 us of
/// CPU that a worker sharing the core pays, so a quarter of this rank's mean unit, in
/// [0.1, 5] ms.
std::chrono::microseconds poll_period(const Pool& pool) {
  const double us = pool.mean_seconds() * 1e6 / 4;
  if (us <= 0) return std::chrono::microseconds(1000);
  return std::chrono::microseconds(static_cast<long>(std::clamp(us, 100.0, 5000.0)));
}

/// Indices a rank asks to hold per worker beyond the one it computes: enough for ~30 ms of
/// work, 1 to 8. One ahead would do if rank 0 always answered within a unit, but its main
/// thread shares the cores with the workers: with units of ~8 ms (map blocks) a rank 1
/// holding one ahead idled ~25 % of its run, holding four ~10 % (the rest is its start-up
/// and the wait for rank 0's outputs). Long units (check cases, sweep runs) keep one, so the
/// last indices still go to whichever rank is free.
int indices_ahead(const Pool& pool) {
  const double s = pool.mean_seconds();
  if (s <= 0) return 1;
  return static_cast<int>(std::clamp(std::ceil(0.03 / s), 1.0, 8.0));
}

/// Rank 0: deals the indices of `results` still null in order (its own workers take them directly,
/// the other ranks on request), keeps every rank's results and serves reports until every rank has
/// finished. Stops dealing at an interrupt or error on any rank.
bool lead(const std::function<json(std::size_t)>& work, int workers, std::vector<json>& results,
          const std::function<void(std::size_t)>& done) {
  std::size_t next = 0, finished = 0;
  for (const auto& r : results) finished += r.is_null() ? 0 : 1;
  bool stopping = false;
  auto store = [&](std::size_t i, json&& r) {
    results[i] = std::move(r);
    ++finished;
    if (done) done(finished);
  };
  auto deal = [&]() -> std::optional<std::size_t> {
    if (stopping) return std::nullopt;
    return next_unfinished(results, next);
  };
  Pool pool(
      work, [&](std::unique_lock<std::mutex>&) { return deal(); }, store);
  pool.start(workers);
  int open = mpi_ranks().size - 1;  // ranks that have not sent their final report
  std::vector<json> errors(static_cast<std::size_t>(open) + 1);  // by rank
  std::unique_lock<std::mutex> lock(pool.mutex);
  for (;;) {
    if (g_interrupt != 0 || pool.error) stopping = true;
    lock.unlock();
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kReportTag, MPI_COMM_WORLD, &arrived, &status);
    json report = arrived != 0 ? receive_report(status) : json();
    lock.lock();
    if (arrived == 0) {
      if (open == 0 && pool.alive == 0) break;
      pool.changed.wait_for(lock, poll_period(pool));
      continue;
    }
    const auto& index = report["index"];
    auto& result = report["results"];
    for (std::size_t k = 0; k < index.size(); ++k)
      store(index[k].get<std::size_t>(), std::move(result[k]));
    if (report.contains("error")) errors[static_cast<std::size_t>(status.MPI_SOURCE)] = report;
    if (report.contains("error") || report["interrupted"].get<bool>()) stopping = true;
    if (report["final"].get<bool>()) {
      --open;
      continue;
    }
    std::vector<unsigned long long> dealt;
    for (int w = report["want"].get<int>(); w > 0; --w)
      if (const auto i = deal()) dealt.push_back(*i);
    lock.unlock();
    MPI_Send(dealt.data(), static_cast<int>(dealt.size()), MPI_UNSIGNED_LONG_LONG,
             status.MPI_SOURCE, kDealTag, MPI_COMM_WORLD);
    lock.lock();
  }
  lock.unlock();
  pool.join();
  if (pool.error) std::rethrow_exception(pool.error);  // rank 0's first, then in rank order
  for (const json& e : errors) {
    if (e.is_null()) continue;
    raise(e["kind"].get<int>(), e["error"].get<std::string>());
  }
  return complete(results);
}

/// Rank r > 0: asks rank 0 for indices (indices_ahead per worker), evaluates them on its workers
/// and reports their results, until rank 0 has no more (or an interrupt or error here).
void follow(const std::function<json(std::size_t)>& work, int workers) {
  std::deque<std::size_t> queue;
  bool closed = false;  // rank 0 has no more indices for us
  json index = json::array(), result = json::array();
  Pool pool(
      work,
      [&](std::unique_lock<std::mutex>& lock) -> std::optional<std::size_t> {
        pool.wake.wait(lock, [&] {
          return !queue.empty() || closed || g_interrupt != 0 || pool.error != nullptr;
        });
        if (queue.empty()) return std::nullopt;
        const std::size_t i = queue.front();
        queue.pop_front();
        return i;
      },
      [&](std::size_t i, json&& r) {
        index.push_back(i);
        result.push_back(std::move(r));
      });
  pool.start(workers);
  std::vector<unsigned long long> dealt;
  MPI_Request request = MPI_REQUEST_NULL;
  Outbox outbox;
  std::unique_lock<std::mutex> lock(pool.mutex);
  for (;;) {
    lock.unlock();
    outbox.progress();
    lock.lock();
    if (request != MPI_REQUEST_NULL) {
      lock.unlock();
      int arrived = 0;
      MPI_Status status;
      MPI_Test(&request, &arrived, &status);
      lock.lock();
      if (arrived != 0) {
        int count = 0;
        MPI_Get_count(&status, MPI_UNSIGNED_LONG_LONG, &count);
        if (count == 0) closed = true;
        queue.insert(queue.end(), dealt.begin(), dealt.begin() + count);
      }
    }
    const bool stop = closed || g_interrupt != 0 || pool.error;
    pool.wake.notify_all();
    if (request == MPI_REQUEST_NULL && pool.alive == 0) break;
    const int want =
        (1 + indices_ahead(pool)) * workers - pool.busy - static_cast<int>(queue.size());
    if (request == MPI_REQUEST_NULL && !stop && want > 0) {
      json report{{"index", std::move(index)},
                  {"results", std::move(result)},
                  {"want", want},
                  {"final", false},
                  {"interrupted", false}};
      index = json::array();
      result = json::array();
      lock.unlock();
      dealt.assign(static_cast<std::size_t>(want), 0);
      MPI_Irecv(dealt.data(), want, MPI_UNSIGNED_LONG_LONG, 0, kDealTag, MPI_COMM_WORLD, &request);
      outbox.send(std::move(report));
      lock.lock();
      continue;
    }
    // waiting for a deal or a send: look again soon; else a worker's finish (or, within
    // 20 ms, an interrupt) wakes us
    const auto nothing_asked = std::chrono::milliseconds(20);
    pool.changed.wait_for(
        lock, request != MPI_REQUEST_NULL || !outbox.empty()
                  ? poll_period(pool)
                  : std::chrono::duration_cast<std::chrono::microseconds>(nothing_asked));
  }
  lock.unlock();
  pool.join();
  json report = error_fields(pool.error);
  report["index"] = std::move(index);
  report["results"] = std::move(result);
  report["final"] = true;
  report["interrupted"] = g_interrupt != 0;
  outbox.send(std::move(report));
  outbox.flush();
  if (pool.error) std::rethrow_exception(pool.error);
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
bool lead(const std::function<json(std::size_t)>&, int, std::vector<json>&,
          const std::function<void(std::size_t)>&) {
  return false;
}
void follow(const std::function<json(std::size_t)>&, int) {}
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
  // every rank's main thread talks MPI (MPI_THREAD_FUNNELED) while `threads` workers compute
  const int workers = std::max(1, threads);
  if (ranks.root()) return lead(work, workers, results, done);
  follow(work, workers);
  return true;
}

std::vector<std::size_t> RankShares::share(std::size_t count) {
  const auto size = static_cast<std::size_t>(mpi_ranks().size);
  const auto rank = static_cast<std::size_t>(mpi_ranks().rank);
  if (rate_.size() != size) rate_.assign(size, 0.0);
  // unmeasured ranks count as the fastest; none below 1/16 of it, so that every rank keeps a
  // share to be measured on (a core busy for a while recovers)
  const double fastest = std::max(1.0, *std::max_element(rate_.begin(), rate_.end()));
  std::vector<double> speed(size);
  for (std::size_t r = 0; r < size; ++r)
    speed[r] = rate_[r] > 0 ? std::max(rate_[r], fastest / 16) : fastest;
  // index k to the rank that would finish its share + 1 first (ties: the lower rank): an
  // interleaved split, so costs that drift along the batch fall on every rank
  std::vector<std::size_t> held(size, 0), mine;
  owner_.assign(count, 0);
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t best = 0;
    for (std::size_t r = 1; r < size; ++r)
      if (static_cast<double>(held[r] + 1) / speed[r] <
          static_cast<double>(held[best] + 1) / speed[best])
        best = r;
    owner_[k] = static_cast<int>(best);
    ++held[best];
    if (best == rank) mine.push_back(k);
  }
  start_ = std::chrono::steady_clock::now();
  return mine;
}

std::vector<std::vector<double>> RankShares::all_gather(
    std::size_t count, const std::vector<std::vector<double>>& mine) {
  // one text per rank: the seconds its share took, then for each packet its length and its
  // doubles, all as raw bytes
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string text(reinterpret_cast<const char*>(&took), sizeof took);
  for (const auto& p : mine) {
    const double len = static_cast<double>(p.size());
    text.append(reinterpret_cast<const char*>(&len), sizeof len);
    text.append(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(double));
  }
  const auto texts = asmc::exec::all_gather(text);
  std::vector<std::vector<double>> out(count);
  for (std::size_t r = 0; r < texts.size(); ++r) {
    const char* at = texts[r].data();
    auto read = [&at] {
      double v = 0;
      std::memcpy(&v, at, sizeof v);
      at += sizeof v;
      return v;
    };
    const double seconds = read();
    std::size_t held = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (owner_[k] != static_cast<int>(r)) continue;
      out[k].resize(static_cast<std::size_t>(read()));
      if (!out[k].empty())  // an empty vector's data() may be null: no memcpy from it
        std::memcpy(out[k].data(), at, out[k].size() * sizeof(double));
      at += out[k].size() * sizeof(double);
      ++held;
    }
    // the same doubles on every rank, so the same speeds and the same next split
    if (held > 0 && seconds > 0) {
      const double measured = static_cast<double>(held) / seconds;
      rate_[r] = rate_[r] > 0 ? (rate_[r] + measured) / 2 : measured;
    }
  }
  return out;
}

void install_interrupt_handlers() {
  g_interrupt = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  // what mpirun forwards to every rank at once without ending the job (it answers SIGINT and
  // SIGTERM itself: SIGTERM to the ranks 1 s later, SIGKILL 1 s after that), and what batch
  // systems send ahead of a time limit
  std::signal(SIGUSR1, on_interrupt);
}

bool interrupt_requested() {
  return g_interrupt != 0;
}

void set_error_codec(ErrorCodec c) {
  codec() = std::move(c);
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

}  // namespace asmc::exec
