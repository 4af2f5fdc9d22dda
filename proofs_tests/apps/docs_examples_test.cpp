// SPDX-License-Identifier: GPL-3.0-or-later
// The documentation cannot rot: every ```toml scenario block of README.md and docs/*.md,
// and every scenario file under scenarios/{tss,hexapod,chapter5}, loads and runs briefly;
// the number of examples of each kind in each document is the stored one
// (proofs_tests/apps/expected/doc_examples.tsv), so an example that disappears is noticed.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "asmc/app/scenario.hpp"
#include "asmc_test/cli.hpp"
#include "asmc_test/expected.hpp"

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

/// README.md and docs/*.md, sorted.
std::vector<fs::path> documents() {
  std::vector<fs::path> docs;
  for (const auto& e : fs::directory_iterator(asmc_test::source("docs")))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  std::sort(docs.begin(), docs.end());
  docs.insert(docs.begin(), asmc_test::source("README.md"));
  return docs;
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
  const auto docs = documents();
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

TEST_CASE("docs: the number of examples of each kind per document is the stored one",
          "[apps][docs]") {
  // a kind is the info string of a fence opening with ```toml: toml, toml scenario, ...
  std::vector<std::string> counts;
  static const std::regex fence("^```(toml[a-z ]*)$");
  for (const auto& md : documents()) {
    std::map<std::string, int> kinds;
    std::istringstream text(asmc_test::read_file(md));
    bool inside = false;
    for (std::string line; std::getline(text, line);) {
      std::smatch m;
      if (!inside && std::regex_match(line, m, fence)) ++kinds[m[1].str()];
      if (line.rfind("```", 0) == 0) inside = !inside;
    }
    const std::string name = fs::relative(md, asmc_test::source("")).string();
    for (const auto& [kind, n] : kinds)
      counts.push_back(name + "\t" + kind + "\t" + std::to_string(n));
  }
  asmc_test::check_expected(
      "doc_examples.tsv",
      "# ```toml examples per document (README.md, docs/*.md): document<TAB>kind<TAB>count\n"
      "# (proofs_tests/apps/docs_examples_test.cpp). Regenerate (docs/golden.md):\n"
      "#   ASMC_UPDATE_EXPECTED=1 build/release/proofs_tests/test_apps \"docs: the number of "
      "examples of each kind per document is the stored one\"\n",
      counts);
}
