// SPDX-License-Identifier: GPL-3.0-or-later
// The map's block layout (map.hpp: about 64 blocks of whole rows, at most ~4096 poses) and
// the unit-consistent matrix of raw Plücker lines (analyser.hpp), by hand.
#include <catch2/catch.hpp>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/map.hpp"

namespace sg = asmc::singularity;

namespace {
sg::MapSpec grid(int nu, int nv) {
  sg::MapSpec s;
  s.points = {nu, nv};
  return s;
}
}  // namespace

TEST_CASE("map blocks: whole rows, about 64 blocks, at most 4096 poses, covering the grid",
          "[singularity][map]") {
  // 200 rows: ceil(200 / 64) = 4 rows a block (40 poses), 50 blocks, the last one full
  CHECK(sg::map_block_rows(grid(10, 200)) == 4);
  CHECK(sg::map_blocks(grid(10, 200)) == 50);
  CHECK(sg::map_block_range(grid(10, 200), 49) == std::pair<int, int>{196, 200});
  // 5000 poses a row: one row a block
  CHECK(sg::map_block_rows(grid(5000, 130)) == 1);
  CHECK(sg::map_blocks(grid(5000, 130)) == 130);
  // 1000 x 1000: ceil(1000 / 64) = 16 rows would be 16000 poses; 4096 / 1000 = 4 rows
  const sg::MapSpec big = grid(1000, 1001);
  CHECK(sg::map_block_rows(big) == 4);
  REQUIRE(sg::map_blocks(big) == 251);
  int next = 0;
  for (std::size_t b = 0; b < sg::map_blocks(big); ++b) {
    const auto [begin, end] = sg::map_block_range(big, b);
    CHECK(begin == next);
    CHECK(end > begin);
    next = end;
  }
  CHECK(next == 1001);  // the last block holds the one remaining row
  CHECK(sg::hexapod_coordinates() ==
        std::vector<std::string>{"X", "Y", "Z", "phi1", "phi2", "phi3"});
}

TEST_CASE("unit-consistent lines: rows [p / |p|, q / (|p| L)]", "[singularity]") {
  std::vector<sg::Vec6<double>> lines(6, sg::Vec6<double>::Zero());
  for (int i = 0; i < 6; ++i) {
    lines[static_cast<std::size_t>(i)](i % 3) = 2.0;            // p = 2 e_i
    lines[static_cast<std::size_t>(i)](3 + (i + 1) % 3) = 4.0;  // q = 4 e_(i+1), p.q = 0
  }
  const sg::Mat6<double> W = sg::unit_consistent_lines(lines, 0.5);
  for (int i = 0; i < 6; ++i) {
    CHECK(W(i, i % 3) == 1.0);
    CHECK(W(i, 3 + (i + 1) % 3) == 4.0 / (2.0 * 0.5));
    CHECK(W.row(i).cwiseAbs().sum() == 1.0 + 4.0);
  }
}
