// SPDX-License-Identifier: GPL-3.0-or-later
// Reliability of `asmc check` and `asmc sweep` (docs/check.md): an interrupted run leaves a
// consistent partial result marked partial and a checkpoint; --resume produces the same final
// files as an uninterrupted run; a SIGKILLed run never leaves a truncated final file.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {

std::string suite_text(int cases) {
  return "scenario = \"" + asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml").string() +
         "\"\ncases = " + std::to_string(cases) + R"(
seed = 5
set = ["sim.t_end=1.0"]
[[parameter]]
key = "disturbance.amplitude"
low = 0.0
high = 2.0
[[parameter]]
key = "controller.rho"
low = 4.0
high = 8.0
[[property]]
type = "max_abs_u"
max = 1e6
)";
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

void same_files(const fs::path& a, const fs::path& b, const std::vector<std::string>& names) {
  for (const auto& f : names) {
    INFO(f);
    REQUIRE(fs::exists(a / f));
    REQUIRE(fs::exists(b / f));
    CHECK(asmc_test::read_file(a / f) == asmc_test::read_file(b / f));
  }
}

void interrupt_then_resume(const std::string& command, const fs::path& file, const fs::path& dir,
                           const std::vector<std::string>& outputs, const std::string& count_key) {
  const auto full = dir / "full", cut = dir / "cut";
  auto r = run_asmc(command + " " + file.string() + " --out " + full.string() + " --threads 2");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // SIGINT (raised by the test hook after 5 finished cases: deterministic, no timing)
  r = run_asmc(command + " " + file.string() + " --out " + cut.string() + " --threads 2",
               "ASMC_TEST_INTERRUPT_AFTER=5");
  INFO(r.output);
  REQUIRE(r.exit_code == 130);
  auto j = nlohmann::json::parse(asmc_test::read_file(cut / "report.json"));
  CHECK(j["partial"] == true);
  const std::size_t done = j[count_key];
  CHECK(done >= 5);
  CHECK(done < 24);
  REQUIRE(fs::exists(cut / "checkpoint.json"));
  // resuming with another suite is refused
  auto other =
      run_asmc(command + " " + file.string() + " --out " + cut.string() + " --resume --set seed=6");
  CHECK(other.exit_code == 2);
  CHECK(other.output.find("checkpoint") != std::string::npos);
  r = run_asmc(command + " " + file.string() + " --out " + cut.string() + " --resume --threads 1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(cut / "checkpoint.json"));
  same_files(full, cut, outputs);
}

}  // namespace

TEST_CASE("asmc check: SIGINT leaves a partial result and a checkpoint; --resume completes it",
          "[apps][cli][check][resume]") {
  const auto dir = scratch_dir("check-resume");
  interrupt_then_resume("check", write(dir, "suite.toml", suite_text(24)), dir,
                        {"report.json", "cases.csv", "report.md"}, "completed_cases");
}

TEST_CASE("asmc sweep: SIGINT leaves a partial result and a checkpoint; --resume completes it",
          "[apps][cli][sweep][resume]") {
  const auto dir = scratch_dir("sweep-resume");
  const auto file =
      write(dir, "sweep.toml",
            "scenario = \"" + asmc_test::source("scenarios/chapter5/tss_5_1_1_smc.toml").string() +
                R"("
set = ["sim.t_end=0.5"]
metrics = ["peak_u", "sigma_rms"]
[[parameter]]
key = "controller.rho"
low = 2.0
high = 8.0
steps = 12
[[series]]
label = "explicit"
[[series]]
label = "implicit"
set = ["controller.discretization=implicit"]
)");
  interrupt_then_resume("sweep", file, dir, {"metrics.csv", "report.json", "report.md"},
                        "completed_runs");
}

TEST_CASE("asmc check: a SIGKILLed run leaves the earlier final files whole",
          "[apps][cli][check][resume]") {
  const auto dir = scratch_dir("check-kill");
  const auto file = write(dir, "suite.toml", suite_text(400));
  const auto out = dir / "out", first = dir / "first";
  auto r = run_asmc("check " + write(dir, "small.toml", suite_text(4)).string() + " --out " +
                    out.string());
  REQUIRE(r.exit_code == 0);
  r = run_asmc("check " + (dir / "small.toml").string() + " --out " + first.string());
  REQUIRE(r.exit_code == 0);
  for (int delay_ms : {50, 300, 900}) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      execl(ASMC_EXE, ASMC_EXE, "check", file.c_str(), "--out", out.c_str(), "--threads", "2",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    INFO("killed after " << delay_ms << " ms");
    CHECK(WIFSIGNALED(status));
    // the final files are the earlier run's, whole (the killed run only had a staging folder)
    same_files(first, out, {"report.json", "cases.csv", "report.md"});
    CHECK_NOTHROW(nlohmann::json::parse(asmc_test::read_file(out / "report.json")));
  }
}
