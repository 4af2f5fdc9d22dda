// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...`: interval branch and bound of
// one property (lyapunov/): sliding existence (2.4)-(2.6), Lyapunov decrease (2.5),
// reaching-time bound (2.5), or a user's formulas. Writes report.json and, for 2-D
// problems, paving.png. Exit 0 certified, 1 refuted or undecided, 2 bad input.
// Every key and output: docs/verification.md.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: instantiates TssTpl for Interval and AutoDiff-over-Interval
#include "asmc/model/tss.hxx"

namespace {

namespace ly = asmc::lyapunov;
using asmc::Interval;
using asmc::IntervalVector;
using json = nlohmann::json;

struct Options {
  std::string problem, out;
  std::vector<std::string> overrides;
  bool no_figure = false;
};

// A number or a [lo, hi] pair.
Interval range(const asmc::app::TomlSection& s, const std::string& key) {
  Eigen::VectorXd v;
  try {
    return Interval(s.number(key));
  } catch (const asmc::InputError&) {
    v = s.vector(key, 2);
  }
  if (!(v(0) <= v(1))) s.fail(key, "range [lo, hi] needs lo <= hi");
  return Interval(v(0), v(1));
}
IntervalVector rows(const asmc::app::TomlSection& s, const std::string& key, int n) {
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

struct Problem {
  std::string name, property, equations;
  std::unique_ptr<ly::Property> prop;
  ly::BnbSettings settings;
  // reaching time
  bool reaching = false;
  IntervalVector x1_0, x2_0;
  Eigen::VectorXd c, x1_target;
  Interval rho;
  double t_max = -1;
};

template <class Factory>
std::unique_ptr<ly::Property> make_smc(const asmc::app::TomlSection& root, Factory factory, int n,
                                       const std::vector<std::string>& coords, ly::SmcClaim claim,
                                       Problem& P) {
  const auto law = root.section("law");
  ly::SmcMargins<Factory> f;
  f.n = n;
  f.claim = claim;
  f.plant = std::move(factory);
  f.law.c = law.vector("c", n);
  for (int i = 0; i < n; ++i)
    if (!(f.law.c(i) > 0)) law.fail("c", "surface slopes must be positive (2.2)");
  f.law.x1_target = law.vector("x1_target", n);
  const std::string gain = law.choice("gain", {"bound_plus_rho", "fixed"}, "bound_plus_rho");
  f.law.gain_from_bound = gain == "bound_plus_rho";
  f.law.cancel_known = law.boolean("cancel_known", true);
  std::vector<std::string> params;
  std::vector<Interval> values;
  auto positive_range = [&](const std::string& key) {
    const Interval r = range(law, key);
    if (!(r.lower() > 0)) law.fail(key, "must be positive");
    return r;
  };
  if (f.law.gain_from_bound) {
    params = {"rho", "L"};
    values = {positive_range("rho"), range(law, "L")};
    if (!(values[1].lower() >= 0)) law.fail("L", "disturbance bound must be >= 0");
    f.law.gain_param = 0;
    f.law.bound_param = 1;
  } else {
    params = {"k"};
    values = {positive_range("k")};
    f.law.gain_param = 0;
  }
  if (claim == ly::SmcClaim::LyapunovDecrease) {
    if (law.has("rate")) {
      params.push_back("rate");
      values.push_back(positive_range("rate"));
      f.law.rate_param = static_cast<int>(params.size()) - 1;
    } else if (!f.law.gain_from_bound) {
      law.fail("rate", "the claimed rho of (2.5) is needed with gain = \"fixed\"");
    }
  }
  const auto box = root.section("box");
  const IntervalVector x1 = rows(box, "x1", n), x2 = rows(box, "x2", n);
  IntervalVector xi(n);
  if (box.has("xi")) {
    xi = rows(box, "xi", n);
  } else {
    const double L = f.law.gain_from_bound ? values[1].upper() : 0.0;
    for (int i = 0; i < n; ++i) xi(i) = Interval(-L, L);
  }
  IntervalVector domain(3 * n + static_cast<int>(values.size()));
  domain << x1, x2, xi, Eigen::Map<IntervalVector>(values.data(), values.size());
  P.c = f.law.c;
  P.x1_target = f.law.x1_target;
  P.rho = f.law.rate_param >= 0 ? values[f.law.rate_param] : values[0];
  const bool strict = claim == ly::SmcClaim::SlidingExistence;
  return std::make_unique<ly::MarginProperty<ly::SmcMargins<Factory>>>(
      f, P.name, ly::smc_variable_names(n, params, coords), domain, strict);
}

Problem load(const Options& o) {
  auto doc = asmc::app::TomlDocument::load(o.problem, o.overrides);
  const auto root = doc.root();
  Problem P;
  P.name = root.string("name", std::filesystem::path(o.problem).stem().string());
  P.property = root.choice("property",
                           {"sliding_existence", "lyapunov_decrease", "reaching_time", "formula"},
                           "sliding_existence");
  if (P.property == "formula") {
    P.equations = "user formulas";
    const auto fs = root.section("formula");
    const auto vars = fs.strings("variables");
    const IntervalVector box = rows(fs, "box", static_cast<int>(vars.size()));
    std::vector<ly::FormulaClaim> claims;
    for (const auto& c : fs.sections("claim"))
      claims.push_back({c.string("margin"), c.string("where", "")});
    if (claims.empty()) fs.fail("claim", "at least one [[formula.claim]] is needed");
    const bool strict = fs.boolean("strict", true);
    P.prop = std::make_unique<ly::MarginProperty<ly::FormulaMargins>>(
        ly::make_formula_property(P.name, vars, box, claims, strict, fs.where("claim")));
  } else {
    const auto claim = P.property == "sliding_existence" ? ly::SmcClaim::SlidingExistence
                                                         : ly::SmcClaim::LyapunovDecrease;
    P.equations = claim == ly::SmcClaim::SlidingExistence ? "(2.4)-(2.6)" : "(2.3)-(2.5)";
    const auto plant = root.section("plant");
    const std::string model = plant.choice("model", {"linear", "tss"}, "linear");
    if (model == "tss") {
      const asmc::TssParameters p = asmc::app::read_tss_parameters(plant);
      P.prop = make_smc(root, TssFactory{p}, 2, {"alpha", "beta"}, claim, P);
    } else {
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
      P.prop = make_smc(root, LinearFactory{K, B, G}, n, {}, claim, P);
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
      for (int i = 0; i < n; ++i)
        if (!boost::numeric::subset(P.x1_0(i), d(i)) ||
            !boost::numeric::subset(P.x2_0(i), d(n + i)))
          r.fail(i < n ? "x1" : "x2", "the initial box must lie inside the verified box");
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
    P.settings.threads = static_cast<int>(s->positive_integer("threads", 2));
    P.settings.batch = static_cast<int>(s->positive_integer("batch", 64));
    P.settings.use_hints = s->boolean("sign_splits", true);
    P.settings.stop_at_counterexample = s->boolean("stop_at_counterexample", false);
  }
  doc.finish();
  return P;
}

json point_json(const std::vector<std::string>& names, const Eigen::VectorXd& x) {
  json j = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = x(static_cast<Eigen::Index>(i));
  return j;
}

int run(const Options& o) {
  Problem P = load(o);
  asmc::check_interval_rounding();
  P.settings.keep_leaves = true;
  const auto r = ly::verify(*P.prop, P.settings);
  const auto names = P.prop->variables();
  const IntervalVector domain = P.prop->domain();

  ly::Verdict verdict = r.verdict;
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
    if (verdict == ly::Verdict::Certified && !within) verdict = ly::Verdict::Refuted;
  }

  asmc::app::OutputDir out(o.out);
  json vars = json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    vars.push_back({{"name", names[i]}, {"lo", domain(i).lower()}, {"hi", domain(i).upper()}});
  json report = {{"problem", P.name},
                 {"file", o.problem},
                 {"property", P.property},
                 {"equations", P.equations},
                 {"claim", P.prop->name()},
                 {"strict", P.prop->strict()},
                 {"verdict", ly::to_string(verdict)},
                 {"fractions",
                  {{"certified", r.certified_fraction},
                   {"refuted", r.refuted_fraction},
                   {"undecided", r.undecided_fraction}}},
                 {"counterexample", nullptr},
                 {"counters",
                  {{"boxes", r.boxes},
                   {"max_depth", r.max_depth},
                   {"leaves", r.leaves.size()},
                   {"mean_value_helped", r.mean_value_helped},
                   {"budget_exhausted", r.budget_exhausted},
                   {"seconds", r.seconds}}},
                 {"settings",
                  {{"max_boxes", P.settings.max_boxes},
                   {"min_width", P.settings.min_width},
                   {"split", ly::to_string(P.settings.split)},
                   {"form", ly::to_string(P.settings.form)},
                   {"sign_splits", P.settings.use_hints},
                   {"threads", P.settings.threads},
                   {"batch", P.settings.batch},
                   {"stop_at_counterexample", P.settings.stop_at_counterexample}}},
                 {"variables", vars},
                 {"reaching_time", reach}};
  if (r.counterexample)
    report["counterexample"] = {{"point", point_json(names, r.counterexample->point)},
                                {"margin_double", r.counterexample->margin_double},
                                {"rechecked_in_double", r.counterexample->rechecked}};
  {
    std::ofstream f(out.file("report.json"));
    f << std::setprecision(17) << report.dump(2) << "\n";
  }
  std::vector<int> free;
  for (Eigen::Index i = 0; i < domain.size(); ++i)
    if (boost::numeric::width(domain(i)) > 0) free.push_back(static_cast<int>(i));
  if (free.size() == 2 && !o.no_figure) {
    const int a = free[0], b = free[1];
    {
      std::ofstream f(out.file("paving.dat"));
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
    gp << "set terminal pngcairo size 900,800 font 'sans,11' noenhanced\nset output 'paving.png'\n"
       << "set title \"" << P.name << ": " << ly::to_string(verdict)
       << " (green certified, red refuted, "
       << "amber undecided)\"\n"
       << "set xlabel '" << names[a] << "'\nset ylabel '" << names[b] << "'\n"
       << "set xrange [" << domain(a).lower() << ":" << domain(a).upper() << "]\n"
       << "set yrange [" << domain(b).lower() << ":" << domain(b).upper() << "]\n"
       << "set style fill solid 0.7 border rgb '#404040'\nunset key\n";
    if (r.counterexample)
      gp << "set label 1 'counterexample' at " << r.counterexample->point(a) << ","
         << r.counterexample->point(b) << " point pt 7 ps 1.5 lc rgb 'black' offset 1,1 front\n";
    gp << "plot 'paving.dat' using 1:2:3:4:5:6:7 with boxxyerror lc rgb variable\n";
    out.file("paving.png");
    asmc::app::run_gnuplot(gp.str(), out.staging());
  }
  out.commit();
  std::cout << "asmc verify: " << P.name << " " << P.equations << ": " << ly::to_string(verdict)
            << " (certified " << r.certified_fraction << ", refuted " << r.refuted_fraction
            << ", undecided " << r.undecided_fraction << "; " << r.boxes << " boxes, depth "
            << r.max_depth << ", " << r.seconds << " s) -> " << o.out << "\n";
  return verdict == ly::Verdict::Certified ? 0 : 1;
}

const bool registered = asmc::app::register_command(
    "verify", "Interval verification of sliding existence, Lyapunov decrease, reaching time",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<Options>();
      sub.add_option("problem", o->problem, "Problem file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a problem key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip paving.png");
      return [o] { return run(*o); };
    });

}  // namespace
