// SPDX-License-Identifier: GPL-3.0-or-later
// Reliability of the four long workloads, `asmc check`, `asmc sweep`, `asmc singularity map`
// and `asmc verify` (docs/check.md "Threads, MPI, interruption"): an interrupted run leaves a
// consistent partial result marked partial and a checkpoint; --resume (on another thread
// count) produces the same final files as an uninterrupted run; a SIGKILLed run never leaves
// a truncated final file.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include <array>
#include <catch2/catch.hpp>
#include <functional>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"
#include "asmc_test/suites.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string suite_text(int cases) {
  return asmc_test::tss_suite_head(cases, 5, "1.0") + asmc_test::disturbance_and_rho() +
         "[[property]]\ntype = \"max_abs_u\"\nmax = 1e6\n";
}

/// One workload: its command line without --out, the files it writes, where the partial
/// run's report says how much is done.
struct Workload {
  std::string command;
  std::vector<std::string> outputs;
  std::string report;                            // the report file of a partial run
  std::function<std::size_t(const json&)> done;  // finished units in that report
  std::size_t units = 0;                         // units in all
  bool timed = false;                  // report.json holds counters.seconds and settings.threads
  std::string other = "--set seed=6";  // a change of the inputs: the checkpoint is not theirs
};

/// A file's text; for a timed report without its wall time, thread count and the replay
/// paths under --out (the only entries that depend on the run rather than the problem).
std::string result_text(const fs::path& f, bool timed) {
  const std::string text = asmc_test::read_file(f);
  if (!timed || f.extension() != ".json") return text;
  json j = json::parse(text);
  j["counters"].erase("seconds");
  j["settings"].erase("threads");
  if (j["replay"].is_object()) {
    j["replay"].erase("scenario");
    j["replay"].erase("command");
  }
  return j.dump();
}

void same_files(const fs::path& a, const fs::path& b, const Workload& w) {
  for (const auto& f : w.outputs) {
    INFO(f);
    REQUIRE(fs::exists(a / f));
    REQUIRE(fs::exists(b / f));
    CHECK(result_text(a / f, w.timed) == result_text(b / f, w.timed));
  }
}

void interrupt_then_resume(const Workload& w, const fs::path& dir, int full_exit = 0) {
  const auto full = dir / "full", cut = dir / "cut";
  auto r = run_asmc(w.command + " --out " + full.string() + " --threads 2");
  INFO(r.output);
  REQUIRE(r.exit_code == full_exit);
  // SIGINT (raised by the test hook after 5 finished units: deterministic, no timing)
  r = run_asmc(w.command + " --out " + cut.string() + " --threads 2",
               "ASMC_TEST_INTERRUPT_AFTER=5");
  INFO(r.output);
  REQUIRE(r.exit_code == 130);
  const auto j = json::parse(asmc_test::read_file(cut / w.report));
  CHECK(j["partial"] == true);
  const std::size_t done = w.done(j);
  CHECK(done >= 4);
  CHECK(done < w.units);
  REQUIRE(fs::exists(cut / "checkpoint.json"));
  // resuming with other inputs is refused
  auto other = run_asmc(w.command + " --out " + cut.string() + " --resume " + w.other);
  CHECK(other.exit_code == 2);
  CHECK(other.output.find("checkpoint") != std::string::npos);
  r = run_asmc(w.command + " --out " + cut.string() + " --resume --threads 1");
  INFO(r.output);
  REQUIRE(r.exit_code == full_exit);
  CHECK_FALSE(fs::exists(cut / "checkpoint.json"));
  same_files(full, cut, w);
}

std::function<std::size_t(const json&)> count(const std::string& key) {
  return [key](const json& j) { return j[key].get<std::size_t>(); };
}

/// A running `asmc args...` (ASMC_TEST_REPORT_TICKS set, docs/check.md) whose stderr the
/// test reads: each finished unit is the line "asmc: test tick N".
struct Child {
  pid_t pid = -1;
  FILE* err = nullptr;
};

Child start_asmc(const std::vector<std::string>& args) {
  std::vector<std::string> all{ASMC_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string ticks = "ASMC_TEST_REPORT_TICKS=1";
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  envp.push_back(ticks.data());
  envp.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    execve(ASMC_EXE, argv.data(), envp.data());
    _exit(127);
  }
  close(fds[1]);
  return {pid, fdopen(fds[0], "r")};
}

/// Reads the child's stderr up to the line "asmc: test tick n": true, or false when the
/// stream ended first (the run finished or failed before its n-th unit).
bool wait_for_tick(const Child& c, long n) {
  const std::string want = "asmc: test tick " + std::to_string(n) + "\n";
  std::array<char, 512> line{};
  while (fgets(line.data(), static_cast<int>(line.size()), c.err) != nullptr)
    if (want == line.data()) return true;
  return false;
}

/// Sends `sig`, reads stderr to its end (the child never blocks on a full pipe), waits.
int signal_and_wait(Child& c, int sig) {
  kill(c.pid, sig);
  std::array<char, 512> line{};
  while (fgets(line.data(), static_cast<int>(line.size()), c.err) != nullptr) {
  }
  fclose(c.err);
  int status = 0;
  waitpid(c.pid, &status, 0);
  return status;
}

bool has_staging(const fs::path& out) {
  if (!fs::exists(out)) return false;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind(".asmc-partial-", 0) == 0) return true;
  return false;
}

}  // namespace

TEST_CASE("asmc check: SIGINT leaves a partial result and a checkpoint; --resume completes it",
          "[apps][cli][check][resume]") {
  const auto dir = scratch_dir("check-resume");
  const auto file = asmc_test::write_text(dir, "suite.toml", suite_text(24));
  interrupt_then_resume({"check " + file.string(),
                         {"report.json", "cases.csv", "report.md"},
                         "report.json",
                         count("completed_cases"),
                         24},
                        dir);
}

TEST_CASE("asmc sweep: SIGINT leaves a partial result and a checkpoint; --resume completes it",
          "[apps][cli][sweep][resume]") {
  const auto dir = scratch_dir("sweep-resume");
  const auto file = asmc_test::write_text(
      dir, "sweep.toml",
      asmc_test::tss_scenario_line() + "set = [\"sim.t_end=0.5\"]\n" +
          "metrics = [\"peak_u\", \"sigma_rms\"]\n" +
          asmc_test::parameter("controller.rho", "2.0", "8.0", "steps = 12\n") +
          "[[series]]\nlabel = \"explicit\"\n[[series]]\nlabel = \"implicit\"\n"
          "set = [\"controller.discretization=implicit\"]\n");
  interrupt_then_resume({"sweep " + file.string(),
                         {"metrics.csv", "report.json", "report.md"},
                         "report.json",
                         count("completed_runs"),
                         24},
                        dir);
}

TEST_CASE(
    "asmc singularity map: SIGINT leaves a partial map and a checkpoint; --resume "
    "completes it",
    "[apps][cli][singularity][resume]") {
  const auto dir = scratch_dir("map-resume");
  // 31 x 61 poses: 61 blocks of one row
  const std::string file = asmc_test::source("scenarios/singularity/semi_regular_yaw.toml");
  interrupt_then_resume({"singularity map " + file + " --set 'singularity.map.points=[31,61]'",
                         {"map.csv", "locus.csv", "coordinate_locus.csv", "summary.json"},
                         "summary.json",
                         count("completed_rows"),
                         61,
                         false,
                         "--set 'singularity.map.u_range=[0.3,0.61]'"},
                        dir);
}

TEST_CASE("asmc verify: SIGINT leaves a partial report and a checkpoint; --resume completes it",
          "[apps][cli][lyapunov][resume]") {
  const auto dir = scratch_dir("verify-resume");
  const std::string file = asmc_test::source("scenarios/verify/double_integrator_gain.toml");
  const auto r = run_asmc("verify " + file + " --out " + (dir / "probe").string());
  REQUIRE(r.exit_code == 1);  // refuted: the gain range reaches below the sliding bound
  const auto probe = json::parse(asmc_test::read_file(dir / "probe" / "report.json"));
  const auto boxes = probe["counters"]["boxes"].get<std::size_t>();
  REQUIRE(boxes > 1000);  // the 4 batches before the interrupt are far from all of it
  interrupt_then_resume({"verify " + file,
                         {"report.json", "paving.dat", "replay.toml"},
                         "report.json",
                         [](const json& j) { return j["counters"]["boxes"].get<std::size_t>(); },
                         boxes,
                         true,
                         "--set search.max_boxes=19999"},
                        dir, 1);
}

TEST_CASE("asmc check and singularity map: a SIGKILLed run leaves the earlier final files whole",
          "[apps][cli][check][singularity][resume]") {
  const auto dir = scratch_dir("kill");
  const std::string map = asmc_test::source("scenarios/singularity/semi_regular_yaw.toml");
  const std::string check_big = asmc_test::write_text(dir, "big.toml", suite_text(400)).string();
  const std::string check_small = asmc_test::write_text(dir, "small.toml", suite_text(4)).string();
  struct Case {
    std::vector<std::string> small, big;  // arguments after `asmc`, without --out
    std::vector<std::string> outputs;     // the JSON report first
  };
  const std::vector<Case> cases{
      {{"check", check_small}, {"check", check_big}, {"report.json", "cases.csv", "report.md"}},
      {{"singularity", "map", map, "--set", "singularity.map.points=[11,11]"},
       {"singularity", "map", map, "--set", "singularity.map.points=[2000,2000]"},
       {"summary.json", "map.csv", "locus.csv"}}};
  for (const Case& c : cases) {
    const auto out = dir / (c.small[0] + "-out"), first = dir / (c.small[0] + "-first");
    auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& a : v) s += "'" + a + "' ";
      return s;
    };
    REQUIRE(run_asmc(join(c.small) + "--out " + out.string()).exit_code == 0);
    REQUIRE(run_asmc(join(c.small) + "--out " + first.string()).exit_code == 0);
    // killed after the 1st, 20th and 200th finished unit (of 400 cases, of 2000 map rows)
    for (long tick : {1L, 20L, 200L}) {
      std::vector<std::string> args = c.big;
      for (const char* a : {"--out", out.c_str(), "--threads", "2"}) args.emplace_back(a);
      Child child = start_asmc(args);
      REQUIRE(child.pid > 0);
      INFO(c.big[0] << " killed after tick " << tick);
      REQUIRE(wait_for_tick(child, tick));
      CHECK(has_staging(out));  // the kill lands while the run has staged files
      const int status = signal_and_wait(child, SIGKILL);
      CHECK(WIFSIGNALED(status));
      // the final files are the earlier run's, whole (the killed run only had a staging folder)
      for (const auto& f : c.outputs)
        CHECK(asmc_test::read_file(first / f) == asmc_test::read_file(out / f));
      CHECK_NOTHROW(json::parse(asmc_test::read_file(out / c.outputs[0])));  // the report
    }
  }
}

TEST_CASE("asmc check: SIGUSR1 stops it like SIGINT (a partial report and a checkpoint)",
          "[apps][cli][check][resume]") {
  // SIGUSR1 is what mpirun forwards to every rank and what batch systems send before a time
  // limit (docs/check.md, "Interruption")
  const auto dir = scratch_dir("usr1");
  const auto out = dir / "out";
  const std::string suite = asmc_test::write_text(dir, "big.toml", suite_text(400)).string();
  Child child = start_asmc({"check", suite, "--out", out.string(), "--threads", "2"});
  REQUIRE(child.pid > 0);
  REQUIRE(wait_for_tick(child, 5));  // 5 cases finished: the handlers are in place
  const int status = signal_and_wait(child, SIGUSR1);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto report = json::parse(asmc_test::read_file(out / "report.json"));
  CHECK(report["status"] == "partial");
  CHECK(report["completed_cases"].get<int>() >= 5);
  CHECK(report["completed_cases"].get<int>() < 400);
  CHECK(fs::exists(out / "checkpoint.json"));
}
