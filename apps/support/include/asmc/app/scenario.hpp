// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A scenario file (docs/scenarios.md): plant, initial state, disturbance, measurement
/// noise, controller and simulation settings, every key validated.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asmc/app/toml_reader.hpp"
#include "asmc/control/controller.hpp"
#include "asmc/expr/formula_plant.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/plant.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/simulate.hpp"
#include "asmc/sim/singularity_monitor.hpp"
#include "asmc/sim/tether_closed_loop.hpp"

namespace asmc::app {

struct Scenario {
  std::string name;
  std::string description;
  std::string file;
  std::string plant_type;
  std::unique_ptr<Plant> plant;
  /// The hexapod's parameters (leg stroke included) when plant_type is "hexapod".
  std::optional<HexapodParameters> hexapod;
  /// [controller.model]: the plant as the controller believes it to be ([plant] with those
  /// keys replaced: a parameter mismatch); null when the controller knows the plant.
  std::unique_ptr<Plant> controller_model;
  std::unique_ptr<Controller> controller;
  std::string controller_type;
  Disturbance disturbance = NoDisturbance{};
  double disturbance_bound = 0;  // L of (2.1)
  MeasurementNoise noise;
  Eigen::VectorXd x0;         // (x1(0), x2(0))
  Eigen::VectorXd x1_target;  // x1* (zero if the scenario has no [reference])
  SimSettings settings;
  /// [singularity] of a hexapod scenario: the monitor adding sigma_min & co. to the run.
  std::optional<SingularityMonitorSpec> monitor;
  /// [flexible] of a TSS scenario: the loop closes around the lumped-mass tether
  /// (docs/flexible-tether.md, "Closed loop"); the plant above stays the design model.
  std::optional<FlexibleLoopSettings> flexible;

  SimProblem problem() const { return {plant.get(), controller.get(), disturbance, noise, x0}; }
};

/// Loads and validates a scenario file; `overrides` are --set key=value assignments.
/// Throws InputError naming the file and key.
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});

/// Runs the scenario: simulate(), then the singularity monitor when the scenario has one;
/// simulate_flexible() when it has [flexible].
SimResult simulate_scenario(const Scenario& scenario);

/// Reads the plant table ([plant]) alone: used by commands that need only the model.
std::unique_ptr<Plant> make_plant(const TomlSection& plant_table, std::string* type = nullptr);

/// The linear plant x1'' = -K x1 - B x2 + g u of a [plant] table (type = "linear": dof,
/// stiffness, damping, g; docs/scenarios.md), validated.
struct LinearPlantMatrices {
  Eigen::MatrixXd stiffness, damping, input;
};
LinearPlantMatrices read_linear_plant(const TomlSection& plant_table);
/// The formula keys of a [plant] table (type = "formula": dof, params, f, g; docs/scenarios.md
/// "Formula plants"); compile_formula_plant checks the formulas and names their keys.
expr::FormulaPlantSpec read_formula_plant_spec(const TomlSection& plant_table);
/// The TSS keys of a [plant] table (docs/scenarios.md), Table 1 defaults, validated.
TssParameters read_tss_parameters(const TomlSection& plant_table);
/// The hexapod keys of a [plant] table (docs/scenarios.md), validated (geometry included).
/// `singular_home_ok`: the default of `allow_singular_home` (true for the singularity
/// analyser, which needs no regular home; false where a model inverts G at home).
HexapodParameters read_hexapod_parameters(const TomlSection& plant_table,
                                          bool singular_home_ok = false);

/// Reads [sim] into settings.
SimSettings read_sim_settings(const TomlSection& sim_table);

}  // namespace asmc::app
