// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc singularity map|classify|certify SCENARIO.toml ...` (docs/singularity.md).
// Thin: reads and validates the scenario, calls asmc::singularity, writes the outputs.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/progress.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/singularity_map.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/certify.hpp"
#include "asmc/singularity/grassmann.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc/singularity/locus_mesh.hpp"
#include "asmc/singularity/map.hpp"

namespace {

namespace sg = asmc::singularity;
using asmc::app::TomlSection;

const std::vector<std::string>& kCoordinates = asmc::app::hexapod_coordinates();

struct Job {
  asmc::HexapodParameters params;
  double length = 0;  // L used
  double rank_tolerance = 1e-9;
  double grassmann_tolerance = 1e-7;
  sg::MapSpec map;
  bool has_map = false;
  asmc::VecN<double> classify_pose;
  bool has_classify = false;
  std::vector<std::string> exact_pose;      // X, Y, Z, qw, qx, qy, qz as rationals (exact mode)
  std::vector<sg::Vec6<double>> raw_lines;  // classify.lines / classify.point_direction
  std::string raw_lines_where;
  sg::CertifySpec certify;
  bool has_certify = false;
  sg::MeshSpec mesh;
  bool has_mesh = false;
};

asmc::VecN<double> pose_of(const TomlSection& t, const std::string& key) {
  const Eigen::VectorXd v = t.vector(key, 6);
  return asmc::VecN<double>(v);
}

/// [plant] (type = "hexapod"; the keys of docs/scenarios.md) into parameters. The analyser
/// needs no regular home pose: allow_singular_home defaults to true here.
asmc::HexapodParameters read_hexapod(const TomlSection& t) {
  t.choice("type", {"hexapod"}, "hexapod");
  return asmc::app::read_hexapod_parameters(t, true);
}

/// Six raw lines of [singularity.classify]: `lines` (Plücker vectors [p, q], q the moment
/// about O, p.q = 0) or `point_direction` ([x, y, z, dx, dy, dz]: the line through the point
/// along the direction, Plücker [d, x cross d]).
std::vector<sg::Vec6<double>> read_raw_lines(const TomlSection& c, const std::string& key) {
  const Eigen::MatrixXd m = c.matrix(key, 6);
  if (m.rows() != 6 || !m.allFinite()) c.fail(key, "six rows of six finite numbers expected");
  std::vector<sg::Vec6<double>> lines;
  for (int i = 0; i < 6; ++i) {
    sg::Vec6<double> l = m.row(i).transpose();
    if (key == "point_direction")
      l = sg::plucker_through<double>(Eigen::Vector3d(m.row(i).head<3>()),
                                      Eigen::Vector3d(m.row(i).head<3>() + m.row(i).tail<3>()));
    const double p = l.head<3>().norm(), q = l.tail<3>().norm();
    const std::string row = "row " + std::to_string(i + 1) + ": ";
    if (!(p > 0)) c.fail(key, row + "the direction must not be zero");
    if (std::abs(sg::klein_form(l)) > 1e-9 * p * std::max(q, p))
      c.fail(key, row + "not a line (p.q != 0: the moment must be normal to the direction)");
    lines.push_back(l);
  }
  return lines;
}

/// Reads the whole [singularity] table (every subcommand validates every key).
Job read_job(const std::string& file, const std::vector<std::string>& overrides) {
  auto doc = asmc::app::TomlDocument::load(file, overrides);
  const TomlSection root = doc.root();
  Job j;
  const TomlSection s = root.section("singularity");
  const auto classify = s.optional_section("classify");
  const bool raw = classify && (classify->has("lines") || classify->has("point_direction"));
  // six raw lines need no hexapod: [plant] is optional then
  if (!raw || root.has("plant")) j.params = read_hexapod(root.section("plant"));
  j.length = s.positive(
      "length", raw && !root.has("plant") ? 1.0 : j.params.geometry.characteristic_length());
  j.rank_tolerance = s.positive("rank_tolerance", 1e-9);
  if (!(j.rank_tolerance < 1)) s.fail("rank_tolerance", "must lie in (0, 1)");
  j.grassmann_tolerance = s.positive("grassmann_tolerance", 1e-7);
  const asmc::VecN<double> home = [&] {
    asmc::VecN<double> q = asmc::VecN<double>::Zero(6);
    q.head<3>() = j.params.geometry.home_position;
    return q;
  }();
  if (auto m = s.optional_section("map")) {
    j.has_map = true;
    j.map = asmc::app::read_map_spec(*m, home, j.length);
    j.map.rank_tolerance = j.rank_tolerance;
  }
  if (auto c = classify) {
    j.has_classify = true;
    if (c->has("lines") && c->has("point_direction"))
      c->fail("point_direction", "give lines or point_direction, not both");
    for (const std::string key : {"lines", "point_direction"})
      if (c->has(key)) {
        j.raw_lines = read_raw_lines(*c, key);
        j.raw_lines_where = c->where(key);
      }
    j.classify_pose = c->has("pose") ? pose_of(*c, "pose") : home;
    if (c->has("exact_pose")) {
      j.exact_pose = c->strings("exact_pose");
      if (j.exact_pose.size() != 7)
        c->fail("exact_pose", "seven rationals X, Y, Z, qw, qx, qy, qz expected");
    }
  }
  if (auto c = s.optional_section("certify")) {
    j.has_certify = true;
    j.certify.lower = pose_of(*c, "lower");
    j.certify.upper = pose_of(*c, "upper");
    j.certify.max_boxes = c->positive_integer("max_boxes", j.certify.max_boxes);
    j.certify.min_width = c->positive("min_width", j.certify.min_width);
    j.certify.length = j.length;
  }
  if (auto m = s.optional_section("mesh")) {
    j.has_mesh = true;
    j.mesh.lower = m->vector("lower", 3);
    j.mesh.upper = m->vector("upper", 3);
    j.mesh.orientation = m->vector("orientation", Eigen::VectorXd(j.mesh.orientation));
    if (j.mesh.orientation.size() != 3) m->fail("orientation", "three angles expected");
    j.mesh.facet_size = m->positive("facet_size", j.mesh.facet_size);
    j.mesh.facet_distance = m->positive("facet_distance", j.mesh.facet_distance);
    j.mesh.error_bound = m->positive("error_bound", j.mesh.error_bound);
  }
  doc.finish();
  return j;
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v(k));
  return a;
}

nlohmann::json analysis_json(const Job& j, const sg::PoseAnalysis& a);

sg::AnalyserOptions analyser_options(const Job& j) {
  sg::AnalyserOptions o;
  o.length = j.length;
  o.rank_tolerance = j.rank_tolerance;
  return o;
}

/// The classify answer for one pose (also used in map and certify summaries).
nlohmann::json classify_json(const Job& j, const asmc::Hexapod& h, const asmc::VecN<double>& q) {
  const auto a = sg::analyse_pose(h, q, j.length, analyser_options(j));
  nlohmann::json r;
  r["pose"] = vec(q);
  r["orientation"] = asmc::to_string(j.params.orientation);
  r.update(analysis_json(j, a));
  r["rate_map_det"] = a.rate_map_det;
  r["kind"] = sg::singularity_kind(a);
  return r;
}

/// The classify answer for six raw lines (rows [n, m / L] of their unit-consistent matrix).
nlohmann::json classify_lines_json(const Job& j) {
  const sg::Mat6<double> W = sg::unit_consistent_lines(j.raw_lines, j.length);
  const auto a = sg::analyse_lines(W, j.length, analyser_options(j));
  nlohmann::json r;
  r["mode"] = "lines";
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& l : j.raw_lines) rows.push_back(vec(l));
  r["plucker"] = rows;
  r.update(analysis_json(j, a));
  r["kind"] = a.mechanism_singular ? "singular" : "regular";
  return r;
}

/// The fields shared by the pose and raw-line answers: det, singular values, rank, null
/// twist, Grassmann circuits ("legs": line numbers from 1).
nlohmann::json analysis_json(const Job& j, const sg::PoseAnalysis& a) {
  nlohmann::json r;
  r["length_m"] = a.length;
  r["det"] = a.det;
  r["det_raw"] = a.det_raw;
  r["singular_values"] = vec(a.singular_values);
  r["sigma_min"] = a.sigma_min;
  r["condition"] = std::isfinite(a.condition) ? nlohmann::json(a.condition) : nlohmann::json("inf");
  r["rank"] = a.rank;
  r["rank_tolerance"] = j.rank_tolerance;
  nlohmann::json tw;
  tw["w"] = vec(a.null_twist.w);
  tw["v_O"] = vec(a.null_twist.v);
  tw["translation"] = a.null_twist.translation;
  tw["axis_direction"] = vec(a.null_twist.direction);
  tw["axis_point"] = vec(a.null_twist.point);
  tw["pitch_m_per_rad"] =
      a.null_twist.translation ? nlohmann::json("inf") : nlohmann::json(a.null_twist.pitch);
  r["null_twist"] = tw;
  // Grassmann circuits of the legs, with a tolerance suited to near-singular poses
  std::vector<sg::Vec6<double>> lines;
  for (int i = 0; i < 6; ++i) lines.push_back(a.lines.row(i).transpose());
  const auto g = sg::classify_lines(lines, {1.0, j.grassmann_tolerance});
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : g.circuits) {
    nlohmann::json e;
    nlohmann::json legs = nlohmann::json::array();
    for (int i : c.lines) legs.push_back(i + 1);
    e["legs"] = legs;
    e["label"] = c.label;
    e["condition"] = c.condition;
    cs.push_back(e);
  }
  r["grassmann_rank"] = g.rank;
  r["grassmann_tolerance"] = j.grassmann_tolerance;
  r["circuits"] = cs;
  return r;
}

struct CommonOptions {
  std::string scenario, out;
  std::vector<std::string> overrides;
};

int run_map(const CommonOptions& o, int threads, bool resume) {
  Job j = read_job(o.scenario, o.overrides);
  const std::string where = o.scenario + ": singularity.map";
  if (!j.has_map) throw asmc::InputError(where, "missing table [singularity.map]");
  if (threads != 0) j.map.threads = asmc::app::worker_threads(threads);
  sg::validate_map(j.map, where);
  const asmc::Hexapod h(j.params);
  // the checkpoint belongs to the scenario text and its --set (not to --threads)
  std::string overrides;
  for (const auto& x : o.overrides) overrides += x + "\n";
  const std::string fp = asmc::app::fingerprint(
      {asmc::app::TomlDocument::load(o.scenario, o.overrides).text(), overrides});
  const std::size_t blocks = asmc::app::map_blocks(j.map);
  std::vector<nlohmann::json> results(blocks);
  if (resume) results = asmc::app::load_checkpoint(o.out, fp, blocks);
  const auto ranks = asmc::app::mpi_ranks();
  std::optional<asmc::app::OutputDir> staged;
  if (ranks.root()) staged.emplace(o.out);  // only rank 0 writes
  asmc::app::install_interrupt_handlers();
  bool complete = false;
  {
    asmc::app::Progress progress("asmc singularity map: blocks", blocks, ranks.root());
    complete = asmc::app::run_distributed(
        blocks, [&](std::size_t b) { return asmc::app::map_block(h, j.length, j.map, b); },
        j.map.threads, results, progress.callback());
  }
  if (!ranks.root()) return 0;  // rank 0 gathered the blocks and writes the outputs
  asmc::app::OutputDir& out = *staged;
  const std::string un = kCoordinates[static_cast<std::size_t>(j.map.axes[0])],
                    vn = kCoordinates[static_cast<std::size_t>(j.map.axes[1])];
  // the figure (gnuplot) is drawn while map.csv is being written
  const auto t = asmc::app::write_map_tables(
      out, j.map, {un, vn}, results, complete, [&](const asmc::app::MapTables& tables) {
        asmc::app::draw_map_figure(out, "", j.params.orientation, j.map, tables);
      });
  const double smin = t.sigma_min_lo, smax = t.sigma_min_hi;
  nlohmann::json summary;
  summary["command"] = "singularity map";
  summary["scenario"] = o.scenario;
  summary["axes"] = {un, vn};
  summary["points"] = {j.map.points[0], j.map.points[1]};
  summary["partial"] = !complete;
  summary["completed_rows"] = t.rows_done;
  summary["length_m"] = j.length;
  summary["sigma_min_range"] = {smin, smax};
  summary["locus_cells"] = complete ? nlohmann::json(t.locus_cells) : nlohmann::json();
  summary["coordinate_locus_cells"] =
      complete ? nlohmann::json(t.coordinate_cells) : nlohmann::json();
  summary["fixed_pose"] = vec(j.map.pose);
  summary["kernel"] = {{"qr_solves", t.qr_solves}, {"svd_fallbacks", t.svd_fallbacks}};
  std::ofstream(out.file("summary.json")) << summary.dump(2) << "\n";
  if (!complete) asmc::app::drop_map_npy_rows(results);  // the checkpoint keeps the CSV text
  const int rc = asmc::app::commit_resumable(out, complete, fp, results, "singularity map");
  std::cout << "asmc singularity map: " << t.rows_done * static_cast<std::size_t>(j.map.points[0])
            << " poses, " << t.locus_cells << " singular cells, sigma_min in [" << smin << ", "
            << smax << "], " << j.map.threads << " threads x " << ranks.size << " ranks -> "
            << o.out << "\n";
  return rc;
}

/// One exact null twist: rationals as text, and the doubles of the numeric mode's fields.
nlohmann::json exact_twist_json(const sg::ExactTwist& t) {
  nlohmann::json j;
  j["w"] = t.w;
  j["v_O"] = t.v;
  j["translation"] = t.translation;
  j["axis_point"] = t.point;
  j["pitch"] = t.pitch;
  j["axis_direction_double"] = vec(t.numeric.direction);
  j["axis_point_double"] = vec(t.numeric.point);
  j["pitch_m_per_rad"] = t.translation ? nlohmann::json("inf") : nlohmann::json(t.numeric.pitch);
  return j;
}

/// Exact mode: a rational position and a rational quaternion, decided by CGAL exact
/// predicates and exact rational elimination (grassmann_exact.hpp).
nlohmann::json classify_exact_json(const Job& j, const std::vector<std::string>& p,
                                   const std::string& where) {
  sg::RationalPose pose;
  pose.position = {p[0], p[1], p[2]};
  pose.quaternion = {p[3], p[4], p[5], p[6]};
  sg::ExactPoseResult e;
  try {
    e = sg::classify_pose_exact(j.params.geometry, pose);
  } catch (const asmc::InputError& err) {
    throw asmc::InputError(where, err.what());
  }
  nlohmann::json r;
  r["mode"] = "exact";
  r["position"] = {p[0], p[1], p[2]};
  r["quaternion"] = {p[3], p[4], p[5], p[6]};
  r["det_raw_sign"] = e.det_sign;
  r["kind"] = e.det_sign == 0 ? "mechanism" : "regular";
  r["rank"] = e.grassmann.rank;
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : e.grassmann.circuits) {
    nlohmann::json legs = nlohmann::json::array();
    for (int i : c.lines) legs.push_back(i + 1);
    cs.push_back({{"legs", legs}, {"label", c.label}, {"condition", c.condition}});
  }
  r["circuits"] = cs;
  r["null_space_dimension"] = e.null_twists.size();
  nlohmann::json ts = nlohmann::json::array();
  for (const auto& t : e.null_twists) ts.push_back(exact_twist_json(t));
  r["null_twists"] = ts;
  return r;
}

/// Comma-separated items of a command-line option.
std::vector<std::string> split_commas(const std::string& text) {
  std::stringstream ss(text);
  std::vector<std::string> v;
  for (std::string item; std::getline(ss, item, ',');) v.push_back(item);
  return v;
}

/// Prints the classification and, with --out, writes it as DIR/classify.json.
int report_classification(const CommonOptions& o, const nlohmann::json& r) {
  if (!o.out.empty()) {
    asmc::app::OutputDir out(o.out);
    std::ofstream(out.file("classify.json")) << r.dump(2) << "\n";
    out.commit();
  }
  std::cout << r.dump(2) << "\n";
  return 0;
}

int run_classify(const CommonOptions& o, const std::string& pose_text,
                 const std::string& exact_text) {
  Job j = read_job(o.scenario, o.overrides);
  if (!j.raw_lines.empty()) {
    if (!pose_text.empty() || !exact_text.empty())
      throw asmc::InputError(j.raw_lines_where, "six raw lines have no pose: drop --pose/--exact");
    return report_classification(o, classify_lines_json(j));
  }
  if (!pose_text.empty() && !exact_text.empty())
    throw asmc::InputError("--pose", "give --pose or --exact, not both");
  // --pose asks for the numeric mode even when the scenario holds classify.exact_pose
  if (!exact_text.empty() || (!j.exact_pose.empty() && pose_text.empty())) {
    const bool cli = !exact_text.empty();
    const auto p = cli ? split_commas(exact_text) : j.exact_pose;
    const std::string where =
        cli ? std::string("--exact") : o.scenario + ": singularity.classify.exact_pose";
    if (p.size() != 7) throw asmc::InputError(where, "seven rationals X,Y,Z,qw,qx,qy,qz expected");
    const auto r = classify_exact_json(j, p, where);
    return report_classification(o, r);
  }
  asmc::VecN<double> q = asmc::VecN<double>::Zero(6);
  if (j.has_classify)
    q = j.classify_pose;
  else
    q.head<3>() = j.params.geometry.home_position;
  if (!pose_text.empty()) {
    std::vector<double> v;
    for (const std::string& item : split_commas(pose_text)) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw asmc::InputError("--pose", "not a number: '" + item + "'");
      }
    }
    if (v.size() != 6 || !Eigen::Map<Eigen::VectorXd>(v.data(), 6).allFinite())
      throw asmc::InputError("--pose", "six finite numbers X,Y,Z,phi1,phi2,phi3 expected");
    q = Eigen::Map<Eigen::VectorXd>(v.data(), 6);
  }
  const asmc::Hexapod h(j.params);
  const auto r = classify_json(j, h, q);
  return report_classification(o, r);
}

int run_certify(const CommonOptions& o) {
  Job j = read_job(o.scenario, o.overrides);
  if (!j.has_certify)
    throw asmc::InputError(o.scenario + ": singularity.certify",
                           "missing table [singularity.certify]");
  const asmc::Hexapod h(j.params);
  asmc::app::OutputDir out(o.out);
  const auto r = sg::certify_box(h, j.length, j.certify, o.scenario + ": singularity.certify");
  nlohmann::json s;
  s["command"] = "singularity certify";
  s["scenario"] = o.scenario;
  s["outcome"] = r.outcome;
  s["lower"] = vec(j.certify.lower);
  s["upper"] = vec(j.certify.upper);
  s["certified_fraction"] = r.certified_fraction;
  s["undecided_fraction"] = r.undecided_fraction;
  s["boxes"] = r.boxes;
  s["certified_boxes"] = r.certified_boxes;
  s["length_m"] = r.length;
  s["orientation_coordinates_possibly_singular"] = r.coordinates_possibly_singular;
  if (r.singular_pose) {
    s["singular_pose"] = vec(*r.singular_pose);
    s["singular_det"] = r.singular_det;
    s["singular_pose_analysis"] = classify_json(j, h, *r.singular_pose);
  }
  std::ofstream(out.file("certify.json")) << s.dump(2) << "\n";
  out.commit();
  std::cout << "asmc singularity certify: " << r.outcome << " (certified fraction "
            << r.certified_fraction << ", undecided " << r.undecided_fraction << ", " << r.boxes
            << " boxes) -> " << o.out << "\n";
  return r.outcome == "certified" ? 0 : 1;
}

/// gnuplot data: one closed triangle per block.
void write_triangles(const sg::TriangleMesh& m, const std::filesystem::path& path) {
  std::ofstream f(path);
  for (const auto& t : m.triangles) {
    for (int k : {0, 1, 2, 0}) {
      const auto& v = m.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      f << asmc::shortest(v.x()) << " " << asmc::shortest(v.y()) << " " << asmc::shortest(v.z())
        << "\n";
    }
    f << "\n\n";
  }
}

std::string mesh_figure_script(const Job& j, const sg::TriangleMesh& m, bool identically_singular) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,800 font 'Sans,11'\nset output 'locus.png'\n"
     << "set termoption noenhanced\nset xlabel 'X [m]'\nset ylabel 'Y [m]'\nset zlabel 'Z [m]'\n"
     << "set title 'Mechanism singular locus det W = 0 at orientation (" << j.mesh.orientation(0)
     << ", " << j.mesh.orientation(1) << ", " << j.mesh.orientation(2) << ") rad, "
     << asmc::to_string(j.params.orientation) << "'\n"
     << "set xrange [" << j.mesh.lower.x() << ":" << j.mesh.upper.x() << "]\n"
     << "set yrange [" << j.mesh.lower.y() << ":" << j.mesh.upper.y() << "]\n"
     << "set zrange [" << j.mesh.lower.z() << ":" << j.mesh.upper.z() << "]\n"
     << "set view 60, 120\nset ticslevel 0\n"
     << "set pm3d depthorder lighting primary 0.5 specular 0.2\n";
  if (m.triangles.empty())
    gp << "set label 1 '"
       << (identically_singular ? "det W = 0 on the whole box: every pose is singular"
                                : "no singular pose in the box")
       << "' at graph 0.5, 0.5 center\n"
       << "splot 1/0 notitle\n";
  else
    gp << "splot 'locus_triangles.dat' using 1:2:3 with polygons fs solid 1.0 fc rgb "
          "'#5090d0' title '"
       << m.triangles.size() << " triangles (CGAL Mesh_3)'\n";
  return gp.str();
}

int run_mesh(const CommonOptions& o) {
  Job j = read_job(o.scenario, o.overrides);
  if (!j.has_mesh)
    throw asmc::InputError(o.scenario + ": singularity.mesh", "missing table [singularity.mesh]");
  const asmc::Hexapod h(j.params);
  const std::string where = o.scenario + ": singularity.mesh";
  asmc::app::OutputDir out(o.out);
  const auto m = sg::mesh_singular_locus(h, j.mesh, where);
  const sg::LocusCheck check = sg::check_singular_locus(h, j.mesh, m);
  const bool identically_singular = check.identically_singular;
  sg::write_off(m, out.file("locus.off"));
  write_triangles(m, out.file("locus_triangles.dat"));
  out.file("locus.png");
  asmc::app::run_gnuplot(mesh_figure_script(j, m, identically_singular), out.staging());
  nlohmann::json summary;
  summary["command"] = "singularity mesh";
  summary["scenario"] = o.scenario;
  summary["lower"] = vec(j.mesh.lower);
  summary["upper"] = vec(j.mesh.upper);
  summary["orientation"] = vec(j.mesh.orientation);
  summary["orientation_coordinates"] = asmc::to_string(j.params.orientation);
  summary["vertices"] = m.vertices.size();
  summary["triangles"] = m.triangles.size();
  summary["area_m2"] = m.area();
  summary["identically_singular"] = identically_singular;
  summary["max_relative_det"] = check.max_relative_det;
  summary["det_scale"] = check.det_scale;
  summary["max_abs_det_at_vertices"] = check.max_abs_det_at_vertices;
  summary["relative_residual"] = check.relative_residual;
  std::ofstream(out.file("summary.json")) << summary.dump(2) << "\n";
  out.commit();
  if (identically_singular)
    std::cout << "asmc singularity mesh: det W = 0 on the whole box (max |det W| / Hadamard "
                 "bound "
              << check.max_relative_det << " < " << sg::identically_singular_tolerance
              << "): every pose is singular, no locus surface -> " << o.out << "\n";
  else
    std::cout << "asmc singularity mesh: " << m.triangles.size() << " triangles, area " << m.area()
              << " m^2, max |det| at vertices / det scale = " << check.relative_residual << " -> "
              << o.out << "\n";
  return 0;
}

const bool registered = asmc::app::register_command(
    "singularity", "Hexapod singularity maps, classification and certificates",
    [](CLI::App& sub) -> asmc::app::Action {
      sub.require_subcommand(1);
      auto o = std::make_shared<CommonOptions>();
      auto threads = std::make_shared<int>(0);
      auto resume = std::make_shared<bool>(false);
      auto pose = std::make_shared<std::string>();
      auto exact = std::make_shared<std::string>();
      auto common = [o](CLI::App* c, bool out_required) {
        c->add_option("scenario", o->scenario, "Scenario file (TOML)")->required();
        auto* out = c->add_option("--out", o->out, "Output directory");
        if (out_required) out->required();
        c->add_option("--set", o->overrides, "Override a scenario key: key=value (repeatable)");
      };
      auto* map = sub.add_subcommand("map", "Singularity map of a 2-D pose slice (CSV + PNG)");
      common(map, true);
      map->add_option("--threads", *threads,
                      "Worker threads, -1 all cores (overrides singularity.map.threads)")
          ->check(asmc::app::threads_rule());
      map->add_flag("--resume", *resume, "Continue an interrupted map from DIR/checkpoint.json");
      auto* classify = sub.add_subcommand(
          "classify", "Rank, Grassmann variety and null twist of one pose (JSON)");
      common(classify, false);
      classify->add_option("--pose", *pose,
                           "X,Y,Z,phi1,phi2,phi3 (overrides singularity.classify.pose)");
      classify->add_option("--exact", *exact,
                           "Exact mode: X,Y,Z,qw,qx,qy,qz as rationals (3/2, 0.125; quaternion "
                           "of any length), decided by CGAL exact predicates");
      auto* certify =
          sub.add_subcommand("certify", "Prove a pose box free of mechanism singularities");
      common(certify, true);
      auto* mesh = sub.add_subcommand(
          "mesh", "CGAL surface mesh of the singular locus at constant orientation (OFF + PNG)");
      common(mesh, true);
      return [o, threads, resume, pose, exact, map, classify, certify, mesh]() -> int {
        if (map->parsed()) return run_map(*o, *threads, *resume);
        if (classify->parsed()) return run_classify(*o, *pose, *exact);
        if (certify->parsed()) return run_certify(*o);
        if (mesh->parsed()) return run_mesh(*o);
        throw asmc::InputError("singularity", "expected map, classify, certify or mesh");
      };
    });

}  // namespace
