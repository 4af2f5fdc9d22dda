// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc reproduce`: every study of the manifest in --quick mode; the verdict of every claim
// of report.md is the one stored in proofs_tests/apps/expected/claims_quick.tsv (a claim
// flipping, appearing or disappearing fails; docs/golden.md says how to regenerate the file);
// every figure the report shows is a PNG; a bad manifest is refused before anything runs.
#include <catch2/catch.hpp>
#include <regex>
#include <sstream>

#include "asmc/app/toml_reader.hpp"
#include "asmc_test/cli.hpp"
#include "asmc_test/expected.hpp"

namespace fs = std::filesystem;
using asmc_test::run_asmc;

namespace {

const fs::path kManifest = asmc_test::source("scenarios/chapter5/studies.toml");

/// The manifest's study ids and its number of figures.
std::pair<std::vector<std::string>, std::size_t> manifest_studies() {
  const auto doc = asmc::app::TomlDocument::load(kManifest);
  std::vector<std::string> ids;
  std::size_t figures = 0;
  for (const auto& s : doc.root().sections("study")) {
    ids.push_back(s.string("id"));
    figures += s.sections("figure").size();
  }
  return {ids, figures};
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// The cells of a markdown table row (an escaped \| stays in its cell, unescaped).
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += row[++i];
    } else if (row[i] == '|') {
      out.push_back(trim(cell));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return out;
}

/// "study<TAB>verdict<TAB>claim" for every row of the report's claims table.
std::vector<std::string> claim_verdicts(const std::string& report) {
  std::vector<std::string> lines;
  const auto table = report.find("| study | claim |");
  REQUIRE(table != std::string::npos);
  std::istringstream rows(report.substr(table));
  std::string row;
  std::getline(rows, row);  // header
  std::getline(rows, row);  // rule
  static const std::regex verdict(R"(^\*\*(reproduced|partly|not reproduced)\*\*)");
  while (std::getline(rows, row) && row.rfind("| ", 0) == 0) {
    const auto c = cells(row);
    REQUIRE(c.size() == 5);
    std::smatch m;
    INFO(row);
    REQUIRE(std::regex_search(c[4], m, verdict));
    lines.push_back(c[0] + "\t" + m[1].str() + "\t" + c[1]);
  }
  return lines;
}

bool is_png(const fs::path& f) {
  const std::string head = asmc_test::read_file(f).substr(0, 8);
  return fs::file_size(f) > 8 && head == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace

TEST_CASE("asmc reproduce --quick: every claim's verdict as stored, every figure a PNG",
          "[apps][cli][reproduce]") {
  const auto [ids, figures] = manifest_studies();
  REQUIRE(ids.size() >= 9);
  std::string only;
  for (const auto& id : ids) only += " --only " + id;
  const auto out = asmc_test::scratch_dir("reproduce-quick");
  const auto r = run_asmc("reproduce --quick" + only + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string report = asmc_test::read_file(out / "report.md");
  CHECK(report.find("--quick") != std::string::npos);
  asmc_test::check_expected(
      "claims_quick.tsv",
      "# The verdict of every claim of `asmc reproduce --quick --only <every study> --out DIR`\n"
      "# (scenarios/chapter5/studies.toml; proofs_tests/apps/reproduce_cli_test.cpp).\n"
      "# Regenerate (docs/golden.md): ASMC_UPDATE_EXPECTED=1 build/release/proofs_tests/test_apps\n"
      "#   \"asmc reproduce --quick: every claim's verdict as stored, every figure a PNG\"\n"
      "# study<TAB>verdict<TAB>claim\n",
      claim_verdicts(report));
  // every figure of the manifest is in the report and is a PNG
  static const std::regex image(R"(!\[.*\]\(([^()\s]+\.png)\))");  // captions hold [ ] ( )
  std::size_t shown = 0;
  for (std::sregex_iterator it(report.begin(), report.end(), image), end; it != end; ++it) {
    const fs::path f = out / (*it)[1].str();
    INFO(f.string());
    REQUIRE(fs::exists(f));
    CHECK(is_png(f));
    ++shown;
  }
  CHECK(shown == figures);
  for (const char* f : {"runs/5.1.1/smc/trajectory.csv", "runs/5.1.1/smc/summary.json",
                        "runs/5.1.1/ideal/events.json"})  // the ideal-mode run
    CHECK(fs::file_size(out / f) > 0);
  CHECK(report.find("| 5.1.1 | Finite-time convergence") != std::string::npos);
}

TEST_CASE("asmc reproduce refuses a bad manifest and writes nothing", "[apps][cli]") {
  const auto dir = asmc_test::scratch_dir("reproduce-bad");
  std::ofstream(dir / "m.toml") << "[[study]]\nid = 'x'\ntitle = 't'\n[[study.run]]\nname = 'a'\n"
                                   "scenario = 'missing.toml'\n";
  const auto r = run_asmc("reproduce --manifest " + (dir / "m.toml").string() + " --out " +
                          (dir / "out").string());
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("m.toml: study[0].run[0].scenario: no such file") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "report.md"));
  std::ofstream(dir / "m2.toml") << "[[study]]\nid = 'x'\ntitle = 't'\ncolour = 'red'\n";
  const auto r2 = run_asmc("reproduce --manifest " + (dir / "m2.toml").string() + " --out " +
                           (dir / "out").string());
  CHECK(r2.exit_code == 2);
}

namespace {

/// `text` without its lines naming `key` (a run's wall time, the only value that differs
/// from one run to the next).
std::string without_lines_of(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(key) == std::string::npos) out += line + "\n";
  return out;
}

}  // namespace

TEST_CASE("asmc reproduce --threads: the runs simulated at once do not change the outputs",
          "[apps][cli][reproduce]") {
  std::vector<fs::path> outs;
  for (const char* threads : {"1", "3"}) {
    outs.push_back(asmc_test::scratch_dir(std::string("reproduce-threads-") + threads));
    const auto r = run_asmc("reproduce --quick --only 5.1.1 --only 5.1.2 --threads " +
                            std::string(threads) + " --out " + outs.back().string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(outs[0] / "runs")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), outs[0]);
    INFO(rel.string());
    REQUIRE(fs::exists(outs[1] / rel));
    CHECK(without_lines_of(asmc_test::read_file(e.path()), "wall_time_s") ==
          without_lines_of(asmc_test::read_file(outs[1] / rel), "wall_time_s"));
    ++compared;
  }
  CHECK(compared >= 10);  // trajectory.csv and summary.json of every run of two studies
  const auto bad = run_asmc("reproduce --quick --only 5.1.1 --threads 0 --out " +
                            asmc_test::scratch_dir("reproduce-threads-0").string());
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("--threads") != std::string::npos);
}
