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
#include "asmc/filippov/smc_closed_loop.hpp"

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
  if (sc.plant_type == "formula") {
    const expr::FormulaPlantSpec spec = read_formula_plant_spec(plant);
    params = spec.parameters;
    std::vector<std::string> f;
    for (const auto& text : spec.f) f.push_back(text.text);
    return f;
  }
  if (sc.plant_type != "linear")
    plant.fail("type",
               "asmc compare takes the closed loop of a formula or linear plant (its drift as "
               "formulas); \"" +
                   sc.plant_type + "\" is a C++ model");
  const LinearPlantMatrices m = read_linear_plant(plant);
  return filippov::linear_drift(m.stiffness, m.damping);
}

std::string texts(const std::vector<filippov::FormulaText>& items) {
  std::vector<std::string> t;
  for (const auto& item : items) t.push_back(item.text);
  return array(t);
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
  filippov::SmcClosedLoopConfig loop;
  loop.drift = drift_formulas(root.section("plant"), sc, loop.parameters);
  loop.xi = constant_disturbance(root, n);
  loop.k = law.gain_mode == SmcGainMode::Bound ? law.bound_L + law.rho : law.k;
  loop.c = law.c;
  loop.x1_target = law.x1_target;
  loop.cancel_known = law.cancel_known;
  const filippov::FormulaSystemSpec spec = filippov::smc_closed_loop(loop);
  std::ostringstream t;
  t << "# the closed loop of " << toml_quoted(file.string()) << " (asmc compare)\n"
    << "name = " << toml_quoted(sc.name) << "\n\n[system]\nstates = " << array(spec.states)
    << "\nsurfaces = " << texts(spec.surfaces) << "\nfield = " << texts(spec.field)
    << "\n\n[parameters]\n";
  for (const auto& [name, value] : spec.parameters)
    t << toml_quoted(name) << " = " << number(value) << "\n";
  for (const auto& in : spec.inputs)
    t << "\n[[inputs]]\nname = \"" << in.name << "\"\nsurface = " << in.surface << "\nminus = \""
      << in.minus.text << "\"\nplus = \"" << in.plus.text << "\"\n";
  Eigen::VectorXd x0 = sc.x0;
  std::vector<std::string> x0_text;
  for (Eigen::Index i = 0; i < x0.size(); ++i) x0_text.push_back(number(x0(i)));
  t << "\n[run]\nx0 = [";
  for (std::size_t i = 0; i < x0_text.size(); ++i) t << (i ? ", " : "") << x0_text[i];
  t << "]\nt_end = " << number(sc.settings.t_end) << "\n" << run_keys(root);
  return t.str();
}

}  // namespace asmc::app
