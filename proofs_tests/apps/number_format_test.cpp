// SPDX-License-Identifier: GPL-3.0-or-later
// One number format and one value per cell in the output files (docs/scenarios.md, "Number
// format of every output file"): each numeric cell is the shortest text that reads back as
// its double, and every row has as many cells as the header.
#include <catch2/catch.hpp>
#include <charconv>
#include <sstream>
#include <string>
#include <vector>

#include "asmc_test/cli.hpp"

using asmc_test::run_asmc;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// Whether `cell` is a number and, if so, whether it is its value's shortest round-trip text.
bool is_number(const std::string& cell, bool& shortest) {
  double v = 0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) return false;
  char buf[32];
  const auto w = std::to_chars(buf, buf + sizeof buf, v);
  shortest = std::string(buf, w.ptr) == cell;
  return true;
}

// Every row has the header's width; returns how many numeric cells were not shortest and
// how many numeric cells there were.
std::pair<int, int> audit_csv(const fs::path& file) {
  std::istringstream in(asmc_test::read_file(file));
  std::string line;
  std::getline(in, line);
  const std::size_t width = split(line, ',').size();
  int bad = 0, numbers = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line, ',');
    INFO(file.string() << ": " << line);
    CHECK(cells.size() == width);
    for (const auto& c : cells) {
      bool shortest = false;
      if (is_number(c, shortest)) {
        ++numbers;
        bad += shortest ? 0 : 1;
      }
    }
  }
  return {bad, numbers};
}
}  // namespace

TEST_CASE("output files: numbers in the shortest round-trip text, one value per CSV cell",
          "[apps][cli][outputs]") {
  const auto dir = scratch_dir("number-format");
  const std::string pendulum = asmc_test::source("scenarios/examples/pendulum_formula.toml");
  auto r = run_asmc("simulate " + pendulum + " --out " + (dir / "sim").string() +
                    " --set sim.t_end=0.2 --no-figure");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // the check's default parameters are the arrays initial.x1 and initial.x2 (1 dof)
  r = run_asmc("check " + pendulum + " --out " + (dir / "check").string() + " --set check.cases=3");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string header = asmc_test::read_file(dir / "check" / "cases.csv").substr(0, 40);
  CHECK(header.rfind("case,initial.x1[0],initial.x2[0],status", 0) == 0);
  for (const fs::path& f : {dir / "sim" / "trajectory.csv", dir / "check" / "cases.csv"}) {
    const auto [bad, numbers] = audit_csv(f);
    INFO(f.string());
    CHECK(numbers > 0);
    CHECK(bad == 0);
  }
}
