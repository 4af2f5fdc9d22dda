// SPDX-License-Identifier: GPL-3.0-or-later
// A simulate scenario's SMC closed loop as a compare problem (asmc/app/closed_loop_system.hpp).
#include "asmc/app/closed_loop_system.hpp"
#include "asmc/common/shortest.hpp"

#include <charconv>
#include <sstream>

#include "asmc/app/controller_factory.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {
namespace {

/// A formula or TOML number: the shortest round-trip text ("x.0" for integers).
std::string number(double v) {
  return toml_float_text(v);
}

std::string array(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + toml_quoted(items[i]);
  return s + "]";
}

/// The drift f of the plant, one formula per velocity, over q1..qn, v1..vn, t, parameters.
std::vector<std::string> drift_formulas(const TomlSection& plant, const Scenario& sc,
                                        std::vector<std::pair<std::string, double>>& params) {
  std::vector<std::string> f;
  if (sc.plant_type == "formula") {
    const expr::FormulaPlantSpec spec = read_formula_plant_spec(plant);
    params = spec.parameters;
    for (const auto& text : spec.f) f.push_back("(" + text.text + ")");
    return f;
  }
  if (sc.plant_type != "linear")
    plant.fail("type",
               "asmc compare takes the closed loop of a formula or linear plant (its drift as "
               "formulas); \"" +
                   sc.plant_type + "\" is a C++ model");
  const LinearPlantMatrices m = read_linear_plant(plant);
  for (Eigen::Index i = 0; i < m.input.rows(); ++i) {
    std::string row = "0";
    for (Eigen::Index j = 0; j < m.input.rows(); ++j) {
      const std::string q = "q" + std::to_string(j + 1), v = "v" + std::to_string(j + 1);
      row += " - (" + number(m.stiffness(i, j)) + ")*" + q + " - (" + number(m.damping(i, j)) +
             ")*" + v;
    }
    f.push_back("(" + row + ")");
  }
  return f;
}

/// The constant disturbance xi (none: 0); other disturbances have no formula here.
Eigen::VectorXd constant_disturbance(const TomlSection& root, int n) {
  const auto d = root.optional_section("disturbance");
  const std::string type = d ? d->string("type", "none") : "none";
  if (type == "none") return Eigen::VectorXd::Zero(n);
  if (type != "constant")
    d->fail("type", "asmc compare takes a constant disturbance (or none) on a simulate scenario");
  return d->vector("value", n);
}

/// The [compare] keys, copied into [run] (their values as TOML text).
std::string run_keys(const TomlSection& root) {
  const auto c = root.optional_section("compare");
  if (!c) return "";
  std::ostringstream t;
  for (const auto& key : c->keys()) {
    if (key == "x0" || key == "t_end")
      c->fail(key, "the run starts at [initial] and ends at sim.t_end");
    const bool integer = key == "max_events" || key == "zeno_window";
    t << key << " = " << (integer ? std::to_string(c->integer(key, 0)) : number(c->number(key)))
      << "\n";
  }
  return t.str();
}

}  // namespace

std::optional<std::string> closed_loop_compare_text(const std::filesystem::path& file,
                                                    const std::vector<std::string>& overrides) {
  const TomlDocument doc = TomlDocument::load(file, overrides);
  const TomlSection root = doc.root();
  if (!root.has("controller") || root.has("system")) return std::nullopt;
  const Scenario sc = load_scenario(file, overrides);  // validates simulate's keys
  const auto ctl = root.section("controller");
  if (sc.controller_type != "smc")
    ctl.fail("type", "asmc compare takes the closed loop of controller type \"smc\" (2.4)/(2.6)");
  const int n = sc.plant->dof();
  const SmcConfig law = read_smc_law(ctl, n, sc.disturbance_bound);
  if (law.gain_mode == SmcGainMode::StateNorm)
    ctl.fail("gain", "asmc compare takes gain = \"bound\" or \"fixed\" (a constant k)");
  std::vector<std::pair<std::string, double>> params;
  const std::vector<std::string> f = drift_formulas(root.section("plant"), sc, params);
  const Eigen::VectorXd xi = constant_disturbance(root, n);
  const double k = law.gain_mode == SmcGainMode::Bound ? law.bound_L + law.rho : law.k;
  std::vector<std::string> states, surfaces, field;
  for (int i = 0; i < n; ++i) states.push_back("q" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) states.push_back("v" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) {
    const std::string q = states[i], v = states[n + i], w = "w" + std::to_string(i + 1);
    surfaces.push_back(v + " + " + number(law.c(i)) + "*(" + q + " - (" + number(law.x1_target(i)) +
                       "))");
    field.push_back(v);
  }
  for (int i = 0; i < n; ++i) {
    const std::string known =
        law.cancel_known ? "-" + number(law.c(i)) + "*v" + std::to_string(i + 1) : f[i];
    field.push_back(known + " + w" + std::to_string(i + 1) + " + (" + number(xi(i)) + ")");
  }
  std::ostringstream t;
  t << "# the closed loop of " << toml_quoted(file.string()) << " (asmc compare)\n"
    << "name = " << toml_quoted(sc.name) << "\n\n[system]\nstates = " << array(states)
    << "\nsurfaces = " << array(surfaces) << "\nfield = " << array(field) << "\n\n[parameters]\n";
  for (const auto& [name, value] : params) t << toml_quoted(name) << " = " << number(value) << "\n";
  for (int i = 0; i < n; ++i)
    t << "\n[[inputs]]\nname = \"w" << i + 1 << "\"\nsurface = " << i << "\nminus = \"" << number(k)
      << "\"\nplus = \"" << number(-k) << "\"\n";
  Eigen::VectorXd x0 = sc.x0;
  std::vector<std::string> x0_text;
  for (Eigen::Index i = 0; i < x0.size(); ++i) x0_text.push_back(number(x0(i)));
  t << "\n[run]\nx0 = [";
  for (std::size_t i = 0; i < x0_text.size(); ++i) t << (i ? ", " : "") << x0_text[i];
  t << "]\nt_end = " << number(sc.settings.t_end) << "\n" << run_keys(root);
  return t.str();
}

}  // namespace asmc::app
