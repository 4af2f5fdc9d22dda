// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/scenario.hpp"

#include <cmath>
#include <stdexcept>

#include "asmc/app/controller_factory.hpp"
#include "asmc/app/flexible_scenario.hpp"
#include "asmc/app/singularity_setup.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/expr/formula_plant.hpp"

namespace asmc::app {
namespace {

std::unique_ptr<Plant> make_tss(const TomlSection& t) {
  return make_tss_plant(Tss(read_tss_parameters(t)));
}

std::unique_ptr<Plant> make_hexapod(const TomlSection& t) {
  return make_hexapod_plant(read_hexapod_parameters(t), t.where(""));
}

std::unique_ptr<Plant> make_linear(const TomlSection& t) {
  const LinearPlantMatrices m = read_linear_plant(t);
  std::vector<std::string> names;
  for (int i = 0; i < m.input.rows(); ++i) names.push_back("q" + std::to_string(i + 1));
  return std::make_unique<PlantAdapter<LinearAffinePlant>>(
      LinearAffinePlant(m.stiffness, m.damping, m.input), names);
}

/// [plant] type = "formula" (docs/scenarios.md, "Formula plants").
std::unique_ptr<Plant> make_formula(const TomlSection& t) {
  const expr::FormulaPlant plant(expr::compile_formula_plant(read_formula_plant_spec(t)));
  return std::make_unique<PlantAdapter<expr::FormulaPlant>>(plant,
                                                            plant.program().coordinate_names);
}

Disturbance read_disturbance(const TomlSection& d, int dof, double* bound) {
  const std::string type = d.choice("type", {"none", "sinusoid", "constant", "random"}, "none");
  Disturbance out = NoDisturbance{};
  if (type == "sinusoid") {
    SinusoidDisturbance s;
    s.amplitude = d.number("amplitude", 1.0);
    s.frequency = d.number("frequency", 10.0);
    s.argument = d.choice("argument", {"time", "position"}, "time") == "time"
                     ? SinusoidArgument::Time
                     : SinusoidArgument::Position;
    if (d.has("phase")) s.phase = d.vector("phase", dof);
    out = s;
  } else if (type == "constant") {
    out = ConstantDisturbance{d.vector("value", dof)};
  } else if (type == "random") {
    BoundedRandomDisturbance r;
    r.amplitude = d.nonnegative("amplitude", 1.0);
    r.hold_period = d.positive("hold", 0.01);
    r.seed = static_cast<std::uint64_t>(d.positive_integer("seed", 1));
    out = r;
  }
  *bound = asmc::bound(out, dof);
  if (d.has("bound")) {  // a declared bound L must dominate the model's own
    const double L = d.nonnegative("bound", 0.0);
    if (L < *bound)
      d.fail("bound", "smaller than the disturbance's own bound " + std::to_string(*bound));
    *bound = L;
  }
  return out;
}

}  // namespace

LinearPlantMatrices read_linear_plant(const TomlSection& t) {
  const int n = static_cast<int>(t.integer_in("dof", 1, 1, 6));
  auto square = [&](const std::string& key, const Eigen::MatrixXd& fallback) {
    if (!t.has(key)) return fallback;
    Eigen::MatrixXd m = t.matrix(key, n);
    if (m.rows() != n) t.fail(key, "expected " + std::to_string(n) + " rows");
    return m;
  };
  LinearPlantMatrices m;
  m.stiffness = square("stiffness", Eigen::MatrixXd::Zero(n, n));
  m.damping = square("damping", Eigen::MatrixXd::Zero(n, n));
  m.input = square("g", Eigen::MatrixXd::Identity(n, n));
  if (std::abs(m.input.determinant()) < 1e-12) t.fail("g", "input matrix is singular");
  return m;
}

expr::FormulaPlantSpec read_formula_plant_spec(const TomlSection& t) {
  expr::FormulaPlantSpec spec;
  spec.dof = static_cast<int>(t.integer_in("dof", 1, 1, 6));
  spec.where_dof = t.where("dof");
  spec.where_parameters = t.where("params");
  spec.where_f = t.where("f");
  spec.where_g = t.where("g");
  if (const auto params = t.optional_section("params"))
    for (const auto& name : params->keys())
      spec.parameters.emplace_back(name, params->number(name));
  const std::vector<std::string> f = t.strings("f");
  for (std::size_t i = 0; i < f.size(); ++i)
    spec.f.push_back({f[i], spec.where_f + "[" + std::to_string(i) + "]"});
  const auto g = t.string_rows("g");
  for (std::size_t i = 0; i < g.size(); ++i) {
    spec.g.emplace_back();
    for (std::size_t j = 0; j < g[i].size(); ++j)
      spec.g.back().push_back(
          {g[i][j], spec.where_g + "[" + std::to_string(i) + "][" + std::to_string(j) + "]"});
  }
  return spec;
}

TssParameters read_tss_parameters(const TomlSection& t) {
  TssParameters p;
  p.inertia_s = t.positive("I_s", p.inertia_s);
  p.inertia_y = t.positive("I_y", p.inertia_y);
  p.inertia_pi = t.number("I_Pi", p.inertia_pi);
  p.omega_z = t.number("omega_z", p.omega_z);
  p.mu = t.positive("mu", p.mu);
  p.orbit_radius = t.positive("r", p.orbit_radius);
  p.mass = t.positive("M", p.mass);
  p.tether_length = t.positive("l", p.tether_length);
  try {
    (void)Tss(p);
  } catch (const std::exception& e) {  // the model's own validation
    t.fail("", e.what());
  }
  return p;
}

HexapodParameters read_hexapod_parameters(const TomlSection& t, bool singular_home_ok) {
  HexapodParameters p;
  p.geometry.allow_singular_home = t.boolean("allow_singular_home", singular_home_ok);
  const std::string geometry =
      t.choice("geometry", {"telescope", "semi_regular", "custom"}, "telescope");
  if (geometry == "semi_regular") {
    SemiRegularHexapod g;
    g.base_radius = t.positive("base_radius", g.base_radius);
    g.platform_radius = t.positive("platform_radius", g.platform_radius);
    g.base_half_angle = t.nonnegative("base_half_angle", g.base_half_angle);
    g.platform_half_angle = t.nonnegative("platform_half_angle", g.platform_half_angle);
    g.height = t.positive("height", g.height);
    const bool singular_ok = p.geometry.allow_singular_home;
    p.geometry = make_semi_regular_hexapod(g, t.where("geometry"), singular_ok);
  } else if (geometry == "custom") {
    // checked before the fixed 3 x 6 matrices take them: assigning 8 joints wrote past their
    // 18 entries where asserts are off (fuzz finding, docs/trust.md)
    const Eigen::MatrixXd base = t.matrix("base_joints", 3),
                          platform = t.matrix("platform_joints", 3);
    if (base.rows() != 6)
      t.fail("base_joints", "expected 6 joints, got " + std::to_string(base.rows()));
    if (platform.rows() != 6)
      t.fail("platform_joints", "expected 6 joints, got " + std::to_string(platform.rows()));
    p.geometry.base = base.transpose();
    p.geometry.platform = platform.transpose();
    p.geometry.home_position = t.vector("home_position", Eigen::VectorXd(Eigen::Vector3d::Zero()));
    p.geometry.validate(t.where("geometry"));
  }
  p.mass = t.positive("mass", p.mass);
  p.inertia = t.vector("inertia", Eigen::VectorXd(p.inertia));
  p.gravity = t.vector("gravity", Eigen::VectorXd(p.gravity));
  p.orientation = parse_hexapod_orientation(
      t.choice("orientation", {"tait_bryan_xyz", "euler_zxz"}, "tait_bryan_xyz"),
      t.where("orientation"));
  if (t.has("leg_length_min") || t.has("leg_length_max")) {  // docs/hexapod.md, "Leg strokes"
    const LegStroke d = default_leg_stroke(p.geometry);
    p.leg_stroke = LegStroke{t.number("leg_length_min", d.min_length),
                             t.number("leg_length_max", d.max_length)};
  }
  p.validate(t.where(""));
  return p;
}

std::unique_ptr<Plant> make_plant(const TomlSection& t, std::string* type_out) {
  const std::string type = t.choice("type", {"tss", "hexapod", "linear", "formula"}, "tss");
  if (type_out) *type_out = type;
  if (type == "tss") return make_tss(t);
  if (type == "linear") return make_linear(t);
  if (type == "formula") return make_formula(t);
  return make_hexapod(t);
}

SimSettings read_sim_settings(const TomlSection& t) {
  SimSettings s;
  const std::string mode = t.choice("mode", {"sampled", "continuous", "ideal"}, "sampled");
  s.mode = mode == "sampled" ? SimMode::Sampled
                             : (mode == "continuous" ? SimMode::Continuous : SimMode::Ideal);
  const std::string st = t.choice("stepper", {"rk4", "dopri5", "rosenbrock4", "rkf78"}, "dopri5");
  s.stepper = st == "rk4"      ? Stepper::Rk4
              : st == "dopri5" ? Stepper::Dopri5
              : st == "rkf78"  ? Stepper::Rkf78
                               : Stepper::Rosenbrock4;
  s.dense_output = t.boolean("dense_output", false);
  if (s.dense_output && (s.mode != SimMode::Continuous || s.stepper != Stepper::Dopri5))
    t.fail("dense_output", "needs mode = \"continuous\" and stepper = \"dopri5\"");
  s.t_end = t.positive("t_end", s.t_end);
  s.h = t.positive("h", s.h);
  if (s.h > s.t_end) t.fail("h", "step larger than t_end");
  if (s.t_end / s.h > 5e8) t.fail("h", "more than 5e8 steps; raise h or lower t_end");
  s.substeps = static_cast<int>(t.integer_in("substeps", s.substeps, 1, 1000000));
  s.abs_tol = t.positive("abs_tol", s.abs_tol);
  s.rel_tol = t.positive("rel_tol", s.rel_tol);
  s.record_every = static_cast<int>(t.integer_in("record_every", s.record_every, 1, 1000000000));
  if (s.t_end / s.h / s.record_every > 1e7)  // rows held in memory (docs/simulate.md)
    t.fail("record_every", "more than 1e7 recorded rows (t_end / h / record_every); raise it");
  s.divergence_bound = t.positive("divergence_bound", s.divergence_bound);
  s.max_events = t.positive_integer("max_events", s.max_events);
  return s;
}

Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
  const TomlDocument doc = TomlDocument::load(file, overrides);
  const TomlSection root = doc.root();
  Scenario sc;
  sc.file = file.string();
  sc.name = root.string("name", file.stem().string());
  sc.description = root.string("description", "");
  sc.plant = make_plant(root.section("plant"), &sc.plant_type);
  if (sc.plant_type == "hexapod") sc.hexapod = read_hexapod_parameters(root.section("plant"));
  const int n = sc.plant->dof();

  const TomlSection init = root.section("initial");
  // both read before the comma initializer: a refusal thrown inside it would unwind through
  // its destructor, which asserts on the missing coefficients (fuzz finding, docs/trust.md)
  const Eigen::VectorXd x1 = init.vector("x1", n), x2 = init.vector("x2", Eigen::VectorXd::Zero(n));
  sc.x0.resize(2 * n);
  sc.x0 << x1, x2;

  if (auto d = root.optional_section("disturbance"))
    sc.disturbance = read_disturbance(*d, n, &sc.disturbance_bound);
  if (auto m = root.optional_section("measurement")) {
    sc.noise.amplitude = m->nonnegative("noise", 0.0);
    sc.noise.hold_period = m->positive("hold", sc.noise.hold_period);
    sc.noise.seed = static_cast<std::uint64_t>(m->positive_integer("seed", 7));
  }
  const TomlSection ctrl = root.section("controller");
  sc.controller_type = ctrl.string("type", "none");
  SingularitySetup sing = read_singularity_setup(root, sc.plant_type, sc.controller_type);
  sc.monitor = std::move(sing.monitor);
  if (const auto model = ctrl.optional_section("model")) {
    if (model->has("type")) model->fail("type", "the controller's model has the plant's type");
    sc.controller_model = make_plant(root.section("plant").overlaid_by(*model));
  }
  sc.controller = make_controller(ctrl, sc.controller_model ? *sc.controller_model : *sc.plant,
                                  sc.disturbance_bound, sing.epsilon);
  sc.x1_target = ctrl.has("x1_target") ? ctrl.vector("x1_target", n) : Eigen::VectorXd::Zero(n);
  if (sc.monitor) sc.monitor->path_target = sc.x1_target;  // the path: x1(0) -> x1*
  const TomlSection sim = root.section("sim");
  sc.settings = read_sim_settings(sim);
  if (sc.settings.mode == SimMode::Ideal) {  // docs/simulate.md, "Ideal mode"
    if (!sc.controller->has_switching_form())
      sim.fail("mode",
               "\"ideal\" needs a law whose only discontinuity is Sign(sigma) (controller "
               "type \"smc\" without boundary_layer, or \"smc_equivalent_adaptive\"); "
               "controller \"" +
                   sc.controller_type +
                   "\" has none: " + sc.controller->no_switching_form_reason());
    if (sc.noise.amplitude != 0.0)
      sim.fail("mode", "\"ideal\" is noise-free: set [measurement] noise = 0");
  }
  if (root.has("flexible"))
    sc.flexible = read_flexible_loop(
        root, sc.plant_type,
        sc.plant_type == "tss" ? read_tss_parameters(root.section("plant")) : TssParameters{});
  if (sc.flexible && sc.settings.mode != SimMode::Sampled)
    sim.fail("mode", "the flexible tether ([flexible]) runs the sampled loop only");
  doc.finish_except({"verify", "check", "compare"});  // the tables of those commands
  return sc;
}

SimResult simulate_scenario(const Scenario& sc) {
  if (sc.flexible) return simulate_flexible(sc.problem(), sc.settings, *sc.flexible);
  return sc.monitor ? simulate_monitored(sc.problem(), sc.settings, *sc.monitor)
                    : simulate(sc.problem(), sc.settings);
}

}  // namespace asmc::app
