// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...` as a library (asmc/app/verify.hpp):
// interval branch and bound of one property (lyapunov/): sliding existence (2.4)-(2.6),
// Lyapunov decrease (2.5), reaching-time bound (2.5), the adaptive law's condition of
// section 2.3.2, or a user's formulas. Writes report.json, for 2-D problems paving.png, and
// for a refuted SMC problem replay.toml (the counterexample as an `asmc simulate` scenario).
// Every key and output: docs/verification.md.
#include "asmc/app/verify.hpp"
#include "asmc/common/shortest.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/controller_factory.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/progress.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/lyapunov/bnb_state_json.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/problems.hpp"
#include "asmc/lyapunov/verification.hpp"
#include "asmc/model/hexapod.hpp"

namespace asmc::app {
namespace {

namespace ly = asmc::lyapunov;
using asmc::Interval;
using asmc::IntervalVector;
using json = nlohmann::json;

using Options = VerifyOptions;

// A number or a [lo, hi] pair.
Interval range(const TomlSection& s, const std::string& key) {
  Eigen::VectorXd v;
  try {
    return Interval(s.number(key));
  } catch (const asmc::InputError&) {
    v = s.vector(key, 2);
  }
  if (!(v(0) <= v(1))) s.fail(key, "range [lo, hi] needs lo <= hi");
  return Interval(v(0), v(1));
}
IntervalVector rows(const TomlSection& s, const std::string& key, int n) {
  const Eigen::MatrixXd m = s.matrix(key, 2);
  if (m.rows() != n) s.fail(key, "needs " + std::to_string(n) + " rows [lo, hi]");
  IntervalVector b(n);
  for (int i = 0; i < n; ++i) {
    if (!(m(i, 0) <= m(i, 1))) s.fail(key, "row " + std::to_string(i) + ": lo > hi");
    b(i) = Interval(m(i, 0), m(i, 1));
  }
  return b;
}

/// A TOML number that reads back as a float (TOML integers and floats are different types).
std::string toml_number(double v) {
  return toml_float_text(v);
}
std::string toml_vector(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_number(v(i));
  return s + "]";
}
std::string toml_matrix(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    s += (i ? ", " : "") + toml_vector(Eigen::VectorXd(m.row(i).transpose()));
  return s + "]";
}

/// What a refuted problem needs to become an `asmc simulate` scenario: the [plant] table,
/// and the [initial], [disturbance] and [controller] tables written from the counterexample
/// point (docs/verification.md, "Replay").
struct ReplaySpec {
  std::string plant_toml;
  std::function<std::string(const Eigen::VectorXd&)> tables;
  std::string what;  // one line for report.json
  /// Hexapod problems: the [plant] table with a given mass and inertia.
  std::function<std::string(double, const Eigen::Vector3d&)> hexapod_plant;
  /// The [plant] table at the point when the point holds the plant's true parameters (a
  /// mass/inertia mismatch); empty: plant_toml.
  std::function<std::string(const Eigen::VectorXd&)> plant_at;
};

std::string initial_tables(const Eigen::VectorXd& x1, const Eigen::VectorXd& x2,
                           const Eigen::VectorXd& xi) {
  return "[initial]\nx1 = " + toml_vector(x1) + "\nx2 = " + toml_vector(x2) +
         "\n\n[disturbance]\ntype = \"constant\"\nvalue = " + toml_vector(xi) + "\n\n";
}

/// Replay of an SMC counterexample (lyapunov::SmcPoint): the state as the initial
/// condition, xi held constant, the law's controller table from `controller(point)`.
ReplaySpec smc_replay(const ly::SmcLayout& layout,
                      std::function<std::string(const ly::SmcPoint&)> controller) {
  ReplaySpec r;
  r.tables = [layout, controller](const Eigen::VectorXd& x) {
    const ly::SmcPoint p = layout.point(x);
    return initial_tables(p.x1, p.x2, p.xi) + controller(p);
  };
  r.what =
      "the counterexample's state as the initial condition, its disturbance held constant, the "
      "law with its gains; sampled at 1e-4 s for 0.01 s";
  return r;
}

/// [controller] of the conventional SMC with the counterexample's gains.
std::string smc_controller(const ly::SmcLawData& law, const ly::SmcPoint& p) {
  std::ostringstream t;
  t << "[controller]\ntype = \"smc\"\nc = " << toml_vector(law.c)
    << "\nx1_target = " << toml_vector(law.x1_target) << "\n";
  if (law.gain_from_bound)
    t << "gain = \"bound\"\nrho = " << toml_number(p.rho) << "\nL = " << toml_number(p.L) << "\n";
  else
    t << "gain = \"fixed\"\nk = " << toml_number(p.k) << "\n";
  t << "cancel_known = " << (law.cancel_known ? "true" : "false") << "\n";
  return t.str();
}

/// [controller] of the regularized SMC with a fixed gain k: the simulator's regularized_smc
/// takes k = min((m ||C x2 + f|| + xi_plus + rho) / (1 - sqrt(n) m), k_max) of (2.26); with
/// xi_plus = 0, rho = k and k_max = k that is exactly k (the first term is >= k).
std::string regularized_controller(const Eigen::VectorXd& c, const Eigen::VectorXd& x1_target,
                                   double k, double eps) {
  return "[controller]\ntype = \"regularized_smc\"\nc = " + toml_vector(c) +
         "\nx1_target = " + toml_vector(x1_target) + "\nxi_plus = 0.0\nrho = " + toml_number(k) +
         "\nk_max = " + toml_number(k) + "\neps = " + toml_number(eps) +
         "   # k_max = rho = k: the fixed gain of the verified law\n";
}

}  // namespace

struct VerifyProblem {
  Options options;
  std::string name, property;
  ly::VerificationProblem problem;
  // counterexample replay (SMC problems) or why there is none
  std::optional<ReplaySpec> replay;
  std::string no_replay;
  // a property's own report section (e.g. "adaptive_condition")
  std::string extra_key;
  std::function<json(const ly::BnbResult&)> extra;
  // a simulate scenario verified as it is: what was taken from it and what defaulted
  json source = nullptr;
};

namespace {

using Problem = VerifyProblem;

/// [plant] model: "linear", "tss", "hexapod" or "formula".
std::string plant_model(const TomlSection& root) {
  return root.section("plant").choice("model", {"linear", "tss", "hexapod", "formula"}, "linear");
}

/// The hexapod's [plant] table for a replay scenario (geometry written out as "custom").
std::string hexapod_plant_toml(const asmc::HexapodParameters& p) {
  std::ostringstream t;
  t << "type = \"hexapod\"\ngeometry = \"custom\"\nbase_joints = "
    << toml_matrix(p.geometry.base.transpose())
    << "\nplatform_joints = " << toml_matrix(p.geometry.platform.transpose())
    << "\nhome_position = " << toml_vector(p.geometry.home_position)
    << "\nmass = " << toml_number(p.mass) << "\ninertia = " << toml_vector(p.inertia)
    << "\ngravity = " << toml_vector(p.gravity) << "\norientation = \""
    << asmc::to_string(p.orientation) << "\"\n";
  if (p.leg_stroke)  // the replay keeps a stroke the problem set (docs/hexapod.md)
    t << "leg_length_min = " << toml_number(p.leg_stroke->min_length)
      << "\nleg_length_max = " << toml_number(p.leg_stroke->max_length) << "\n";
  return t.str();
}

Interval positive_range(const TomlSection& s, const std::string& key) {
  const Interval r = range(s, key);
  if (!(r.lower() > 0)) s.fail(key, "must be positive");
  return r;
}

Eigen::VectorXd positive_slopes(const TomlSection& law, int n) {
  const Eigen::VectorXd c = law.vector("c", n);
  for (int i = 0; i < n; ++i)
    if (!(c(i) > 0)) law.fail("c", "surface slopes must be positive (2.2)");
  return c;
}

/// Keeps the [plant] table the caller stored in P.replay and sets the rest from `r`.
void set_replay(Problem& P, ReplaySpec r) {
  if (P.replay) {
    r.plant_toml = P.replay->plant_toml;
    r.hexapod_plant = P.replay->hexapod_plant;
  }
  P.replay = std::move(r);
}

/// A mismatch counterexample replays with the point's mass and inertia in [plant] and the
/// law's nominal ones in [controller.model] (docs/scenarios.md).
void replay_mismatch(ReplaySpec& R, const asmc::Hexapod& nominal, const ly::SmcLayout& layout) {
  const double m0 = nominal.mass();
  const Eigen::Vector3d J0 = nominal.inertia();
  R.tables = [tables = R.tables, m0, J0](const Eigen::VectorXd& x) {
    return tables(x) + "\n[controller.model]\nmass = " + toml_number(m0) +
           "\ninertia = " + toml_vector(J0) + "\n";
  };
  R.plant_at = [plant = R.hexapod_plant, m0, J0, layout](const Eigen::VectorXd& x) {
    const ly::SmcPoint p = layout.point(x);
    return plant(p.mass.value_or(m0), p.inertia.value_or(J0));
  };
  R.what += "; the true mass and inertia in [plant], the law's in [controller.model]";
}

/// [controller] of the observer-controller (3.10)-(3.13) with the problem's law, the observer
/// started at (x1_hat0, x2_hat0).
std::string observer_controller(const asmc::SuperTwistingParams<double>& q,
                                const Eigen::VectorXd& x1_hat0, const Eigen::VectorXd& x2_hat0) {
  std::ostringstream t;
  t << "[controller]\ntype = \"adaptive_smc_observer\"\nc = " << toml_vector(q.c)
    << "\nx1_target = " << toml_vector(q.x1_target);
  const std::pair<const char*, double> keys[] = {
      {"p0", q.p0},       {"p1", q.p1},          {"p2", q.p2},   {"alpha", q.alpha},
      {"gamma", q.gamma}, {"rho", q.rho},        {"eps", q.eps}, {"e2_plus", q.e2_plus},
      {"L_f", q.L_f},     {"xi_plus", q.xi_plus}};
  for (const auto& [key, value] : keys) t << "\n" << key << " = " << toml_number(value);
  t << "\ngain_form = \"" << (q.seed_gain ? "seed" : "derived")
    << "\"\nx1_hat0 = " << toml_vector(x1_hat0) << "\nx2_hat0 = " << toml_vector(x2_hat0) << "\n";
  return t.str();
}

/// A formula plant's [plant] table for a replay scenario (the formulas as the user wrote them).
std::string formula_plant_toml(const expr::FormulaPlantSpec& spec) {
  std::ostringstream t;
  t << "type = \"formula\"\ndof = " << spec.dof << "\nparams = {";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    t << (i ? ", " : " ") << toml_quoted(spec.parameters[i].first) << " = "
      << toml_number(spec.parameters[i].second);
  t << (spec.parameters.empty() ? "}" : " }") << "\nf = [";
  for (std::size_t i = 0; i < spec.f.size(); ++i)
    t << (i ? ", " : "") << toml_quoted(spec.f[i].text);
  t << "]\ng = [";
  for (std::size_t i = 0; i < spec.g.size(); ++i) {
    t << (i ? ", [" : "[");
    for (std::size_t j = 0; j < spec.g[i].size(); ++j)
      t << (j ? ", " : "") << toml_quoted(spec.g[i][j].text);
    t << "]";
  }
  t << "]\n";
  return t.str();
}

/// The TSS's [plant] table for a replay scenario (simulate's keys).
std::string tss_plant_toml(const TomlSection& plant) {
  const asmc::TssParameters p = read_tss_parameters(plant);
  std::ostringstream t;
  t << "type = \"tss\"\nI_s = " << toml_number(p.inertia_s)
    << "\nI_y = " << toml_number(p.inertia_y) << "\nI_Pi = " << toml_number(p.inertia_pi)
    << "\nomega_z = " << toml_number(p.omega_z) << "\nmu = " << toml_number(p.mu)
    << "\nr = " << toml_number(p.orbit_radius) << "\nM = " << toml_number(p.mass)
    << "\nl = " << toml_number(p.tether_length) << "\n";
  return t.str();
}

/// The problem's plant and the [plant] table of its replay scenario.
struct PlantRead {
  ly::ProblemPlant plant;
  std::string toml;
};

/// A linear plant and its [plant] table (simulate's keys) for a replay scenario.
PlantRead linear_plant_read(const Eigen::MatrixXd& K, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& G) {
  std::ostringstream t;
  t << "type = \"linear\"\ndof = " << G.rows() << "\nstiffness = " << toml_matrix(K)
    << "\ndamping = " << toml_matrix(B) << "\ng = " << toml_matrix(G) << "\n";
  return {ly::LinearPlantConfig{K, B, G}, t.str()};
}

/// A formula plant ([plant] dof, params, f, g) and its replay table (the formulas as written).
PlantRead formula_plant_read(const TomlSection& plant) {
  const expr::FormulaPlantSpec spec = read_formula_plant_spec(plant);
  return {expr::FormulaPlant(expr::compile_formula_plant(spec)), formula_plant_toml(spec)};
}

/// [plant] of a linear, TSS or formula problem (`asmc simulate`'s [plant] keys for the TSS and
/// the formula plant).
PlantRead read_plant(const TomlSection& root) {
  const auto plant = root.section("plant");
  const std::string model = plant_model(root);
  if (model == "hexapod")
    plant.fail("model",
               "the hexapod is verified for property = \"sliding_existence\", "
               "\"lyapunov_decrease\" or \"reaching_time\" only");
  if (model == "formula") return formula_plant_read(plant);
  if (model == "tss") return {read_tss_parameters(plant), tss_plant_toml(plant)};
  const Eigen::MatrixXd G = plant.matrix("input");
  const int n = static_cast<int>(G.rows());
  if (n < 1 || n > 3 || G.cols() != n)
    plant.fail("input", "needs a square n x n matrix, 1 <= n <= 3");
  if (std::abs(G.determinant()) < 1e-12) plant.fail("input", "g must be invertible (2.4)");
  const Eigen::MatrixXd K =
      plant.has("stiffness") ? plant.matrix("stiffness", n) : Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd B =
      plant.has("damping") ? plant.matrix("damping", n) : Eigen::MatrixXd::Zero(n, n);
  if (K.rows() != n) plant.fail("stiffness", "needs n x n");
  if (B.rows() != n) plant.fail("damping", "needs n x n");
  return linear_plant_read(K, B, G);
}

/// [box] x1, x2 and the optional xi of an SMC problem.
void read_smc_box(const TomlSection& root, int n, ly::SmcProblemConfig& c) {
  const auto box = root.section("box");
  c.x1 = rows(box, "x1", n);
  c.x2 = rows(box, "x2", n);
  if (box.has("xi")) c.xi = rows(box, "xi", n);
}

/// The conventional law's gain keys: gain = "bound_plus_rho" (rho, L; k = L + rho) or
/// "fixed" (k); cancel_known.
void read_smc_gain(const TomlSection& law, int n, ly::SmcProblemConfig& c) {
  c.c = positive_slopes(law, n);
  c.gain_from_bound =
      law.choice("gain", {"bound_plus_rho", "fixed"}, "bound_plus_rho") == "bound_plus_rho";
  c.cancel_known = law.boolean("cancel_known", true);
  if (c.gain_from_bound) {
    c.rho = positive_range(law, "rho");
    c.L = range(law, "L");
    if (!(c.L.lower() >= 0)) law.fail("L", "disturbance bound must be >= 0");
  } else {
    c.k = positive_range(law, "k");
  }
}

/// The regularized law's k and eps.
void read_regularized_gain(const TomlSection& law, ly::SmcProblemConfig& c) {
  c.k = positive_range(law, "k");
  c.eps = range(law, "eps");
  if (!(c.eps.lower() >= 0)) law.fail("eps", "must be >= 0");
}

/// The claimed rate of (2.5) of a Lyapunov-decrease problem; `needed`: the message when it
/// is missing and the law has no bound to take it from (empty: optional).
void read_rate(const TomlSection& law, ly::SmcProblemConfig& c, const std::string& needed) {
  if (c.claim != ly::SmcClaim::LyapunovDecrease) return;
  if (law.has("rate"))
    c.rate = positive_range(law, "rate");
  else if (!needed.empty())
    law.fail("rate", needed);
}

/// [box] mass, inertia of a hexapod problem (the plant's true values; the law keeps [plant]'s).
void read_mismatch(const TomlSection& root, ly::SmcProblemConfig& c) {
  const auto box = root.section("box");
  const auto conventional_only = [&](const char* key) {
    if (c.regularized)
      box.fail(key, "a mass/inertia mismatch is verified for the conventional law");
  };
  if (box.has("mass")) {
    conventional_only("mass");
    c.mass = positive_range(box, "mass");
  }
  if (box.has("inertia")) {
    conventional_only("inertia");
    c.inertia = rows(box, "inertia", 3);
    for (int i = 0; i < 3; ++i)
      if (!((*c.inertia)(i).lower() > 0)) box.fail("inertia", "principal moments must be positive");
  }
}

/// [law] and [box] of an SMC problem: lyapunov/problems.hpp's SmcProblemConfig.
ly::SmcProblemConfig read_smc(const TomlSection& root, int n, ly::SmcClaim claim, bool hexapod) {
  const auto law = root.section("law");
  ly::SmcProblemConfig c;
  c.claim = claim;
  c.regularized =
      law.choice("type", {"conventional", "regularized"}, "conventional") == "regularized";
  c.sigma_min = hexapod ? law.choice("certificate", {"sigma_min"}, "sigma_min") == "sigma_min"
                        : law.choice("certificate", {"closed_loop", "sigma_min"}, "closed_loop") ==
                              "sigma_min";
  if (c.regularized && !c.sigma_min) {
    if (claim != ly::SmcClaim::SlidingExistence)
      law.fail("type", "the regularized SMC is verified for property = \"sliding_existence\"");
    c.c = positive_slopes(law, n);
    c.x1_target = law.vector("x1_target", n);
    read_regularized_gain(law, c);
    read_smc_box(root, n, c);
    return c;
  }
  c.x1_target = law.vector("x1_target", n);
  if (c.regularized) {
    c.c = positive_slopes(law, n);
    read_regularized_gain(law, c);
  } else {
    read_smc_gain(law, n, c);
  }
  const bool fixed = c.regularized || !c.gain_from_bound;
  read_rate(law, c,
            !fixed        ? ""
            : c.sigma_min ? "the claimed rho of (2.5) is needed with a fixed gain"
                          : "the claimed rho of (2.5) is needed with gain = \"fixed\"");
  if (hexapod) read_mismatch(root, c);
  read_smc_box(root, n, c);
  return c;
}

/// The replay of an SMC counterexample and the sigma_min report section.
void smc_report_parts(const ly::SmcProblemConfig& c, const ly::SmcProblem& built,
                      const std::optional<asmc::HexapodParameters>& hexapod, Problem& P) {
  const ly::SmcLayout layout = ly::smc_layout(built);
  const ly::SmcLawData law = built.law;
  if (c.regularized)
    set_replay(P, smc_replay(layout, [law](const ly::SmcPoint& p) {
                 return regularized_controller(law.c, law.x1_target, p.k, p.eps);
               }));
  else
    set_replay(P,
               smc_replay(layout, [law](const ly::SmcPoint& p) { return smc_controller(law, p); }));
  if (hexapod && (built.mass_param >= 0 || built.inertia_param >= 0))
    replay_mismatch(*P.replay, asmc::Hexapod(*hexapod), layout);
  if (!built.sigma_min) return;
  P.extra_key = "sigma_min";
  P.extra = [summary = built.sigma_min](const ly::BnbResult& r) {
    const ly::SigmaMinSummary s = summary(r);
    json j = {{"sigma_min_g_lower", s.sigma_min_g_lower},
              {"what",
               "a lower bound on the smallest singular value of g over the whole box "
               "(singularity/singular_value_bound.hpp), the least over the final boxes"}};
    if (s.m_eps_upper) j["m_eps_upper"] = *s.m_eps_upper;
    return j;
  };
}

/// A hexapod plant and the [plant] tables of its replays (a mass/inertia mismatch changes them).
PlantRead hexapod_plant_read(const asmc::HexapodParameters& hexapod, Problem& P) {
  P.replay->hexapod_plant = [p = hexapod](double mass, const Eigen::Vector3d& inertia) {
    asmc::HexapodParameters q = p;
    q.mass = mass;
    q.inertia = inertia;
    return hexapod_plant_toml(q);
  };
  return {hexapod, hexapod_plant_toml(hexapod)};
}

/// Builds an SMC problem from its config and plant (lyapunov/verification.hpp); sets the
/// replay and the report's sections.
void build_smc(ly::VerificationConfig config, const PlantRead& plant,
               const std::optional<asmc::HexapodParameters>& hexapod, Problem& P) {
  P.replay->plant_toml = plant.toml;
  auto& smc = std::get<ly::SmcProblemConfig>(config.problem);
  smc.name = P.name;
  config.plant = plant.plant;
  P.problem = ly::build_verification(config);
  smc_report_parts(smc, std::get<ly::SmcProblem>(P.problem.built), hexapod, P);
}

ly::SmcClaim smc_claim(const std::string& property) {
  return property == "sliding_existence" ? ly::SmcClaim::SlidingExistence
                                         : ly::SmcClaim::LyapunovDecrease;
}

void read_search_table(const TomlSection& parent, const std::string& key,
                       ly::BnbSettings& settings);

/// Fails on `key` unless every side of `inner` lies in `outer`'s.
void check_inside(const TomlSection& s, const std::string& key, const IntervalVector& inner,
                  const IntervalVector& outer, const std::string& message) {
  for (Eigen::Index i = 0; i < inner.size(); ++i)
    if (!boost::numeric::subset(inner(i), outer(i))) s.fail(key, message);
}

/// [reaching] of a reaching-time problem (2.5): the initial box inside the verified one.
ly::ReachingConfig read_reaching(const TomlSection& root, const ly::SmcProblemConfig& c) {
  const auto r = root.section("reaching");
  const int n = static_cast<int>(c.c.size());
  ly::ReachingConfig q;
  q.x1_0 = rows(r, "x1", n);
  q.x2_0 = rows(r, "x2", n);
  q.t_max = r.nonnegative("t_max", -1);
  const std::string inside = "the initial box must lie inside the verified box";
  check_inside(r, "x1", q.x1_0, c.x1, inside);
  check_inside(r, "x2", q.x2_0, c.x2, inside);
  return q;
}

/// sliding_existence, lyapunov_decrease, reaching_time: the SMC problems.
void load_smc(const TomlSection& root, Problem& P) {
  std::optional<asmc::HexapodParameters> hexapod;
  P.replay = ReplaySpec{};
  if (plant_model(root) == "hexapod") hexapod = read_hexapod_parameters(root.section("plant"));
  const PlantRead plant = hexapod ? hexapod_plant_read(*hexapod, P) : read_plant(root);
  const int n = ly::plant_dof(plant.plant);
  ly::VerificationConfig config;
  const ly::SmcProblemConfig c = read_smc(root, n, smc_claim(P.property), hexapod.has_value());
  if (P.property == "reaching_time") config.reaching = read_reaching(root, c);
  config.problem = c;
  read_search_table(root, "search", config.settings);
  build_smc(std::move(config), plant, hexapod, P);
}

/// The [plant] of a simulate scenario (type = tss, linear, formula or hexapod; simulate's keys).
PlantRead scenario_plant(const TomlSection& plant, const Scenario& sc, Problem& P) {
  if (sc.hexapod) return hexapod_plant_read(*sc.hexapod, P);
  if (sc.plant_type == "formula") return formula_plant_read(plant);
  if (sc.plant_type == "tss") return {read_tss_parameters(plant), tss_plant_toml(plant)};
  const LinearPlantMatrices m = read_linear_plant(plant);
  return linear_plant_read(m.stiffness, m.damping, m.input);
}

/// [verify.box] x1, x2, xi, or the default box: the initial state +- verify.radius and every
/// disturbance |xi_i| <= L, the scenario's bound (not the law's L: a law whose L is too small
/// must be refuted, not certified against its own assumption).
void scenario_box(const std::optional<TomlSection>& v, const Scenario& sc, int n,
                  ly::SmcProblemConfig& c, nlohmann::json& source) {
  const double radius = v ? v->positive("radius", 0.1) : 0.1;
  const auto around = [&](const Eigen::VectorXd& x) {
    IntervalVector b(n);
    for (int i = 0; i < n; ++i) b(i) = Interval(x(i) - radius, x(i) + radius);
    return b;
  };
  const auto box = v ? v->optional_section("box") : std::nullopt;
  c.x1 = box && box->has("x1") ? rows(*box, "x1", n) : around(sc.x0.head(n));
  c.x2 = box && box->has("x2") ? rows(*box, "x2", n) : around(sc.x0.tail(n));
  c.xi = box && box->has("xi") ? rows(*box, "xi", n)
                               : IntervalVector(IntervalVector::Constant(
                                     n, Interval(-sc.disturbance_bound, sc.disturbance_bound)));
  source["box"] = box ? "[verify.box], the initial state +- verify.radius where a key is missing"
                      : "the initial state +- verify.radius (default 0.1) in every coordinate";
  source["radius"] = radius;
  source["disturbance_bound"] = sc.disturbance_bound;
}
/// The scenario's controller (type "smc", simulate's keys and defaults) as the verified law.
ly::SmcProblemConfig scenario_law(const TomlSection& ctl, const std::optional<TomlSection>& v,
                                  const Scenario& sc, int n, ly::SmcClaim claim) {
  if (sc.controller_type != "smc")
    ctl.fail("type",
             "asmc verify proves the conventional SMC (2.4)-(2.6) of a simulate scenario (type "
             "\"smc\"); for \"" +
                 sc.controller_type + "\" write a verify problem (docs/verification.md)");
  if (ctl.has("model"))
    ctl.fail("model",
             "a model mismatch is verified by a verify problem's [box] mass and inertia "
             "(docs/verification.md)");
  const SmcConfig law = read_smc_law(ctl, n, sc.disturbance_bound);
  if (law.gain_mode == SmcGainMode::StateNorm)
    ctl.fail("gain", "asmc verify takes gain = \"bound\" or \"fixed\" (k = L + rho or k)");
  ly::SmcProblemConfig c = ly::smc_problem_config(law, claim);
  c.sigma_min = sc.hexapod.has_value();
  if (claim == ly::SmcClaim::LyapunovDecrease && v && v->has("rate"))
    c.rate = positive_range(*v, "rate");
  else if (claim == ly::SmcClaim::LyapunovDecrease && !c.gain_from_bound)
    ctl.fail("gain", "with gain = \"fixed\" the claimed rho of (2.5) is needed: verify.rate");
  return c;
}

/// A simulate scenario given to verify (docs/verification.md, "A simulate scenario"): the
/// scenario's plant and controller; property, box and search from its [verify] table.
void load_scenario_problem(const TomlSection& root, const Options& o, Problem& P) {
  const Scenario sc = load_scenario(o.problem, o.overrides);  // validates simulate's keys
  const auto v = root.optional_section("verify");
  P.name = sc.name;
  P.property =
      v ? v->choice("property", {"sliding_existence", "lyapunov_decrease", "reaching_time"},
                    "sliding_existence")
        : "sliding_existence";
  P.replay = ReplaySpec{};
  const PlantRead plant = scenario_plant(root.section("plant"), sc, P);
  const int n = ly::plant_dof(plant.plant);
  nlohmann::json source = {{"controller", sc.controller_type}, {"plant", sc.plant_type}};
  ly::SmcProblemConfig c =
      scenario_law(root.section("controller"), v, sc, n, smc_claim(P.property));
  scenario_box(v, sc, n, c, source);
  ly::VerificationConfig config;
  if (P.property == "reaching_time") {  // from the initial state, within the run's t_end
    ly::ReachingConfig& q = config.reaching.emplace();
    q.x1_0 = IntervalVector(sc.x0.head(n).cast<Interval>());
    q.x2_0 = IntervalVector(sc.x0.tail(n).cast<Interval>());
    q.t_max = v ? v->nonnegative("t_max", sc.settings.t_end) : sc.settings.t_end;
    source["t_max"] = q.t_max;
    if (v && v->has("box")) {  // the default box is around the initial state
      const std::string inside = "the initial state must lie inside the verified box (2.5)";
      check_inside(*v, "box", q.x1_0, c.x1, inside);
      check_inside(*v, "box", q.x2_0, c.x2, inside);
    }
  }
  config.problem = std::move(c);
  if (v) read_search_table(*v, "search", config.settings);
  build_smc(std::move(config), plant, sc.hexapod, P);
  P.source = source;
}

/// The adaptive law's condition (section 2.3.2, the (2.13)):
/// lyapunov/adaptive_condition.hpp.
ly::AdaptiveProblemConfig read_adaptive(const TomlSection& root, int n) {
  const auto law = root.section("law");
  ly::AdaptiveProblemConfig c;
  c.c = positive_slopes(law, n);
  c.cancel_known = law.boolean("cancel_known", true);
  c.per_component = law.boolean("per_component", true);
  const int gains = c.per_component ? n : 1;
  c.gamma0 = positive_range(law, "gamma0");
  c.k_min = positive_range(law, "k_min");
  c.varrho = positive_range(law, "varrho");
  if (!(c.varrho.upper() < 1)) law.fail("varrho", "must lie in (0, 1) (docs/errata/control.md, 5)");
  try {
    c.k_max = Eigen::VectorXd::Constant(gains, law.number("k_max"));
  } catch (const asmc::InputError&) {
    c.k_max = law.vector("k_max", gains);
  }
  for (int i = 0; i < gains; ++i)
    if (!(c.k_max(i) >= c.k_min.upper())) law.fail("k_max", "k_plus must be >= k_min (2.17)");
  const auto box = root.section("box");
  c.x1 = rows(box, "x1", n);
  c.x2 = rows(box, "x2", n);
  if (box.has("xi")) c.xi = rows(box, "xi", n);
  if (box.has("xi_rate")) c.xi_rate = rows(box, "xi_rate", n);
  return c;
}

/// The report section of the adaptive condition.
void adaptive_report_parts(const ly::AdaptiveProblemConfig& c, const ly::AdaptiveProblem& built,
                           Problem& P) {
  P.no_replay =
      "a condition on the adaptation parameters, not a trajectory: see "
      "adaptive_condition.required_gamma0";
  P.extra_key = "adaptive_condition";
  P.extra = [c, summary = built.summary](const ly::BnbResult& r) {
    const ly::AdaptiveSummary s = summary(r);
    return json{{"condition", "gamma0 > k_plus h_der_plus / (varrho mu^2)"},
                {"h", c.cancel_known ? "xi (known f and C x2 cancelled)" : "C x2 + f + xi"},
                {"per_component", c.per_component},
                {"k_plus", std::vector<double>(c.k_max.data(), c.k_max.data() + c.k_max.size())},
                {"gamma0", {c.gamma0.lower(), c.gamma0.upper()}},
                {"required_gamma0",
                 {{"upper", s.required_upper}, {"attained_lower", s.required_attained_lower}}},
                {"holds_for_all_gamma0_in_box", s.holds_for_all_gamma0}};
  };
}
/// [law] and [box] of property 5 (the observer-controller's storage function).
ly::ObserverProblemConfig read_observer(const TomlSection& root, int n) {
  const auto law = root.section("law");
  ly::ObserverProblemConfig c;
  c.law = read_observer_law(law, n, 10.0);
  c.rate = law.positive("rate", c.law.gamma);
  const auto box = root.section("box");
  c.x1_hat = rows(box, "x1_hat", n);
  c.x2_hat = rows(box, "x2_hat", n);
  c.e1 = rows(box, "e1", n);
  c.e2 = rows(box, "e2", n);
  if (box.has("xi")) c.xi = rows(box, "xi", n);
  if (ly::sup_norm(c.e2) > c.law.e2_plus)
    box.fail("e2", "the box must lie in ||e2|| <= e2+ (the premise (3.18) of the theorem)");
  if (c.xi && ly::sup_norm(*c.xi) > c.law.xi_plus)
    box.fail("xi", "the box must lie in ||xi|| <= xi+");
  return c;
}

/// Property 5's replay (the observer-controller from the counterexample) and report section.
void observer_report_parts(const ly::ObserverProblemConfig& c, const ly::ObserverProblem& built,
                           Problem& P) {
  ReplaySpec replay;
  replay.tables = [q = c.law](const Eigen::VectorXd& x) {
    const ly::ObserverPoint p = ly::observer_point(x);
    return initial_tables(p.x1, p.x2, p.xi) + observer_controller(q, p.x1_hat, p.x2_hat);
  };
  replay.what =
      "the true state x_hat + e as the initial condition, the observer started at x_hat "
      "(x1_hat0, x2_hat0), xi held constant, the observer-controller (3.11)-(3.13) with the "
      "problem's law; sampled at 1e-4 s for 0.01 s";
  set_replay(P, std::move(replay));
  P.extra_key = "observer_storage";
  P.extra = [rate = c.rate, summary = built.summary](const ly::BnbResult& r) {
    const ly::ObserverSummary s = summary(r);
    const bool vacuous = s.sqrt_V_upper <= s.mu;
    return json{{"claim", "V' <= -rate sqrt(V) where sqrt(V) > mu, ||e2|| <= e2+"},
                {"mu", s.mu},
                {"rate", rate},
                {"sqrt_V_upper", s.sqrt_V_upper},
                {"vacuous", vacuous},
                {"note", vacuous ? "the whole box lies inside the mu-zone: the claim "
                                   "applies nowhere on it"
                                 : "the claim applies on part of the box"}};
  };
}

/// adaptive_condition and observer_storage: a law's condition on a linear, TSS or formula plant.
void load_plant_problem(const TomlSection& root, Problem& P) {
  const PlantRead plant = read_plant(root);
  const int n = ly::plant_dof(plant.plant);
  ly::VerificationConfig config;
  config.plant = plant.plant;
  const bool adaptive = P.property == "adaptive_condition";
  if (adaptive)
    config.problem = read_adaptive(root, n);
  else
    config.problem = read_observer(root, n);
  std::visit([&](auto& c) { c.name = P.name; }, config.problem);
  read_search_table(root, "search", config.settings);
  P.problem = ly::build_verification(config);
  if (adaptive) {
    adaptive_report_parts(std::get<ly::AdaptiveProblemConfig>(config.problem),
                          std::get<ly::AdaptiveProblem>(P.problem.built), P);
    return;
  }
  P.replay = ReplaySpec{};
  P.replay->plant_toml = plant.toml;
  observer_report_parts(std::get<ly::ObserverProblemConfig>(config.problem),
                        std::get<ly::ObserverProblem>(P.problem.built), P);
}

/// property = "formula": the user's margins on a box (lyapunov/formula_property.hpp).
void load_formula(const TomlSection& root, Problem& P) {
  P.no_replay = "a formula problem has no plant to simulate";
  const auto fs = root.section("formula");
  ly::FormulaProblemConfig c;
  c.name = P.name;
  c.variables = fs.distinct_strings("variables");
  c.box = rows(fs, "box", static_cast<int>(c.variables.size()));
  for (const auto& claim : fs.sections("claim"))
    c.claims.push_back({claim.string("margin"), claim.string("where", "")});
  if (c.claims.empty()) fs.fail("claim", "at least one [[formula.claim]] is needed");
  c.strict = fs.boolean("strict", true);
  c.where = fs.where("claim");
  ly::VerificationConfig config;
  config.problem = std::move(c);
  read_search_table(root, "search", config.settings);
  P.problem = ly::build_verification(config);
}

/// [search]: the branch and bound's settings.
void read_search_table(const TomlSection& parent, const std::string& key,
                       ly::BnbSettings& settings) {
  const auto s = parent.optional_section(key);
  if (!s) return;
  settings.max_boxes = s->positive_integer("max_boxes", settings.max_boxes);
  settings.min_width = s->positive("min_width", settings.min_width);
  if (settings.min_width >= 1) s->fail("min_width", "must be < 1 (a fraction of the box)");
  settings.split = s->choice("split", {"smear", "largest"}, "smear") == "smear"
                       ? ly::SplitRule::Smear
                       : ly::SplitRule::LargestWidth;
  const std::string form = s->choice("form", {"best", "natural", "mean_value"}, "best");
  settings.form = form == "best" ? ly::EnclosureForm::Best
                                 : (form == "natural" ? ly::EnclosureForm::Natural
                                                      : ly::EnclosureForm::MeanValue);
  settings.threads = worker_threads(checked_threads(s->integer("threads", 2), s->where("threads")));
  settings.batch = static_cast<int>(s->integer_in("batch", 64, 1, 1000000));
  settings.use_hints = s->boolean("sign_splits", true);
  settings.stop_at_counterexample = s->boolean("stop_at_counterexample", false);
}

/// A simulate scenario has [controller]; a verify problem has [law] or [formula] instead.
bool is_simulate_scenario(const TomlSection& root) {
  return root.has("controller") && !root.has("law") && !root.has("formula");
}

}  // namespace

std::shared_ptr<VerifyProblem> load_verify_problem(const Options& o) {
  auto doc = TomlDocument::load(o.problem, o.overrides);
  const auto root = doc.root();
  auto P = std::make_shared<Problem>();
  P->options = o;
  if (is_simulate_scenario(root)) {
    load_scenario_problem(root, o, *P);
    doc.finish_only("verify");  // the rest is simulate's, checked by load_scenario
    return P;
  }
  P->name = root.string("name", std::filesystem::path(o.problem).stem().string());
  P->property = root.choice("property",
                            {"sliding_existence", "lyapunov_decrease", "reaching_time",
                             "adaptive_condition", "observer_storage", "formula"},
                            "sliding_existence");
  if (P->property == "formula")
    load_formula(root, *P);
  else if (P->property == "observer_storage" || P->property == "adaptive_condition")
    load_plant_problem(root, *P);
  else
    load_smc(root, *P);
  doc.finish();
  return P;
}

namespace {

json point_json(const std::vector<std::string>& names, const Eigen::VectorXd& x) {
  json j = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = x(static_cast<Eigen::Index>(i));
  return j;
}

/// The counterexample as an `asmc simulate` scenario: the plant, the law with the
/// counterexample's gains, its state as the initial condition, its disturbance value held
/// constant. A short sampled run: at t = 0 the recorded signals move as the verifier found.
std::string replay_scenario(const Problem& P, const ly::Counterexample& cx) {
  const ReplaySpec& R = *P.replay;
  std::ostringstream t;
  t << "# Written by asmc verify: the counterexample of " << toml_quoted(P.options.problem.string())
    << " (" << toml_quoted(P.problem.property().name())
    << ") as a simulation (docs/verification.md, \"Replay\").\n"
    << "name = " << toml_quoted(P.name + "-replay") << "\n"
    << "description = "
    << toml_quoted("counterexample of " + P.problem.equations + " " + P.property + ", margin " +
                   toml_number(cx.margin_double) + " at t = 0")
    << "\n\n[plant]\n"
    << (R.plant_at ? R.plant_at(cx.point) : R.plant_toml) << "\n"
    << R.tables(cx.point)
    << "\n[sim]\nmode = \"sampled\"\nstepper = \"rk4\"\nt_end = 0.01\nh = 1e-4\n";
  return t.str();
}

/// report.json's reaching_time section: the bound (2.5) from the initial box.
json reaching_json(const Problem& P, const ly::VerificationOutcome& d) {
  if (!d.reaching) return nullptr;
  const double t_max = P.problem.reaching->t_max;
  return {{"bound_upper", d.reaching->upper},
          {"bound_attained_lower", d.reaching->lower},
          {"cells", d.reaching->cells},
          {"t_max", t_max < 0 ? json(nullptr) : json(t_max)},
          {"within_t_max", d.within_t_max},
          {"premise",
           "V' <= -rho sqrt(2V) certified on the whole box and trajectories stay in it "
           "until sigma = 0"}};
}

json settings_json(const ly::BnbSettings& settings) {
  return {{"max_boxes", settings.max_boxes},
          {"min_width", settings.min_width},
          {"split", ly::to_string(settings.split)},
          {"form", ly::to_string(settings.form)},
          {"sign_splits", settings.use_hints},
          {"threads", settings.threads},
          {"batch", settings.batch},
          {"stop_at_counterexample", settings.stop_at_counterexample}};
}

/// report.json before the counterexample, the checkpoint and the property's own section.
json report_json(const Problem& P, const ly::VerificationOutcome& d) {
  const ly::Property& prop = P.problem.property();
  const ly::BnbResult& r = d.run.result;
  const auto names = prop.variables();
  const IntervalVector domain = prop.domain();
  json vars = json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    vars.push_back({{"name", names[i]}, {"lo", domain(i).lower()}, {"hi", domain(i).upper()}});
  return {{"problem", P.name},
          {"file", P.options.problem.string()},
          {"property", P.property},
          {"equations", P.problem.equations},
          {"claim", prop.name()},
          {"strict", prop.strict()},
          {"verdict", ly::to_string(d.verdict)},
          {"reason", d.reason.empty() ? json(nullptr) : json(d.reason)},
          {"fractions",
           {{"certified", r.certified_fraction},
            {"refuted", r.refuted_fraction},
            {"undecided", r.undecided_fraction}}},
          {"counterexample", nullptr},
          {"replay", nullptr},
          {"counters",
           {{"boxes", r.boxes},
            {"max_depth", r.max_depth},
            {"leaves", r.leaves.size()},
            {"mean_value_helped", r.mean_value_helped},
            {"budget_exhausted", r.budget_exhausted},
            {"seconds", r.seconds}}},
          {"settings", settings_json(d.settings)},
          {"variables", vars},
          {"reaching_time", reaching_json(P, d)}};
}

/// The counterexample's section and, for a plant problem, its replay scenario.
void write_counterexample(const Problem& P, const ly::Counterexample& cx, OutputDir& out,
                          const std::string& prefix, json& report) {
  const std::filesystem::path where = P.options.out / prefix;
  report["counterexample"] = {{"point", point_json(P.problem.property().variables(), cx.point)},
                              {"margin_double", cx.margin_double},
                              {"rechecked_in_double", cx.rechecked}};
  if (!P.replay) {
    report["replay"] = {{"unavailable", P.no_replay}};
    return;
  }
  std::ofstream f(out.file(prefix + "replay.toml"));
  f << replay_scenario(P, cx);
  const std::string scenario = (where / "replay.toml").string();
  report["replay"] = {{"scenario", scenario},
                      {"command", "asmc simulate " + shell_quoted(scenario) + " --out " +
                                      shell_quoted((where / "replay").string())},
                      {"what", P.replay->what}};
}

/// paving.dat and paving.png of a problem with two free variables.
void write_paving(const Problem& P, const ly::BnbResult& r, ly::Verdict verdict, OutputDir& out,
                  const std::string& prefix) {
  const auto names = P.problem.property().variables();
  const IntervalVector domain = P.problem.property().domain();

  std::vector<int> free;
  for (Eigen::Index i = 0; i < domain.size(); ++i)
    if (boost::numeric::width(domain(i)) > 0) free.push_back(static_cast<int>(i));
  if (free.size() != 2 || P.options.no_figure) return;
  const int a = free[0], b = free[1];
  {
    std::ofstream f(out.file(prefix + "paving.dat"));
    f << "# x y xlo xhi ylo yhi color(verdict)\n";
    for (const auto& l : r.leaves) {
      const char* color = l.verdict == ly::BoxVerdict::Certified
                              ? "0x2ca02c"
                              : (l.verdict == ly::BoxVerdict::Refuted ? "0xd62728" : "0xffbf00");
      for (const double v : {value_of(l.box(a)), value_of(l.box(b)), l.box(a).lower(),
                             l.box(a).upper(), l.box(b).lower(), l.box(b).upper()})
        f << shortest(v) << " ";
      f << color << "\n";
    }
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,800 font 'sans,11' noenhanced\nset output "
     << gnuplot_quoted(prefix + "paving.png") << "\n"
     << "set title "
     << gnuplot_quoted(P.name + ": " + ly::to_string(verdict) +
                       " (green certified, red refuted, amber undecided)")
     << "\nset xlabel " << gnuplot_quoted(names[a]) << "\nset ylabel " << gnuplot_quoted(names[b])
     << "\n"
     << "set xrange [" << domain(a).lower() << ":" << domain(a).upper() << "]\n"
     << "set yrange [" << domain(b).lower() << ":" << domain(b).upper() << "]\n"
     << "set style fill solid 0.7 border rgb '#404040'\nunset key\n";
  if (r.counterexample)
    gp << "set label 1 'counterexample' at " << r.counterexample->point(a) << ","
       << r.counterexample->point(b) << " point pt 7 ps 1.5 lc rgb 'black' offset 1,1 front\n";
  gp << "plot " << gnuplot_quoted(prefix + "paving.dat")
     << " using 1:2:3:4:5:6:7 with boxxyerror lc rgb variable\n";
  out.file(prefix + "paving.png");
  run_gnuplot(gp.str(), out.staging());
}

}  // namespace

nlohmann::json run_verify(const VerifyProblem& problem, OutputDir& out, const std::string& prefix) {
  const Problem& P = problem;
  const std::string fp =
      fingerprint({TomlDocument::load(P.options.problem, P.options.overrides).text(), P.property});
  ly::CertifyOptions options;
  options.threads = P.options.threads;
  options.mpi = !P.options.local;
  options.interruptible = P.options.interruptible;
  if (P.options.resume)
    options.resume = load_checkpoint_as<ly::BnbState>(P.options.out / prefix, fp);
  Progress progress("asmc verify: boxes", static_cast<std::size_t>(P.problem.settings.max_boxes),
                    P.options.local || mpi_ranks().root());
  if (progress.shown())
    options.progress = [&progress](long boxes, long) {
      progress.update(static_cast<std::size_t>(boxes));
    };
  const ly::VerificationOutcome d = ly::certify(P.problem, options);
  const ly::BnbRun& run = d.run;
  const ly::BnbResult& r = run.result;
  json report = report_json(P, d);
  if (!P.extra_key.empty()) report[P.extra_key] = P.extra(r);
  if (!P.source.is_null()) report["scenario"] = P.source;
  report["partial"] = run.interrupted;
  if (run.interrupted) {  // the finished part only; the checkpoint holds the rest
    report["verdict"] = "partial";
    write_checkpoint_as(out, fp, run.state, prefix);
  }
  if (r.counterexample) write_counterexample(P, *r.counterexample, out, prefix, report);
  {
    std::ofstream f(out.file(prefix + "report.json"));
    f << std::setprecision(17) << report.dump(2) << "\n";
  }
  write_paving(P, r, d.verdict, out, prefix);
  return report;
}

int verify_exit_code(const nlohmann::json& report) {
  return report.at("verdict").get<std::string>() == "certified" ? 0 : 1;
}

}  // namespace asmc::app
