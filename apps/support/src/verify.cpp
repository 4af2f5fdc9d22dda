// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...` as a library (asmc/app/verify.hpp):
// interval branch and bound of one property (lyapunov/): sliding existence (2.4)-(2.6),
// Lyapunov decrease (2.5), reaching-time bound (2.5), the adaptive law's condition of
// section 2.3.2, or a user's formulas. Writes report.json, for 2-D problems paving.png, and
// for a refuted SMC problem replay.toml (the counterexample as an `asmc simulate` scenario).
// Every key and output: docs/verification.md.
#include "asmc/app/verify.hpp"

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
#include <type_traits>

#include "asmc/app/command.hpp"
#include "asmc/app/controller_factory.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/app/verify_search.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/lyapunov/adaptive_condition.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/observer_storage.hpp"
#include "asmc/lyapunov/sigma_min_sliding.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: instantiates TssTpl for Interval and AutoDiff-over-Interval
#include "asmc/model/tss.hxx"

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

struct LinearFactory {
  asmc::MatN<double> K, B, G;
  template <class S>
  asmc::LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return asmc::LinearAffinePlantTpl<S>(K.cast<S>(), B.cast<S>(), G.cast<S>());
  }
};
struct TssFactory {
  asmc::TssParameters p;
  template <class S>
  asmc::TssTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return asmc::TssTpl<S>(p.template cast<S>());
  }
};

/// A TOML number that reads back as a float (TOML integers and floats are different types).
std::string toml_number(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  std::string s = os.str();
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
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

/// Replay of an SMC counterexample (x1, x2, xi, parameters...): the state as the initial
/// condition, xi held constant, the law's controller table from `controller(point)`.
ReplaySpec smc_replay(int n, std::function<std::string(const Eigen::VectorXd&)> controller) {
  ReplaySpec r;
  r.tables = [n, controller](const Eigen::VectorXd& x) {
    return initial_tables(x.segment(0, n), x.segment(n, n), x.segment(2 * n, n)) + controller(x);
  };
  r.what =
      "the counterexample's state as the initial condition, its disturbance held constant, the "
      "law with its gains; sampled at 1e-4 s for 0.01 s";
  return r;
}

/// [controller] of the conventional SMC with the counterexample's gains (parameters after
/// the 3n state and disturbance variables).
std::string smc_controller(int n, const ly::SmcLawData& law, const Eigen::VectorXd& x) {
  std::ostringstream t;
  t << "[controller]\ntype = \"smc\"\nc = " << toml_vector(law.c)
    << "\nx1_target = " << toml_vector(law.x1_target) << "\n";
  if (law.gain_from_bound)
    t << "gain = \"bound\"\nrho = " << toml_number(x(3 * n + law.gain_param))
      << "\nL = " << toml_number(x(3 * n + law.bound_param)) << "\n";
  else
    t << "gain = \"fixed\"\nk = " << toml_number(x(3 * n + law.gain_param)) << "\n";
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
  std::string name, property, equations;
  std::unique_ptr<ly::Property> prop;
  ly::BnbSettings settings;
  // reaching time
  bool reaching = false;
  IntervalVector x1_0, x2_0;
  Eigen::VectorXd c, x1_target;
  Interval rho;
  double t_max = -1;
  // counterexample replay (SMC problems) or why there is none
  std::optional<ReplaySpec> replay;
  std::string no_replay;
  // a property's own report section (e.g. "adaptive_condition")
  std::string extra_key;
  std::function<json(const ly::BnbResult&)> extra;
};

namespace {

/// The shortest text that reads back as v exactly (for messages).
std::string shortest_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

using Problem = VerifyProblem;

/// [plant] model: "linear", "tss" or "hexapod".
std::string plant_model(const TomlSection& root) {
  return root.section("plant").choice("model", {"linear", "tss", "hexapod"}, "linear");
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

/// Calls fn(factory, n, coordinate names, parameters) for the hexapod of section 4.2 (the
/// [plant] keys of `asmc simulate`'s hexapod, docs/hexapod.md).
template <class Fn>
void with_hexapod(const TomlSection& root, Fn&& fn) {
  const asmc::HexapodParameters p = read_hexapod_parameters(root.section("plant"));
  fn(ly::HexapodPlant{asmc::Hexapod(p)}, 6,
     std::vector<std::string>{"X", "Y", "Z", "phi1", "phi2", "phi3"}, p);
}

/// Calls fn(factory, n, coordinate names, [plant] table of a replay scenario).
template <class Fn>
void with_plant(const TomlSection& root, Fn&& fn) {
  const auto plant = root.section("plant");
  const std::string model = plant_model(root);
  if (model == "hexapod")
    plant.fail("model",
               "the hexapod is verified for property = \"sliding_existence\", "
               "\"lyapunov_decrease\" or \"reaching_time\" only");
  std::ostringstream t;
  if (model == "tss") {
    const asmc::TssParameters p = read_tss_parameters(plant);
    t << "type = \"tss\"\nI_s = " << toml_number(p.inertia_s)
      << "\nI_y = " << toml_number(p.inertia_y) << "\nI_Pi = " << toml_number(p.inertia_pi)
      << "\nomega_z = " << toml_number(p.omega_z) << "\nmu = " << toml_number(p.mu)
      << "\nr = " << toml_number(p.orbit_radius) << "\nM = " << toml_number(p.mass)
      << "\nl = " << toml_number(p.tether_length) << "\n";
    fn(TssFactory{p}, 2, std::vector<std::string>{"alpha", "beta"}, t.str());
    return;
  }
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
  t << "type = \"linear\"\ndof = " << n << "\nstiffness = " << toml_matrix(K)
    << "\ndamping = " << toml_matrix(B) << "\ng = " << toml_matrix(G) << "\n";
  fn(LinearFactory{K, B, G}, n, std::vector<std::string>{}, t.str());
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

/// A mismatch counterexample (x1, x2, xi, parameters...) replays with the point's mass and
/// inertia in [plant] and the law's nominal ones in [controller.model] (docs/scenarios.md).
void replay_mismatch(ReplaySpec& R, const asmc::Hexapod& nominal, int base, int mass_param,
                     int inertia_param) {
  const double m0 = nominal.mass();
  const Eigen::Vector3d J0 = nominal.inertia();
  R.tables = [tables = R.tables, m0, J0](const Eigen::VectorXd& x) {
    return tables(x) + "\n[controller.model]\nmass = " + toml_number(m0) +
           "\ninertia = " + toml_vector(J0) + "\n";
  };
  R.plant_at = [plant = R.hexapod_plant, m0, J0, base, mass_param,
                inertia_param](const Eigen::VectorXd& x) {
    const double m = mass_param >= 0 ? x(base + mass_param) : m0;
    const Eigen::Vector3d J =
        inertia_param >= 0 ? Eigen::Vector3d(x.segment<3>(base + inertia_param)) : J0;
    return plant(m, J);
  };
  R.what += "; the true mass and inertia in [plant], the law's in [controller.model]";
}

/// The regularized SMC (2.23)-(2.26): u = -g^T (g g^T + eps^2 I)^{-1} [k Sign(sigma) + C x2 + f].
template <class Factory>
std::unique_ptr<ly::Property> make_regularized(const TomlSection& root, const TomlSection& law,
                                               Factory factory, int n,
                                               const std::vector<std::string>& coords,
                                               ly::SmcClaim claim, Problem& P) {
  if (claim != ly::SmcClaim::SlidingExistence)
    law.fail("type", "the regularized SMC is verified for property = \"sliding_existence\"");
  P.equations = "(2.23)-(2.26)";
  ly::RegularizedSmcMargins<Factory> f;
  f.n = n;
  f.plant = std::move(factory);
  f.c = positive_slopes(law, n);
  f.x1_target = law.vector("x1_target", n);
  f.gain_param = 0;
  f.eps_param = 1;
  const Interval k = positive_range(law, "k"), eps = range(law, "eps");
  if (!(eps.lower() >= 0)) law.fail("eps", "must be >= 0");
  const auto box = root.section("box");
  const IntervalVector x1 = rows(box, "x1", n), x2 = rows(box, "x2", n);
  const IntervalVector xi =
      box.has("xi") ? rows(box, "xi", n) : IntervalVector::Constant(n, Interval(0.0));
  IntervalVector domain(3 * n + 2);
  domain << x1, x2, xi, k, eps;
  P.c = f.c;
  P.x1_target = f.x1_target;
  P.rho = k;
  set_replay(P, smc_replay(n, [c = f.c, t = f.x1_target, n](const Eigen::VectorXd& x) {
               return regularized_controller(c, t, x(3 * n), x(3 * n + 1));
             }));
  return std::make_unique<ly::MarginProperty<ly::RegularizedSmcMargins<Factory>>>(
      f, P.name, ly::smc_variable_names(n, {"k", "eps"}, coords), domain, true);
}

/// The conventional law's gain keys: gain = "bound_plus_rho" (rho, L; k = L + rho) or
/// "fixed" (k); cancel_known. Appends the parameter names and ranges.
void read_smc_gain(const TomlSection& law, ly::SmcLawData& d, std::vector<std::string>& params,
                   std::vector<Interval>& values) {
  d.c = positive_slopes(law, static_cast<int>(d.x1_target.size()));
  const std::string gain = law.choice("gain", {"bound_plus_rho", "fixed"}, "bound_plus_rho");
  d.gain_from_bound = gain == "bound_plus_rho";
  d.cancel_known = law.boolean("cancel_known", true);
  d.gain_param = static_cast<int>(params.size());
  if (d.gain_from_bound) {
    params.insert(params.end(), {"rho", "L"});
    values.push_back(positive_range(law, "rho"));
    values.push_back(range(law, "L"));
    if (!(values.back().lower() >= 0)) law.fail("L", "disturbance bound must be >= 0");
    d.bound_param = d.gain_param + 1;
  } else {
    params.push_back("k");
    values.push_back(positive_range(law, "k"));
  }
}

/// The [box] of an SMC problem: x1, x2 and xi (default [-L, L] with L the gain's bound, or 0).
IntervalVector smc_domain(const TomlSection& root, int n, const ly::SmcLawData& d,
                          const std::vector<Interval>& values) {
  const auto box = root.section("box");
  const IntervalVector x1 = rows(box, "x1", n), x2 = rows(box, "x2", n);
  IntervalVector xi(n);
  if (box.has("xi")) {
    xi = rows(box, "xi", n);
  } else {
    const double L = d.gain_from_bound && d.bound_param >= 0 ? values[d.bound_param].upper() : 0.0;
    for (int i = 0; i < n; ++i) xi(i) = Interval(-L, L);
  }
  IntervalVector domain(3 * n + static_cast<int>(values.size()));
  domain << x1, x2, xi, Eigen::Map<const IntervalVector>(values.data(), values.size());
  return domain;
}

/// Sliding existence certified with an interval lower bound on sigma_min(g) (plants with a
/// near-singular g, the hexapod): lyapunov/sigma_min_sliding.hpp. Reports the bound.
template <class Factory>
std::unique_ptr<ly::Property> make_sigma_min(const TomlSection& root, const TomlSection& law,
                                             Factory factory, int n,
                                             const std::vector<std::string>& coords,
                                             bool regularized, ly::SmcClaim claim, Problem& P) {
  ly::SigmaMinSlidingMargins<Factory> f(std::move(factory));
  f.n = n;
  f.claim = claim;
  f.smc.x1_target = law.vector("x1_target", n);
  std::vector<std::string> params;
  std::vector<Interval> values;
  if (regularized) {
    P.equations =
        claim == ly::SmcClaim::SlidingExistence ? "(2.23)-(2.26)" : "(2.3)-(2.5), (2.23)-(2.26)";
    f.law = ly::SmcLaw::Regularized;
    f.smc.c = positive_slopes(law, n);
    f.smc.gain_from_bound = false;
    params = {"k", "eps"};
    values = {positive_range(law, "k"), range(law, "eps")};
    if (!(values[1].lower() >= 0)) law.fail("eps", "must be >= 0");
    f.smc.gain_param = 0;
    f.eps_param = 1;
  } else {
    read_smc_gain(law, f.smc, params, values);
  }
  if (claim == ly::SmcClaim::LyapunovDecrease) {
    if (law.has("rate")) {
      params.push_back("rate");
      values.push_back(positive_range(law, "rate"));
      f.smc.rate_param = static_cast<int>(params.size()) - 1;
    } else if (regularized || !f.smc.gain_from_bound) {
      law.fail("rate", "the claimed rho of (2.5) is needed with a fixed gain");
    }
  }
  // [box] mass, inertia (hexapod): the plant's true values, the law keeps [plant]'s
  std::vector<int> mismatch_params;
  if constexpr (std::is_same_v<Factory, ly::HexapodPlant>) {
    const auto box = root.section("box");
    if (box.has("mass")) {
      if (regularized)
        box.fail("mass", "a mass/inertia mismatch is verified for the conventional law");
      f.plant.mass_param = static_cast<int>(params.size());
      mismatch_params.push_back(f.plant.mass_param);
      params.push_back("mass");
      values.push_back(positive_range(box, "mass"));
    }
    if (box.has("inertia")) {
      if (regularized)
        box.fail("inertia", "a mass/inertia mismatch is verified for the conventional law");
      const IntervalVector J = rows(box, "inertia", 3);
      for (int i = 0; i < 3; ++i)
        if (!(J(i).lower() > 0)) box.fail("inertia", "principal moments must be positive");
      f.plant.inertia_param = static_cast<int>(params.size());
      for (int i = 0; i < 3; ++i) {
        mismatch_params.push_back(f.plant.inertia_param + i);
        params.push_back(std::string("J") + "xyz"[i]);
        values.push_back(J(i));
      }
    }
  }
  const IntervalVector domain = smc_domain(root, n, f.smc, values);
  f.scale.resize(2 * n);
  for (int i = 0; i < 2 * n; ++i) f.scale(i) = boost::numeric::width(domain(i));
  f.param_scale = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(params.size()));
  for (const int j : mismatch_params) f.param_scale(j) = boost::numeric::width(domain(3 * n + j));
  P.c = f.smc.c;
  P.x1_target = f.smc.x1_target;
  P.rho = f.smc.rate_param >= 0 ? values[f.smc.rate_param] : values[0];
  if (regularized)
    set_replay(P, smc_replay(n, [c = f.smc.c, t = f.smc.x1_target, n](const Eigen::VectorXd& x) {
                 return regularized_controller(c, t, x(3 * n), x(3 * n + 1));
               }));
  else
    set_replay(P, smc_replay(n, [law = f.smc, n](const Eigen::VectorXd& x) {
                 return smc_controller(n, law, x);
               }));
  if constexpr (std::is_same_v<Factory, ly::HexapodPlant>)
    if (f.plant.has_mismatch())
      replay_mismatch(*P.replay, f.plant.nominal, 3 * n, f.plant.mass_param, f.plant.inertia_param);
  P.extra_key = "sigma_min";
  P.extra = [f, n, regularized](const ly::BnbResult& r) {
    // the certified lower bound on sigma_min(g) over the whole box: the least over the
    // final boxes (they cover the domain), and the largest m(eps) of (2.25) it allows
    double lower = std::numeric_limits<double>::infinity(), m_upper = 0;
    for (const auto& leaf : r.leaves) {
      const IntervalVector P = leaf.box.tail(leaf.box.size() - 3 * n);
      const Interval s = f.law_sigma_min(leaf.box);
      lower = std::min(lower, s.lower());
      if (regularized) {
        const Interval e = boost::numeric::square(P(1));
        m_upper = std::max(m_upper, (e / (boost::numeric::square(s) + e)).upper());
      }
    }
    json j = {{"sigma_min_g_lower", lower},
              {"what",
               "a lower bound on the smallest singular value of g over the whole box "
               "(singularity/singular_value_bound.hpp), the least over the final boxes"}};
    if (regularized) j["m_eps_upper"] = m_upper;
    return j;
  };
  return std::make_unique<ly::MarginProperty<ly::SigmaMinSlidingMargins<Factory>>>(
      f, P.name, ly::smc_variable_names(n, params, coords), domain,
      claim == ly::SmcClaim::SlidingExistence);
}

template <class Factory>
std::unique_ptr<ly::Property> make_smc(const TomlSection& root, Factory factory, int n,
                                       const std::vector<std::string>& coords, ly::SmcClaim claim,
                                       Problem& P) {
  const auto law = root.section("law");
  const bool regularized =
      law.choice("type", {"conventional", "regularized"}, "conventional") == "regularized";
  if (law.choice("certificate", {"closed_loop", "sigma_min"}, "closed_loop") == "sigma_min") {
    return make_sigma_min(root, law, std::move(factory), n, coords, regularized, claim, P);
  }
  if (regularized) return make_regularized(root, law, std::move(factory), n, coords, claim, P);
  ly::SmcMargins<Factory> f;
  f.n = n;
  f.claim = claim;
  f.plant = std::move(factory);
  f.law.x1_target = law.vector("x1_target", n);
  std::vector<std::string> params;
  std::vector<Interval> values;
  read_smc_gain(law, f.law, params, values);
  if (claim == ly::SmcClaim::LyapunovDecrease) {
    if (law.has("rate")) {
      params.push_back("rate");
      values.push_back(positive_range(law, "rate"));
      f.law.rate_param = static_cast<int>(params.size()) - 1;
    } else if (!f.law.gain_from_bound) {
      law.fail("rate", "the claimed rho of (2.5) is needed with gain = \"fixed\"");
    }
  }
  const IntervalVector domain = smc_domain(root, n, f.law, values);
  P.c = f.law.c;
  P.x1_target = f.law.x1_target;
  P.rho = f.law.rate_param >= 0 ? values[f.law.rate_param] : values[0];
  set_replay(P, smc_replay(n, [law = f.law, n](const Eigen::VectorXd& x) {
               return smc_controller(n, law, x);
             }));
  const bool strict = claim == ly::SmcClaim::SlidingExistence;
  return std::make_unique<ly::MarginProperty<ly::SmcMargins<Factory>>>(
      f, P.name, ly::smc_variable_names(n, params, coords), domain, strict);
}

/// The adaptive law's condition (section 2.3.2, the (2.13)):
/// lyapunov/adaptive_condition.hpp.
template <class Factory>
std::unique_ptr<ly::Property> make_adaptive(const TomlSection& root, Factory factory, int n,
                                            const std::vector<std::string>& coords, Problem& P) {
  const auto law = root.section("law");
  ly::AdaptiveConditionMargins<Factory> f;
  f.n = n;
  f.plant = std::move(factory);
  f.c = positive_slopes(law, n);
  f.cancel_known = law.boolean("cancel_known", true);
  f.per_component = law.boolean("per_component", true);
  const int gains = f.per_component ? n : 1;
  const Interval gamma0 = positive_range(law, "gamma0"), mu = positive_range(law, "k_min"),
                 varrho = positive_range(law, "varrho");
  if (!(varrho.upper() < 1)) law.fail("varrho", "must lie in (0, 1) (docs/errata/control.md, 5)");
  try {
    f.k_max = Eigen::VectorXd::Constant(gains, law.number("k_max"));
  } catch (const asmc::InputError&) {
    f.k_max = law.vector("k_max", gains);
  }
  for (int i = 0; i < gains; ++i)
    if (!(f.k_max(i) >= mu.upper())) law.fail("k_max", "k_plus must be >= k_min (2.17)");
  const auto box = root.section("box");
  const IntervalVector x1 = rows(box, "x1", n), x2 = rows(box, "x2", n);
  const IntervalVector zero = IntervalVector::Constant(n, Interval(0.0));
  const IntervalVector xi = box.has("xi") ? rows(box, "xi", n) : zero;
  const IntervalVector xi_rate = box.has("xi_rate") ? rows(box, "xi_rate", n) : zero;
  IntervalVector domain(4 * n + 3);
  domain << x1, x2, xi, xi_rate, gamma0, mu, varrho;
  P.no_replay =
      "a condition on the adaptation parameters, not a trajectory: see "
      "adaptive_condition.required_gamma0";
  P.extra_key = "adaptive_condition";
  P.extra = [f, gamma0](const ly::BnbResult& r) {
    // sup over the box of the gamma0 the condition asks for: an upper bound from the
    // interval enclosure on every final box (they cover the domain), a lower bound attained
    // at their midpoints (double).
    double upper = 0, lower = 0;
    for (const auto& leaf : r.leaves) {
      Tri exact = Tri::False;
      const auto enc = f.required(IntervalVector(leaf.box), &exact);
      const auto at = f.required(Eigen::VectorXd(ly::midpoint(leaf.box)), &exact);
      if (f.per_component) {
        for (std::size_t i = 0; i < enc.size(); ++i) {
          upper = std::max(upper, enc[i].upper());
          lower = std::max(lower, at[i]);
        }
      } else {
        upper = std::max(upper, enc[0].upper());
        if (certainly(exact)) lower = std::max(lower, at[1]);
      }
    }
    return json{{"condition", "gamma0 > k_plus h_der_plus / (varrho mu^2)"},
                {"h", f.cancel_known ? "xi (known f and C x2 cancelled)" : "C x2 + f + xi"},
                {"per_component", f.per_component},
                {"k_plus", std::vector<double>(f.k_max.data(), f.k_max.data() + f.k_max.size())},
                {"gamma0", {gamma0.lower(), gamma0.upper()}},
                {"required_gamma0", {{"upper", upper}, {"attained_lower", lower}}},
                {"holds_for_all_gamma0_in_box", lower < gamma0.lower() && upper < gamma0.lower()}};
  };
  return std::make_unique<ly::MarginProperty<ly::AdaptiveConditionMargins<Factory>>>(
      f, P.name, ly::adaptive_condition_variable_names(n, coords), domain, true);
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

/// sup of ||v|| over a box (its farthest corner).
double sup_norm(const IntervalVector& b) {
  double s = 0;
  for (Eigen::Index i = 0; i < b.size(); ++i)
    s += std::pow(std::max(std::abs(b(i).lower()), std::abs(b(i).upper())), 2);
  return std::sqrt(s);
}

/// Property 5: the storage function (3.14) outside the mu-zone, lyapunov/observer_storage.hpp.
template <class Factory>
std::unique_ptr<ly::Property> make_observer(const TomlSection& root, Factory factory, int n,
                                            const std::vector<std::string>& coords, Problem& P) {
  const auto law = root.section("law");
  ly::ObserverStorageMargins<Factory> f;
  f.n = n;
  f.plant = std::move(factory);
  f.law.params = read_observer_law(law, n, 10.0);
  const auto& q = f.law.params;
  f.mu = f.law.mu_zone();
  f.claim_gamma = law.positive("rate", q.gamma);
  const auto box = root.section("box");
  const IntervalVector x1h = rows(box, "x1_hat", n), x2h = rows(box, "x2_hat", n),
                       e1 = rows(box, "e1", n), e2 = rows(box, "e2", n);
  const IntervalVector xi =
      box.has("xi") ? rows(box, "xi", n) : IntervalVector::Constant(n, Interval(0.0));
  if (sup_norm(e2) > q.e2_plus)
    box.fail("e2", "the box must lie in ||e2|| <= e2+ (the premise (3.18) of the theorem)");
  if (sup_norm(xi) > q.xi_plus) box.fail("xi", "the box must lie in ||xi|| <= xi+");
  IntervalVector domain(5 * n);
  domain << x1h, x2h, e1, e2, xi;
  std::vector<std::string> names;
  for (const std::string part : {"x1_hat_", "x2_hat_", "e1_", "e2_", "xi_"})
    for (int i = 0; i < n; ++i)
      names.push_back(part + (coords.size() == static_cast<std::size_t>(n)
                                  ? coords[i]
                                  : std::to_string(i + 1)));
  ReplaySpec replay;
  replay.tables = [n, q](const Eigen::VectorXd& x) {
    const Eigen::VectorXd x1h = x.segment(0, n), x2h = x.segment(n, n);
    return initial_tables(x1h + x.segment(2 * n, n), x2h + x.segment(3 * n, n),
                          x.segment(4 * n, n)) +
           observer_controller(q, x1h, x2h);
  };
  replay.what =
      "the true state x_hat + e as the initial condition, the observer started at x_hat "
      "(x1_hat0, x2_hat0), xi held constant, the observer-controller (3.11)-(3.13) with the "
      "problem's law; sampled at 1e-4 s for 0.01 s";
  set_replay(P, std::move(replay));
  P.extra_key = "observer_storage";
  P.extra = [f](const ly::BnbResult& r) {
    double upper = 0;
    for (const auto& leaf : r.leaves)
      upper = std::max(upper, boost::numeric::sqrt(f.storage(IntervalVector(leaf.box))).upper());
    return json{{"claim", "V' <= -rate sqrt(V) where sqrt(V) > mu, ||e2|| <= e2+"},
                {"mu", f.mu},
                {"rate", f.claim_gamma},
                {"sqrt_V_upper", upper},
                {"vacuous", upper <= f.mu},
                {"note", upper <= f.mu ? "the whole box lies inside the mu-zone: the claim "
                                         "applies nowhere on it"
                                       : "the claim applies on part of the box"}};
  };
  return std::make_unique<ly::MarginProperty<ly::ObserverStorageMargins<Factory>>>(f, P.name, names,
                                                                                   domain, false);
}

}  // namespace

std::shared_ptr<VerifyProblem> load_verify_problem(const Options& o) {
  auto doc = TomlDocument::load(o.problem, o.overrides);
  const auto root = doc.root();
  auto PP = std::make_shared<Problem>();
  Problem& P = *PP;
  P.options = o;
  P.name = root.string("name", std::filesystem::path(o.problem).stem().string());
  P.property = root.choice("property",
                           {"sliding_existence", "lyapunov_decrease", "reaching_time",
                            "adaptive_condition", "observer_storage", "formula"},
                           "sliding_existence");
  if (P.property == "formula") {
    P.equations = "user formulas";
    P.no_replay = "a formula problem has no plant to simulate";
    const auto fs = root.section("formula");
    const auto vars = fs.distinct_strings("variables");
    const IntervalVector box = rows(fs, "box", static_cast<int>(vars.size()));
    std::vector<ly::FormulaClaim> claims;
    for (const auto& c : fs.sections("claim"))
      claims.push_back({c.string("margin"), c.string("where", "")});
    if (claims.empty()) fs.fail("claim", "at least one [[formula.claim]] is needed");
    const bool strict = fs.boolean("strict", true);
    P.prop = std::make_unique<ly::MarginProperty<ly::FormulaMargins>>(
        ly::make_formula_property(P.name, vars, box, claims, strict, fs.where("claim")));
  } else if (P.property == "observer_storage") {
    P.equations = "(3.11)-(3.14), (3.19)-(3.27)";
    with_plant(root, [&](auto factory, int n, const std::vector<std::string>& coords,
                         const std::string& plant_toml) {
      P.replay = ReplaySpec{};
      P.replay->plant_toml = plant_toml;
      P.prop = make_observer(root, std::move(factory), n, coords, P);
    });
  } else if (P.property == "adaptive_condition") {
    P.equations = "(2.17)-(2.20), section 2.3.2";
    with_plant(
        root, [&](auto factory, int n, const std::vector<std::string>& coords, const std::string&) {
          P.prop = make_adaptive(root, std::move(factory), n, coords, P);
        });
  } else {
    const auto claim = P.property == "sliding_existence" ? ly::SmcClaim::SlidingExistence
                                                         : ly::SmcClaim::LyapunovDecrease;
    P.equations = claim == ly::SmcClaim::SlidingExistence ? "(2.4)-(2.6)" : "(2.3)-(2.5)";
    if (plant_model(root) == "hexapod") {
      with_hexapod(root, [&](auto factory, int n, const std::vector<std::string>& coords,
                             const asmc::HexapodParameters& p) {
        P.replay = ReplaySpec{};
        P.replay->plant_toml = hexapod_plant_toml(p);
        P.replay->hexapod_plant = [p](double mass, const Eigen::Vector3d& inertia) {
          asmc::HexapodParameters q = p;
          q.mass = mass;
          q.inertia = inertia;
          return hexapod_plant_toml(q);
        };
        const auto law = root.section("law");
        const bool reg =
            law.choice("type", {"conventional", "regularized"}, "conventional") == "regularized";
        law.choice("certificate", {"sigma_min"}, "sigma_min");
        P.prop = make_sigma_min(root, law, std::move(factory), n, coords, reg, claim, P);
      });
    } else {
      with_plant(root, [&](auto factory, int n, const std::vector<std::string>& coords,
                           const std::string& plant_toml) {
        P.replay = ReplaySpec{};
        P.replay->plant_toml = plant_toml;
        P.prop = make_smc(root, std::move(factory), n, coords, claim, P);
      });
    }
    if (P.property == "reaching_time") {
      P.equations = "(2.5)";
      P.reaching = true;
      const auto r = root.section("reaching");
      const int n = static_cast<int>(P.c.size());
      P.x1_0 = rows(r, "x1", n);
      P.x2_0 = rows(r, "x2", n);
      P.t_max = r.nonnegative("t_max", -1);
      const IntervalVector d = P.prop->domain();
      for (int i = 0; i < n; ++i) {
        if (!boost::numeric::subset(P.x1_0(i), d(i)))
          r.fail("x1", "the initial box must lie inside the verified box");
        if (!boost::numeric::subset(P.x2_0(i), d(n + i)))
          r.fail("x2", "the initial box must lie inside the verified box");
      }
    }
  }
  const auto s = root.optional_section("search");
  if (s) {
    P.settings.max_boxes = s->positive_integer("max_boxes", P.settings.max_boxes);
    P.settings.min_width = s->positive("min_width", P.settings.min_width);
    if (P.settings.min_width >= 1) s->fail("min_width", "must be < 1 (a fraction of the box)");
    P.settings.split = s->choice("split", {"smear", "largest"}, "smear") == "smear"
                           ? ly::SplitRule::Smear
                           : ly::SplitRule::LargestWidth;
    const std::string form = s->choice("form", {"best", "natural", "mean_value"}, "best");
    P.settings.form = form == "best" ? ly::EnclosureForm::Best
                                     : (form == "natural" ? ly::EnclosureForm::Natural
                                                          : ly::EnclosureForm::MeanValue);
    P.settings.threads =
        worker_threads(checked_threads(s->integer("threads", 2), s->where("threads")));
    P.settings.batch = static_cast<int>(s->integer_in("batch", 64, 1, 1000000));
    P.settings.use_hints = s->boolean("sign_splits", true);
    P.settings.stop_at_counterexample = s->boolean("stop_at_counterexample", false);
  }
  doc.finish();
  return PP;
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
    << " (" << toml_quoted(P.prop->name())
    << ") as a simulation (docs/verification.md, \"Replay\").\n"
    << "name = " << toml_quoted(P.name + "-replay") << "\n"
    << "description = "
    << toml_quoted("counterexample of " + P.equations + " " + P.property + ", margin " +
                   toml_number(cx.margin_double) + " at t = 0")
    << "\n\n[plant]\n"
    << (R.plant_at ? R.plant_at(cx.point) : R.plant_toml) << "\n"
    << R.tables(cx.point)
    << "\n[sim]\nmode = \"sampled\"\nstepper = \"rk4\"\nt_end = 0.01\nh = 1e-4\n";
  return t.str();
}

}  // namespace

nlohmann::json run_verify(const VerifyProblem& problem, OutputDir& out, const std::string& prefix) {
  const Problem& P = problem;
  ly::BnbSettings settings = P.settings;
  if (P.options.threads != 0) settings.threads = worker_threads(P.options.threads);
  asmc::check_interval_rounding();
  settings.keep_leaves = true;
  const std::filesystem::path where = P.options.out / prefix;
  const std::string fp =
      fingerprint({TomlDocument::load(P.options.problem, P.options.overrides).text(), P.property});
  std::optional<json> resume;
  if (P.options.resume) resume = load_checkpoint(where, fp);
  const ly::BnbRun run =
      search(*P.prop, settings, P.options.interruptible, resume, P.options.local);
  const ly::BnbResult& r = run.result;
  const auto names = P.prop->variables();
  const IntervalVector domain = P.prop->domain();

  ly::Verdict verdict = r.verdict;
  std::string reason;  // why the verdict is undecided (empty otherwise)
  json reach = nullptr;
  if (P.reaching) {
    const auto b = ly::compute_reaching_time_bound(P.x1_0, P.x2_0, P.c, P.x1_target, P.rho);
    bool within = P.t_max < 0 || b.upper <= P.t_max;
    reach = {{"bound_upper", b.upper},
             {"bound_attained_lower", b.lower},
             {"cells", b.cells},
             {"t_max", P.t_max < 0 ? json(nullptr) : json(P.t_max)},
             {"within_t_max", within},
             {"premise",
              "V' <= -rho sqrt(2V) certified on the whole box and trajectories stay in it "
              "until sigma = 0"}};
    // (2.5) bounds the reaching time from above: a bound beyond t_max proves nothing either
    // way, so it is undecided, never refuted (refuted means a counterexample exists).
    if (verdict == ly::Verdict::Certified && !within) {
      verdict = ly::Verdict::Undecided;
      reason = "the certified bound " + shortest_text(b.upper) +
               " s exceeds t_max = " + shortest_text(P.t_max) +
               " s; (2.5) is an upper bound, so this is not a counterexample";
    }
  }
  if (verdict == ly::Verdict::Refuted && !r.counterexample) {
    verdict = ly::Verdict::Undecided;
    reason = "a box failed everywhere but no point counterexample was re-checked";
  }
  if (verdict == ly::Verdict::Undecided && reason.empty())
    reason = r.budget_exhausted ? "the box budget (search.max_boxes) ran out"
                                : "boxes reached search.min_width undecided";

  json vars = json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    vars.push_back({{"name", names[i]}, {"lo", domain(i).lower()}, {"hi", domain(i).upper()}});
  json report = {{"problem", P.name},
                 {"file", P.options.problem.string()},
                 {"property", P.property},
                 {"equations", P.equations},
                 {"claim", P.prop->name()},
                 {"strict", P.prop->strict()},
                 {"verdict", ly::to_string(verdict)},
                 {"reason", reason.empty() ? json(nullptr) : json(reason)},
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
                 {"settings",
                  {{"max_boxes", settings.max_boxes},
                   {"min_width", settings.min_width},
                   {"split", ly::to_string(settings.split)},
                   {"form", ly::to_string(settings.form)},
                   {"sign_splits", settings.use_hints},
                   {"threads", settings.threads},
                   {"batch", settings.batch},
                   {"stop_at_counterexample", settings.stop_at_counterexample}}},
                 {"variables", vars},
                 {"reaching_time", reach}};
  if (!P.extra_key.empty()) report[P.extra_key] = P.extra(r);
  report["partial"] = run.interrupted;
  if (run.interrupted) {  // the finished part only; the checkpoint holds the rest
    report["verdict"] = "partial";
    write_checkpoint(out, fp, bnb_state_json(run.state), prefix);
  }
  if (r.counterexample) {
    report["counterexample"] = {{"point", point_json(names, r.counterexample->point)},
                                {"margin_double", r.counterexample->margin_double},
                                {"rechecked_in_double", r.counterexample->rechecked}};
    if (P.replay) {
      std::ofstream f(out.file(prefix + "replay.toml"));
      f << replay_scenario(P, *r.counterexample);
      const std::string scenario = (where / "replay.toml").string();
      report["replay"] = {
          {"scenario", scenario},
          {"command", "asmc simulate " + scenario + " --out " + (where / "replay").string()},
          {"what", P.replay->what}};
    } else {
      report["replay"] = {{"unavailable", P.no_replay}};
    }
  }
  {
    std::ofstream f(out.file(prefix + "report.json"));
    f << std::setprecision(17) << report.dump(2) << "\n";
  }
  std::vector<int> free;
  for (Eigen::Index i = 0; i < domain.size(); ++i)
    if (boost::numeric::width(domain(i)) > 0) free.push_back(static_cast<int>(i));
  if (free.size() == 2 && !P.options.no_figure) {
    const int a = free[0], b = free[1];
    {
      std::ofstream f(out.file(prefix + "paving.dat"));
      f << std::setprecision(17) << "# x y xlo xhi ylo yhi color(verdict)\n";
      for (const auto& l : r.leaves) {
        const char* color = l.verdict == ly::BoxVerdict::Certified
                                ? "0x2ca02c"
                                : (l.verdict == ly::BoxVerdict::Refuted ? "0xd62728" : "0xffbf00");
        f << value_of(l.box(a)) << " " << value_of(l.box(b)) << " " << l.box(a).lower() << " "
          << l.box(a).upper() << " " << l.box(b).lower() << " " << l.box(b).upper() << " " << color
          << "\n";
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
  return report;
}

int verify_exit_code(const nlohmann::json& report) {
  return report.at("verdict").get<std::string>() == "certified" ? 0 : 1;
}

}  // namespace asmc::app
