// SPDX-License-Identifier: GPL-3.0-or-later
// The examples of docs/singularity.md, run through the built `asmc` binary (test_apps:
// module tests do not depend on the binary).
#include <catch2/catch.hpp>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/map.hpp"
#include "asmc_test/cli.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  return asmc_test::run_asmc(args).exit_code;
}
std::string scenario(const std::string& name) {
  return (fs::path(ASMC_SOURCE_DIR) / "scenarios" / "singularity" / name).string();
}
fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(ASMC_BINARY_DIR) / "test_singularity_out" / name;
  fs::remove_all(p);
  return p;
}
nlohmann::json load(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}
/// The cells of map.csv's rows, its header left out.
std::vector<std::vector<std::string>> map_rows(const fs::path& p) {
  std::ifstream csv(p);
  std::string line;
  std::getline(csv, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    rows.emplace_back();
    for (std::string cell; std::getline(row, cell, ',');) rows.back().push_back(cell);
  }
  return rows;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("docs/singularity.md: classify examples", "[singularity][apps]") {
  const auto out = fresh("classify_yaw");
  REQUIRE(run("singularity classify " + scenario("semi_regular_yaw.toml") + " --out " +
              out.string()) == 0);
  const auto j = load(out / "classify.json");
  CHECK(j["rank"] == 5);
  CHECK(j["kind"] == "mechanism");
  REQUIRE(j["circuits"].size() == 1);
  CHECK(j["circuits"][0]["legs"].size() == 6);
  const std::string label = j["circuits"][0]["label"];
  CHECK((label == "5a" || label == "5b"));

  const auto home = fresh("classify_home");
  REQUIRE(run("singularity classify " + scenario("telescope_xy.toml") + " --out " +
              home.string()) == 0);
  CHECK(load(home / "classify.json")["kind"] == "regular");
  const auto zxz = fresh("classify_zxz");
  REQUIRE(run("singularity classify " + scenario("telescope_xy.toml") +
              " --set plant.orientation=euler_zxz --out " + zxz.string()) == 0);
  const auto jz = load(zxz / "classify.json");
  CHECK(jz["kind"] == "orientation coordinates");
  CHECK(jz["rank"] == 6);
}

TEST_CASE("docs/singularity.md: exact classify (CGAL) of rational poses", "[singularity][apps]") {
  // platform exactly in the base plane: all six legs coplanar, rank 3 exactly
  const auto flat = fresh("classify_exact_flat");
  REQUIRE(run("singularity classify " + scenario("telescope_xy.toml") +
              " --exact 0,0,0,1,0,0,0 --out " + flat.string()) == 0);
  const auto jf = load(flat / "classify.json");
  CHECK(jf["mode"] == "exact");
  CHECK(jf["det_raw_sign"] == 0);
  CHECK(jf["rank"] == 3);
  CHECK(jf["kind"] == "mechanism");
  // all legs in the plane z = 0: the null space is the hand-derived 3-D space of twists whose
  // velocity is normal to the plane at each of its points: w_z = 0, v_O,x = v_O,y = 0
  CHECK(jf["null_space_dimension"] == 3);
  REQUIRE(jf["null_twists"].size() == 3);
  for (const auto& t : jf["null_twists"]) {
    CHECK(t["w"][2] == "0");
    CHECK(t["v_O"][0] == "0");
    CHECK(t["v_O"][1] == "0");
  }
  // home position, R = I: regular, with the sign of the numeric det (-5.21)
  const auto home = fresh("classify_exact_home");
  REQUIRE(run("singularity classify " + scenario("telescope_xy.toml") +
              " --exact 0,0,2018/5000,2,0,0,0 --out " + home.string()) == 0);
  const auto jh = load(home / "classify.json");
  CHECK(jh["det_raw_sign"] == -1);
  CHECK(jh["rank"] == 6);
  CHECK(jh["circuits"].empty());
  CHECK(jh["null_space_dimension"] == 0);
  // a custom hexapod whose legs at one exact pose belong to the linear complex of the screw
  // with axis z and pitch 1/2 (scenario comment): the null twist is that screw, exactly
  const auto cx = fresh("classify_exact_complex");
  REQUIRE(run("singularity classify " + scenario("linear_complex_5a.toml") + " --out " +
              cx.string()) == 0);
  const auto jc = load(cx / "classify.json");
  CHECK(jc["det_raw_sign"] == 0);
  CHECK(jc["rank"] == 5);
  REQUIRE(jc["null_twists"].size() == 1);
  const auto& t = jc["null_twists"][0];
  CHECK(t["w"] == nlohmann::json({"0", "0", "1"}));
  CHECK(t["v_O"] == nlohmann::json({"0", "0", "1/2"}));
  CHECK(t["pitch"] == "1/2");
  CHECK(t["pitch_m_per_rad"] == 0.5);
  CHECK(t["axis_point"] == nlohmann::json({"0", "0", "0"}));
  CHECK(t["axis_direction_double"] == nlohmann::json({0.0, 0.0, 1.0}));
  CHECK(t["translation"] == false);
  REQUIRE(jc["circuits"].size() == 1);
  CHECK(jc["circuits"][0]["label"] == "5a");
  // bad input: exit 2, nothing written
  const auto bad = fresh("classify_exact_bad");
  CHECK(run("singularity classify " + scenario("telescope_xy.toml") +
            " --exact 0,0,x,1,0,0,0 --out " + bad.string()) == 2);
  CHECK(run("singularity classify " + scenario("telescope_xy.toml") + " --exact 0,0,1 --out " +
            bad.string()) == 2);
  CHECK(run("singularity classify " + scenario("telescope_xy.toml") +
            " --exact 0,0,0,1,0,0,0 --pose 0,0,0,0,0,0 --out " + bad.string()) == 2);
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("docs/singularity.md: mesh example writes OFF, picture and residual",
          "[singularity][apps][mesh]") {
  const auto out = fresh("mesh");
  REQUIRE(run("singularity mesh " + scenario("telescope_locus_mesh.toml") + " --out " +
              out.string()) == 0);
  const auto j = load(out / "summary.json");
  CHECK(j["triangles"].get<int>() > 50);
  CHECK(j["relative_residual"].get<double>() < 1e-6);
  CHECK(fs::file_size(out / "locus.png") > 1000);
  std::ifstream off(out / "locus.off");
  std::string magic;
  std::size_t nv = 0, nt = 0;
  off >> magic >> nv >> nt;
  CHECK(magic == "OFF");
  CHECK(nv == j["vertices"].get<std::size_t>());
  CHECK(nt == j["triangles"].get<std::size_t>());
  const auto bad = fresh("mesh_bad");
  CHECK(run("singularity mesh " + scenario("telescope_locus_mesh.toml") +
            " --set singularity.mesh.facet_size=-1 --out " + bad.string()) == 2);
  CHECK(run("singularity mesh " + scenario("telescope_xy.toml") + " --out " + bad.string()) == 2);
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("docs/singularity.md: map example, same files for 1 and 2 threads",
          "[singularity][apps]") {
  const auto a = fresh("map1"), b = fresh("map2");
  const std::string small = " --set 'singularity.map.points=[31,61]'";
  REQUIRE(run("singularity map " + scenario("semi_regular_yaw.toml") + small +
              " --threads 1 --out " + a.string()) == 0);
  REQUIRE(run("singularity map " + scenario("semi_regular_yaw.toml") + small +
              " --threads 2 --out " + b.string()) == 0);
  for (const char* f : {"map.csv", "locus.csv", "coordinate_locus.csv"})
    CHECK(slurp(a / f) == slurp(b / f));
  CHECK(fs::file_size(a / "map.png") > 1000);
  // yaw range [-2, 2] crosses -pi/2 and +pi/2: one locus cell per Z column each
  CHECK(load(a / "summary.json")["locus_cells"] == 2 * 30);
  // the kernel's JacobiSVD fallbacks are exactly the poses with condition > 1 /
  // fast_gram_ratio: here the rows at yaw = +-pi/2 (the Fichter singularity), 2 x 31 poses
  const auto c = fresh("map_ill");
  REQUIRE(run("singularity map " + scenario("semi_regular_yaw.toml") + small +
              " --set 'singularity.map.v_range=[-1.5707963267948966, 1.5707963267948966]'" +
              " --out " + c.string()) == 0);
  const auto rows = map_rows(c / "map.csv");
  const long poses = static_cast<long>(rows.size());
  long ill = 0;
  for (const auto& row : rows)  // u, v, det, sigma_min, condition, ...
    ill += std::stod(row.at(4)) > 1 / asmc::singularity::fast_gram_ratio;
  const auto kernel = load(c / "summary.json")["kernel"];
  CHECK(poses == 31 * 61);
  CHECK(ill == 2 * 31);
  CHECK(kernel["svd_fallbacks"] == ill);
  CHECK(kernel["qr_solves"].get<long>() <= poses / 100);
}

TEST_CASE("docs/singularity.md: map.csv numbers are the shortest text that reads back exactly",
          "[singularity][apps]") {
  const auto out = fresh("map_digits");
  REQUIRE(run("singularity map " + scenario("semi_regular_yaw.toml") +
              " --set 'singularity.map.points=[31,61]' --out " + out.string()) == 0);
  asmc::singularity::MapSpec spec;  // the grid of semi_regular_yaw.toml with those points
  spec.lower = {0.3, -2.0};
  spec.upper = {0.6, 2.0};
  spec.points = {31, 61};
  const auto rows = map_rows(out / "map.csv");
  long not_shortest = 0, off_grid = 0, fields = 0;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    for (std::size_t k = 0; k < rows[n].size(); ++k, ++fields) {
      const std::string& cell = rows[n][k];
      const double v = std::strtod(cell.c_str(), nullptr);
      char shortest[32];
      const auto r = std::to_chars(shortest, shortest + sizeof shortest, v);
      not_shortest += std::string(shortest, r.ptr) != cell;
      const int axis_index = static_cast<int>(k == 0 ? n % 31 : n / 31);
      if (k < 2)
        off_grid += v != asmc::singularity::map_coordinate(spec, static_cast<int>(k), axis_index);
    }
  }
  CHECK(rows.size() == 31 * 61);
  CHECK(fields == static_cast<long>(7 * rows.size()));
  CHECK(not_shortest == 0);  // %.17g would print 0.3 as 0.29999999999999999
  CHECK(off_grid == 0);      // u, v read back bit for bit
}

TEST_CASE("docs/singularity.md: certify examples and refused input", "[singularity][apps]") {
  const auto ok = fresh("cert_ok");
  CHECK(run("singularity certify " + scenario("telescope_xy.toml") + " --out " + ok.string()) == 0);
  CHECK(load(ok / "certify.json")["outcome"] == "certified");
  const auto bad = fresh("cert_bad");
  CHECK(run("singularity certify " + scenario("semi_regular_yaw.toml") + " --out " +
            bad.string()) == 1);
  CHECK(load(bad / "certify.json")["outcome"] == "singular");
  const auto typo = fresh("typo");
  CHECK(run("singularity map " + scenario("telescope_xy.toml") +
            " --set singularity.map.bogus=1 --out " + typo.string()) == 2);
  CHECK_FALSE(fs::exists(typo / "map.csv"));
  CHECK(run("singularity map " + scenario("telescope_xy.toml") +
            " --set singularity.map.axes=[\\\"X\\\",\\\"X\\\"] --out " + typo.string()) == 2);
  CHECK_FALSE(fs::exists(typo / "map.csv"));
}

TEST_CASE("docs/singularity.md: classify of six raw lines (Plücker or point + direction)",
          "[singularity][apps][hard]") {
  // six_lines.toml: the Plücker matrix is [I 0; P -I] (P a permutation), det = -1 by hand
  const auto six = fresh("classify_six_lines");
  REQUIRE(run("singularity classify " + scenario("six_lines.toml") + " --out " + six.string()) ==
          0);
  const auto j = load(six / "classify.json");
  CHECK(j["mode"] == "lines");
  CHECK(j["rank"] == 6);
  CHECK(j["kind"] == "regular");
  CHECK(j["det"].get<double>() == Approx(-1.0).epsilon(1e-14));
  // the same lines as Plücker rows [p, q], in a scenario of their own
  const auto dir = fresh("classify_six_plucker_files");
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& rows) {
    std::ofstream(dir / name) << "[singularity.classify]\nlines = [" << rows << "]\n";
    return (dir / name).string();
  };
  const std::string rows =
      "[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,1,0,-1,0,0],[0,0,1,0,-1,0],[1,0,0,0,0,-1]";
  const auto pl = fresh("classify_six_plucker");
  REQUIRE(run("singularity classify " + write("plucker.toml", rows) + " --out " + pl.string()) ==
          0);
  CHECK(load(pl / "classify.json")["det"].get<double>() == Approx(-1.0).epsilon(1e-14));
  // both keys, or a row that is not a line (p.q = 1): exit 2, nothing written
  const auto bad = fresh("classify_lines_bad");
  CHECK(run("singularity classify " + scenario("six_lines.toml") +
            " --set singularity.classify.lines=[" + rows + "] --out " + bad.string()) == 2);
  CHECK(run("singularity classify " +
            write("not_a_line.toml", rows.substr(0, rows.rfind("[")) + "[1,0,0,1,0,0]") +
            " --out " + bad.string()) == 2);
  // six lines through (1, 2, 3): moments c x p, rank 3 (a bundle)
  const std::string bundle =
      "singularity.classify.point_direction=[[1,2,3,1,0,0],[1,2,3,0,1,0],[1,2,3,0,0,1],"
      "[1,2,3,1,1,0],[1,2,3,0,1,1],[1,2,3,1,0,1]]";
  const auto b = fresh("classify_bundle");
  REQUIRE(run("singularity classify " + scenario("six_lines.toml") + " --set " + bundle +
              " --out " + b.string()) == 0);
  const auto jb = load(b / "classify.json");
  CHECK(jb["rank"] == 3);
  CHECK(jb["kind"] == "singular");
  // five rows, and --pose with raw lines: exit 2, nothing written
  CHECK(run("singularity classify " + write("five.toml", rows.substr(0, rows.rfind(",["))) +
            " --out " + bad.string()) == 2);
  CHECK(run("singularity classify " + scenario("six_lines.toml") + " --pose 0,0,0,0,0,0 --out " +
            bad.string()) == 2);
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("docs/singularity.md: --pose classifies a scenario holding exact_pose numerically",
          "[singularity][apps][hard]") {
  // linear_complex_5a.toml's exact pose is position (0, 0, 1), yaw 90 degrees: the numeric
  // mode at the same pose finds the same rank-5 mechanism singularity
  const auto num = fresh("classify_exact_scenario_numeric");
  REQUIRE(run("singularity classify " + scenario("linear_complex_5a.toml") +
              " --pose 0,0,1,0,0,1.5707963267948966 --out " + num.string()) == 0);
  const auto j = load(num / "classify.json");
  CHECK(j.find("mode") == j.end());  // the numeric answer
  CHECK(j["rank"] == 5);
  CHECK(j["kind"] == "mechanism");
}

TEST_CASE("docs/singularity.md: architecture-singular design: analysed, mesh says det = 0",
          "[singularity][apps][hard][mesh]") {
  // base joints on one line: singular at home, accepted by the analyser
  const auto c = fresh("classify_collinear");
  REQUIRE(run("singularity classify " + scenario("collinear_base.toml") + " --out " + c.string()) ==
          0);
  CHECK(load(c / "classify.json")["rank"].get<int>() <= 5);
  const auto m = fresh("mesh_collinear");
  REQUIRE(run("singularity mesh " + scenario("collinear_base.toml") + " --out " + m.string()) == 0);
  const auto s = load(m / "summary.json");
  CHECK(s["identically_singular"] == true);
  CHECK(s["triangles"] == 0);
  CHECK(s["max_relative_det"].get<double>() < 1e-10);
  // the 3-3 octahedral design at yaw 90 degrees: rank 5
  const auto o = fresh("classify_octahedral");
  REQUIRE(run("singularity classify " + scenario("octahedral_3_3.toml") + " --out " + o.string()) ==
          0);
  CHECK(load(o / "classify.json")["rank"] == 5);
}

TEST_CASE("docs/singularity.md: certify the issue-19 box (+-0.05 m, yaw +-0.3 rad)",
          "[singularity][apps][hard][certify]") {
  const auto out = fresh("cert_yaw_box");
  REQUIRE(run("singularity certify " + scenario("telescope_yaw_box.toml") + " --out " +
              out.string()) == 0);
  const auto j = load(out / "certify.json");
  CHECK(j["outcome"] == "certified");
  CHECK(j["certified_fraction"].get<double>() == Approx(1.0));
}
