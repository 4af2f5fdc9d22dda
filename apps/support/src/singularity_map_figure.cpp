// SPDX-License-Identifier: GPL-3.0-or-later
// The map's scenario table and its figure, shared by `asmc singularity map` and the
// reproduce report (docs/singularity.md, docs/reproduce.md).
#include <cmath>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/singularity_map.hpp"

namespace sg = asmc::singularity;

namespace asmc::app {

namespace {
int axis_index(const TomlSection& t, const std::string& name) {
  const auto& names = hexapod_coordinates();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  t.fail("axes", "unknown coordinate '" + name + "' (X, Y, Z, phi1, phi2, phi3)");
}
}  // namespace

sg::MapSpec read_map_spec(const TomlSection& m, const VecN<double>& home, double length) {
  sg::MapSpec spec;
  const auto axes = m.strings("axes");
  if (axes.size() != 2) m.fail("axes", "two coordinate names expected");
  spec.axes = {axis_index(m, axes[0]), axis_index(m, axes[1])};
  spec.pose = m.has("pose") ? VecN<double>(m.vector("pose", 6)) : home;
  const Eigen::VectorXd u = m.vector("u_range", 2), v = m.vector("v_range", 2);
  spec.lower = {u(0), v(0)};
  spec.upper = {u(1), v(1)};
  const Eigen::VectorXd n = m.vector("points", Eigen::VectorXd(Eigen::Vector2d(101, 101)));
  if (n.size() != 2 || n(0) != std::floor(n(0)) || n(1) != std::floor(n(1)))
    m.fail("points", "two integers expected");
  if (!(n.minCoeff() >= 2 && n.maxCoeff() <= 20000))  // before the cast to int
    m.fail("points", "2 to 20000 grid points per axis");
  spec.points = {static_cast<int>(n(0)), static_cast<int>(n(1))};
  spec.threads = worker_threads(checked_threads(m.integer("threads", 2), m.where("threads")));
  spec.length = length;
  return spec;
}

std::vector<nlohmann::json> compute_map_blocks(const Hexapod& h, const sg::MapSpec& spec) {
  std::vector<nlohmann::json> blocks(map_blocks(spec));
  for (std::size_t b = 0; b < blocks.size(); ++b) blocks[b] = map_block(h, spec.length, spec, b);
  return blocks;
}

void draw_map_figure(OutputDir& out, const std::string& prefix, HexapodOrientation orientation,
                     const sg::MapSpec& s, const MapTables& t) {
  const std::string un = hexapod_coordinates()[static_cast<std::size_t>(s.axes[0])],
                    vn = hexapod_coordinates()[static_cast<std::size_t>(s.axes[1])];
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,800 font 'Sans,11'\n"
     << "set output 'map.png'\nset termoption noenhanced\nset datafile separator ','\n"
     << "set key autotitle columnhead\n"
     << "set key outside bottom center horizontal\n"
     << "set xlabel '" << un << (s.axes[0] < 3 ? " [m]" : " [rad]") << "'\n"
     << "set ylabel '" << vn << (s.axes[1] < 3 ? " [m]" : " [rad]") << "'\n"
     << "set cblabel 'log10 sigma_min(W)  (W: unit-consistent line matrix, L = " << s.length
     << " m)'\n"
     << "set title 'Hexapod singularity map (" << to_string(orientation) << " coordinates)'\n"
     << "set palette rgbformulae 33,13,10\nset size ratio -1\nset size noratio\n"
     << "set xrange [" << s.lower[0] << ":" << s.upper[0] << "]\n"
     << "set yrange [" << s.lower[1] << ":" << s.upper[1] << "]\n"
     << "plot " << gnuplot_quoted(t.image.filename().string()) << " binary array=("
     << t.image_points[0] << "," << t.image_points[1] << ") format='%float' ";
  // a pixel pools image_stride grid points per axis: its centre is the middle of its block
  const double k = t.image_stride;
  const double du = (s.upper[0] - s.lower[0]) / (s.points[0] - 1),
               dv = (s.upper[1] - s.lower[1]) / (s.points[1] - 1);
  gp << "origin=(" << s.lower[0] + 0.5 * (k - 1) * du << "," << s.lower[1] + 0.5 * (k - 1) * dv
     << ") dx=" << k * du << " dy=" << k * dv;
  gp << " with image title 'log10 sigma_min'";
  if (t.locus_cells > 0)
    gp << ", 'locus.csv' using 1:2 with points pt 7 ps 0.5 lc rgb 'black' title 'mechanism "
          "singular (det W = 0)'";
  if (t.coordinate_cells > 0)
    gp << ", 'coordinate_locus.csv' using 1:2 with points pt 6 ps 0.5 lc rgb 'white' title "
          "'orientation coordinates singular (det E = 0)'";
  gp << "\n";
  out.file(prefix + "map.png");  // register the figure gnuplot writes into the staging folder
  run_gnuplot(gp.str(), out.staging() / prefix);
  std::filesystem::remove(t.image);
}

}  // namespace asmc::app
