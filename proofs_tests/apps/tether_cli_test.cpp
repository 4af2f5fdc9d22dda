// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc tether` (docs/flexible-tether.md): every documented ```toml tether example runs and
// writes its files; bad input is one message naming file and key, exit 2, no output.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<std::string> tether_blocks() {
  const std::string text = asmc_test::read_file(asmc_test::source("docs/flexible-tether.md"));
  std::vector<std::string> blocks;
  const std::string open = "```toml tether\n";
  for (auto pos = text.find(open); pos != std::string::npos; pos = text.find(open, pos)) {
    pos += open.size();
    blocks.push_back(text.substr(pos, text.find("```", pos) - pos));
  }
  return blocks;
}
}  // namespace

TEST_CASE("asmc tether: the documented examples run", "[apps][tether]") {
  const auto dir = asmc_test::scratch_dir("tether-docs");
  const auto blocks = tether_blocks();
  REQUIRE(blocks.size() >= 2);
  int i = 0;
  for (const auto& block : blocks) {
    const auto file = dir / ("example-" + std::to_string(i) + ".toml");
    const auto out = dir / ("out-" + std::to_string(i++));
    std::ofstream(file) << block;
    const auto r = asmc_test::run_asmc("tether " + file.string() + " --out " + out.string() +
                                       " --set sim.t_end=0.05 --set sim.record_every=0.01");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(fs::exists(out / "trajectory.csv"));
    CHECK(fs::exists(out / "trajectory.png"));
    const auto j = nlohmann::json::parse(asmc_test::read_file(out / "summary.json"));
    CHECK(j["t_final"].get<double>() == Approx(0.05));
    CHECK(j["symbolic_analyses"].get<long>() == 1);
    CHECK(j["factorizations"].get<long>() >= j["steps"].get<long>());
    CHECK_FALSE(j["diverged"].get<bool>());
    if (block.find("[convergence]") != std::string::npos) {
      CHECK(fs::exists(out / "convergence.csv"));
      CHECK(fs::exists(out / "convergence.png"));
      CHECK(j["convergence"].size() == 9);
    }
  }
}

TEST_CASE("asmc tether: bad input names file and key, exit 2, no output", "[apps][tether]") {
  const auto dir = asmc_test::scratch_dir("tether-bad");
  const auto file = dir / "bad.toml";
  std::ofstream(file) << "[tether]\nsegments = 4\n[sim]\nt_end = 0.1\n";
  struct Case {
    std::string set, expect;
  };
  for (const Case& c :
       {Case{"tether.module_mass=-1", "module_mass"}, Case{"tether.segment=3", "tether.segment"},
        Case{"tether.segments=0", "segments"}, Case{"sim.t_end=0", "sim.t_end"},
        Case{"sim.rel_tol=-1e-6", "sim.rel_tol"}, Case{"initial.beta=2", "initial.beta"},
        Case{"convergence.segments=[0]", "convergence.segments"}}) {
    const auto out = dir / "out";
    const auto r = asmc_test::run_asmc("tether " + file.string() + " --out " + out.string() +
                                       " --set " + c.set);
    INFO(c.set << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(file.string()) != std::string::npos);
    CHECK(r.output.find(c.expect) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("asmc tether: the scenario files under scenarios/tether run", "[apps][tether]") {
  const auto dir = asmc_test::scratch_dir("tether-scenarios");
  int found = 0;
  for (const auto& e : fs::directory_iterator(asmc_test::source("scenarios/tether"))) {
    if (e.path().extension() != ".toml") continue;
    const auto out = dir / e.path().stem();
    const auto r = asmc_test::run_asmc("tether " + e.path().string() + " --out " + out.string() +
                                       " --no-figure --set sim.t_end=0.05");
    INFO(e.path().string() << "\n" << r.output);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(out / "summary.json"));
    ++found;
  }
  CHECK(found >= 2);
}
