// SPDX-License-Identifier: GPL-3.0-or-later
// The documentation cannot rot: every ```toml scenario block of README.md and docs/*.md,
// and every scenario file under scenarios/{tss,hexapod,chapter5}, loads and runs briefly.
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>

#include "asmc/app/scenario.hpp"
#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<std::string> scenario_blocks(const fs::path& md) {
  const std::string text = asmc_test::read_file(md);
  std::vector<std::string> blocks;
  const std::string open = "```toml scenario\n";
  for (auto pos = text.find(open); pos != std::string::npos; pos = text.find(open, pos)) {
    pos += open.size();
    const auto end = text.find("```", pos);
    blocks.push_back(text.substr(pos, end - pos));
  }
  return blocks;
}

void run_briefly(const fs::path& file) {
  INFO(file.string());
  const auto sc = asmc::app::load_scenario(file, {"sim.t_end=0.05"});
  const auto r = asmc::app::simulate_scenario(sc);
  CHECK_FALSE(r.diverged);
  CHECK(r.t_final == Approx(0.05));
}
}  // namespace

TEST_CASE("every documented scenario example loads and runs", "[apps][docs]") {
  std::vector<fs::path> docs{asmc_test::source("README.md")};
  for (const auto& e : fs::directory_iterator(asmc_test::source("docs")))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  int found = 0;
  const auto dir = asmc_test::scratch_dir("docs-examples");
  for (const auto& md : docs) {
    int i = 0;
    for (const auto& block : scenario_blocks(md)) {
      const auto file = dir / (md.stem().string() + "-" + std::to_string(i++) + ".toml");
      std::ofstream(file) << block;
      run_briefly(file);
      ++found;
    }
  }
  CHECK(found >= 1);
}

TEST_CASE("every scenario file of the studies loads and runs", "[apps][scenarios]") {
  int found = 0;
  for (const char* sub : {"scenarios/tss", "scenarios/hexapod", "scenarios/chapter5"}) {
    const auto dir = asmc_test::source(sub);
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".toml" && e.path().filename() != "studies.toml") {
        run_briefly(e.path());
        ++found;
      }
  }
  CHECK(found >= 1);
}
