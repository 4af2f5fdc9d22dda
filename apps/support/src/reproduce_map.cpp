// SPDX-License-Identifier: GPL-3.0-or-later
// The singularity-map section of `asmc reproduce` (docs/reproduce.md, "Singularity maps").
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "asmc/app/reproduce_verify.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/singularity_map.hpp"

namespace fs = std::filesystem;

namespace asmc::app {
namespace {

SingularityMapSpec read_map_scenario(const TomlSection& entry, const fs::path& file, bool quick) {
  SingularityMapSpec s;
  s.id = entry.string("id");
  s.caption = entry.string("caption");
  const TomlDocument doc = TomlDocument::load(file);
  const TomlSection root = doc.root();
  const TomlSection plant = root.section("plant");
  plant.choice("type", {"hexapod"}, "hexapod");
  s.params = read_hexapod_parameters(plant);
  const TomlSection sing = root.section("singularity");
  const double length = sing.positive("length", s.params.geometry.characteristic_length());
  VecN<double> home = VecN<double>::Zero(6);
  home.head<3>() = s.params.geometry.home_position;
  s.map = read_map_spec(sing.section("map"), home, length);
  s.map.rank_tolerance = sing.positive("rank_tolerance", 1e-9);
  if (entry.has("points")) {
    const Eigen::VectorXd n = entry.vector("points", 2);
    if (!(n.minCoeff() >= 2 && n.maxCoeff() <= 2000) || n != n.array().floor().matrix())
      entry.fail("points", "two integers from 2 to 2000 expected");
    s.map.points = {static_cast<int>(n(0)), static_cast<int>(n(1))};
  }
  if (quick) s.map.points = {std::min(s.map.points[0], 101), std::min(s.map.points[1], 101)};
  singularity::validate_map(s.map, file.string() + ": singularity.map");
  return s;
}

}  // namespace

std::vector<SingularityMapSpec> parse_singularity_maps(const TomlSection& root,
                                                       const fs::path& base,
                                                       const std::vector<std::string>& only,
                                                       bool quick) {
  std::vector<SingularityMapSpec> out;
  if (!root.has("singularity_map")) return out;
  const bool wanted =
      only.empty() || std::find(only.begin(), only.end(), "singularity") != only.end();
  for (const auto& e : root.sections("singularity_map")) {
    const fs::path file = base / e.string("scenario");
    if (!fs::is_regular_file(file)) e.fail("scenario", "no such file " + file.string());
    SingularityMapSpec s = read_map_scenario(e, file, quick);
    if (wanted) out.push_back(std::move(s));
  }
  return out;
}

std::string run_singularity_maps(const std::vector<SingularityMapSpec>& specs, OutputDir& out) {
  if (specs.empty()) return "";
  std::ostringstream md;
  md << "\n## Singularity maps (`asmc singularity map`)\n\n"
     << "Each map computed by the singularity library (asmc::singularity::compute_map_rows, "
        "docs/singularity.md) over a 2-D slice of the pose space; data under "
        "`singularity/<id>/` (map.csv, map.npy, locus.csv, coordinate_locus.csv, "
        "summary.json).\n\n";
  for (const auto& s : specs) {
    const std::string prefix = "singularity/" + s.id + "/";
    const Hexapod h(s.params);
    const auto blocks = compute_map_blocks(h, s.map);
    const auto& names = hexapod_coordinates();
    const std::array<std::string, 2> axes{names[static_cast<std::size_t>(s.map.axes[0])],
                                          names[static_cast<std::size_t>(s.map.axes[1])]};
    const MapTables t = write_map_tables(
        out, s.map, axes, blocks, true,
        [&](const MapTables& tables) {
          draw_map_figure(out, prefix, s.params.orientation, s.map, tables);
        },
        prefix);
    nlohmann::json summary = {{"axes", axes},
                              {"points", {s.map.points[0], s.map.points[1]}},
                              {"sigma_min_range", {t.sigma_min_lo, t.sigma_min_hi}},
                              {"locus_cells", t.locus_cells},
                              {"coordinate_locus_cells", t.coordinate_cells}};
    std::ofstream(out.file(prefix + "summary.json")) << summary.dump(2) << "\n";
    std::ostringstream range;
    range << std::setprecision(3) << t.sigma_min_lo << " to " << t.sigma_min_hi;
    md << "![" << s.id << "](" << prefix << "map.png)\n\n*" << prefix << "map.png: " << axes[0]
       << "-" << axes[1] << " slice, " << s.map.points[0] << " x " << s.map.points[1]
       << " poses, sigma_min(W) from " << range.str() << ", " << t.locus_cells
       << " grid cells on the mechanism locus (det W = 0), " << t.coordinate_cells
       << " on the orientation-coordinate locus (det E = 0). " << s.caption << "*\n\n";
  }
  return md.str();
}

}  // namespace asmc::app
