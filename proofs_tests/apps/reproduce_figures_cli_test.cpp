// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc reproduce`'s verification paving and singularity map (docs/reproduce.md, "Singularity
// maps"): a manifest with one 2-D [[verification]] and one [[singularity_map]] puts both
// figures into report.md with their sentences, and the files are those `asmc verify` and
// `asmc singularity map` write for the same problems (same library code, no second path).
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;
using asmc_test::read_file;
using asmc_test::run_asmc;
using asmc_test::source;

namespace {
bool is_png(const fs::path& f) {
  return fs::exists(f) && fs::file_size(f) > 8 &&
         read_file(f).substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}
}  // namespace

TEST_CASE("asmc reproduce: the 2-D paving and the singularity map are in the report",
          "[apps][cli][reproduce]") {
  const auto dir = asmc_test::scratch_dir("reproduce-figures");
  const std::string gain = source("scenarios/verify/double_integrator_gain.toml").string();
  const std::string tilt = source("scenarios/singularity/telescope_zxz_tilt.toml").string();
  std::ofstream(dir / "m.toml") << "[[verification]]\nid = \"gain\"\ntext = \"t\"\nseed = \"s\"\n"
                                << "problem = \"" << gain << "\"\nexpect = \"refuted\"\n"
                                << "paving_caption = \"PAVING SENTENCE\"\n"
                                << "[[singularity_map]]\nid = \"tilt\"\nscenario = \"" << tilt
                                << "\"\ncaption = \"MAP SENTENCE\"\npoints = [31, 41]\n";
  const auto out = dir / "out";
  const auto r =
      run_asmc("reproduce --manifest " + (dir / "m.toml").string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string report = read_file(out / "report.md");
  CHECK(report.find("![gain paving](verify/gain/paving.png)") != std::string::npos);
  CHECK(report.find("PAVING SENTENCE") != std::string::npos);
  CHECK(report.find("![tilt](singularity/tilt/map.png)") != std::string::npos);
  CHECK(report.find("MAP SENTENCE") != std::string::npos);
  CHECK(is_png(out / "verify/gain/paving.png"));
  CHECK(is_png(out / "singularity/tilt/map.png"));
  // the z-x-z (phi2, phi3) slice at home crosses both loci: phi2 = 0 (det E = 0, the
  // orientation coordinates) and the mechanism locus near |phi3| = 0.5..1.6 rad
  const auto s = nlohmann::json::parse(read_file(out / "singularity/tilt/summary.json"));
  CHECK(s["locus_cells"].get<int>() > 0);
  CHECK(s["coordinate_locus_cells"].get<int>() > 0);

  // the same files as the commands write
  const auto verify_out = dir / "verify";
  const auto v = run_asmc("verify " + gain + " --out " + verify_out.string());
  INFO(v.output);
  CHECK(v.exit_code == 1);  // refuted
  CHECK(read_file(verify_out / "paving.dat") == read_file(out / "verify/gain/paving.dat"));
  const auto map_out = dir / "map";
  const auto m = run_asmc("singularity map " + tilt + " --out " + map_out.string() +
                          " --set 'singularity.map.points=[31, 41]'");
  INFO(m.output);
  REQUIRE(m.exit_code == 0);
  for (const char* f : {"map.csv", "locus.csv", "coordinate_locus.csv"})
    CHECK(read_file(map_out / f) == read_file(out / "singularity/tilt" / f));
}

TEST_CASE("asmc reproduce refuses a bad [[singularity_map]] naming the key",
          "[apps][cli][reproduce]") {
  const auto dir = asmc_test::scratch_dir("reproduce-bad-map");
  const std::string tilt = source("scenarios/singularity/telescope_zxz_tilt.toml").string();
  std::ofstream(dir / "m.toml") << "[[singularity_map]]\nid = \"tilt\"\nscenario = \"" << tilt
                                << "\"\ncaption = \"c\"\npoints = [1, 41]\n";
  const auto r = run_asmc("reproduce --manifest " + (dir / "m.toml").string() + " --out " +
                          (dir / "out").string());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("singularity_map[0].points") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("asmc reproduce: a zoom window needs t_max above t_min", "[apps][cli][reproduce]") {
  const auto dir = asmc_test::scratch_dir("reproduce-bad-zoom");
  const std::string smc = source("scenarios/chapter5/tss_5_1_1_smc.toml").string();
  std::ofstream(dir / "m.toml") << "[[study]]\nid = \"z\"\ntitle = \"t\"\n[[study.run]]\nname = "
                                << "\"smc\"\nscenario = \"" << smc << "\"\n[[study.figure]]\n"
                                << "file = \"z.png\"\nt_min = 1.5\n[[study.figure.panel]]\n"
                                << "series = [\"sigma1\"]\n";
  const auto r = run_asmc("reproduce --manifest " + (dir / "m.toml").string() + " --out " +
                          (dir / "out").string());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("study[0].figure[0].t_min") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}
