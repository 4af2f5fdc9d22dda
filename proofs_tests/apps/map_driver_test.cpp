// SPDX-License-Identifier: GPL-3.0-or-later
// The driver of `asmc singularity map` (apps/support/singularity_map.hpp), without the
// binary: its blocks joined by write_map_tables give map.csv, locus.csv and
// coordinate_locus.csv equal to what the library computes for the whole grid
// (singularity::compute_map_rows, sign_change_cells): every number reads back bit for bit,
// rows in grid order, the loci the same cells; map.npy holds the same doubles as map.csv. A
// partial map holds exactly its finished blocks and no loci.
#include <algorithm>
#include <catch2/catch.hpp>
#include <charconv>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "asmc/app/singularity_map.hpp"
#include "asmc/common/npy.hpp"
#include "asmc_test/cli.hpp"

namespace sg = asmc::singularity;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Fixture {
  asmc::HexapodParameters params;
  asmc::Hexapod hexapod;
  double length;
  sg::MapSpec spec;
  Fixture()
      : params(make_params()), hexapod(params), length(params.geometry.characteristic_length()) {
    spec.pose = asmc::VecN<double>::Zero(6);
    spec.pose(2) = 0.4036;
    spec.axes = {2, 5};  // Z and yaw: the locus is yaw = pi/2 at every height
    spec.lower = {0.3, 1.2};
    spec.upper = {0.6, 1.9};
    spec.points = {17, 150};  // 150 rows: blocks of 3 rows, 50 blocks
  }
  static asmc::HexapodParameters make_params() {
    asmc::HexapodParameters p;
    p.geometry = asmc::make_semi_regular_hexapod({}, "gen");
    return p;
  }
};

std::vector<std::vector<double>> csv_numbers(const fs::path& file, std::string& header) {
  std::ifstream in(file);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) {
      double v = 0;
      const auto r = std::from_chars(c.data(), c.data() + c.size(), v);
      REQUIRE(r.ec == std::errc());
      rows.back().push_back(v);
    }
  }
  return rows;
}

/// The rows of a (rows, 7) float64 .npy file, its header checked byte for byte.
std::vector<std::vector<double>> npy_rows(const fs::path& file, std::size_t rows) {
  const std::string bytes = asmc_test::read_file(file);
  const std::string header = asmc::npy_header(rows, 7);
  REQUIRE(bytes.size() == header.size() + rows * 7 * sizeof(double));
  CHECK(bytes.substr(0, header.size()) == header);
  std::vector<std::vector<double>> out(rows, std::vector<double>(7));
  for (std::size_t k = 0; k < rows; ++k)
    std::memcpy(out[k].data(), bytes.data() + header.size() + k * 7 * sizeof(double),
                7 * sizeof(double));
  return out;
}

std::vector<json> all_blocks(const Fixture& f) {
  std::vector<json> blocks;
  for (std::size_t b = 0; b < asmc::app::map_blocks(f.spec); ++b)
    blocks.push_back(asmc::app::map_block(f.hexapod, f.length, f.spec, b));
  return blocks;
}

std::set<std::pair<double, double>> cells(const std::vector<std::array<double, 2>>& c) {
  std::set<std::pair<double, double>> s;
  for (const auto& x : c) s.insert({x[0], x[1]});
  return s;
}

std::set<std::pair<double, double>> cells(const std::vector<std::vector<double>>& rows) {
  std::set<std::pair<double, double>> s;
  for (const auto& r : rows) s.insert({r.at(0), r.at(1)});
  return s;
}

}  // namespace

TEST_CASE("map driver: map.csv and the loci equal the library's map of the whole grid",
          "[apps][singularity][map]") {
  const Fixture f;
  REQUIRE(asmc::app::map_blocks(f.spec) > 1);
  const auto dir = asmc_test::scratch_dir("map-driver");
  asmc::app::MapTables tables;
  {
    asmc::app::OutputDir out(dir);
    tables = asmc::app::write_map_tables(out, f.spec, {"Z", "phi3"}, all_blocks(f), true);
    out.commit();
  }
  const int nu = f.spec.points[0], nv = f.spec.points[1];
  const auto lib = sg::compute_map_rows(f.hexapod, f.length, f.spec, 0, nv);
  std::string header;
  const auto rows = csv_numbers(dir / "map.csv", header);
  CHECK(header == "Z,phi3,det,sigma_min,condition,rank,rate_map_det");
  REQUIRE(rows.size() == lib.size());
  CHECK(tables.rows_done == static_cast<std::size_t>(nv));
  for (std::size_t k = 0; k < lib.size(); ++k) {
    const auto& p = lib[k];
    INFO("pose " << k);
    CHECK(rows[k] == std::vector<double>{p.u, p.v, p.det, p.sigma_min, p.condition,
                                         static_cast<double>(p.rank), p.rate_map_det});
  }
  CHECK(npy_rows(dir / "map.npy", rows.size()) == rows);
  const auto locus = csv_numbers(dir / "locus.csv", header);
  CHECK(header == "Z,phi3");
  CHECK(cells(locus) == cells(sg::sign_change_cells(lib, nu, nv, &sg::MapPoint::det)));
  CHECK(locus.size() == static_cast<std::size_t>(nu - 1));  // one cell per Z column
  CHECK(tables.locus_cells == locus.size());
  const auto coord = csv_numbers(dir / "coordinate_locus.csv", header);
  CHECK(cells(coord) == cells(sg::sign_change_cells(lib, nu, nv, &sg::MapPoint::rate_map_det)));
  CHECK(tables.coordinate_cells == coord.size());
}

TEST_CASE("map driver: a partial map holds exactly its finished blocks, in grid order, no loci",
          "[apps][singularity][map][resume]") {
  const Fixture f;
  auto blocks = all_blocks(f);
  const int per_block = asmc::app::map_block_rows(f.spec);
  // blocks 1, 2 and the last finished (as after an interrupt with 3 workers)
  std::vector<std::size_t> kept{1, 2, blocks.size() - 1};
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (std::find(kept.begin(), kept.end(), b) == kept.end()) blocks[b] = nullptr;
  const auto dir = asmc_test::scratch_dir("map-driver-partial");
  asmc::app::MapTables tables;
  {
    asmc::app::OutputDir out(dir);
    tables = asmc::app::write_map_tables(out, f.spec, {"Z", "phi3"}, blocks, false);
    out.commit();
  }
  CHECK_FALSE(fs::exists(dir / "locus.csv"));
  CHECK_FALSE(fs::exists(dir / "coordinate_locus.csv"));
  std::string header;
  const auto rows = csv_numbers(dir / "map.csv", header);
  const int nu = f.spec.points[0], nv = f.spec.points[1];
  std::vector<asmc::singularity::MapPoint> expected;
  for (std::size_t b : kept) {
    const int begin = static_cast<int>(b) * per_block;
    const auto part =
        sg::compute_map_rows(f.hexapod, f.length, f.spec, begin, std::min(begin + per_block, nv));
    expected.insert(expected.end(), part.begin(), part.end());
  }
  REQUIRE(rows.size() == expected.size());
  CHECK(tables.rows_done * static_cast<std::size_t>(nu) == expected.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(rows[k][0] == expected[k].u);
    CHECK(rows[k][1] == expected[k].v);
    CHECK(rows[k][3] == expected[k].sigma_min);
  }
  CHECK(npy_rows(dir / "map.npy", rows.size()) == rows);  // the finished rows only, like map.csv
}

TEST_CASE("map driver: map.npy is the same from the blocks' bytes and from their CSV text",
          "[apps][singularity][map][resume]") {
  const Fixture f;
  auto blocks = all_blocks(f);
  const auto rows = static_cast<std::size_t>(asmc::app::map_block_rows(f.spec));
  for (const auto& b : blocks) {
    REQUIRE(b["npy"].is_binary());
    CHECK(b["npy"].get_binary().size() == rows * f.spec.points[0] * 7 * sizeof(double));
  }
  // without the bytes (a checkpoint's blocks), with them, and every other block without
  auto text_only = blocks, mixed = blocks;
  asmc::app::drop_map_npy_rows(text_only);
  for (const auto& b : text_only) CHECK_FALSE(b.contains("npy"));
  for (std::size_t b = 0; b < mixed.size(); b += 2) mixed[b].erase("npy");
  std::vector<std::string> npy, csv;
  for (const auto* variant : {&blocks, &text_only, &mixed}) {
    const auto dir = asmc_test::scratch_dir("map-driver-npy-" + std::to_string(npy.size()));
    {
      asmc::app::OutputDir out(dir);
      asmc::app::write_map_tables(out, f.spec, {"Z", "phi3"}, *variant, true);
      out.commit();
    }
    npy.push_back(asmc_test::read_file(dir / "map.npy"));
    csv.push_back(asmc_test::read_file(dir / "map.csv"));
  }
  CHECK(npy[0].size() > 7 * sizeof(double) * blocks.size());
  CHECK(npy[1] == npy[0]);
  CHECK(npy[2] == npy[0]);
  CHECK(csv[1] == csv[0]);
  CHECK(csv[2] == csv[0]);
}
