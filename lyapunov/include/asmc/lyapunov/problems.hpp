// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The verification problems of `asmc verify` (docs/verification.md) built from plain
/// configuration data, so that a C++ user builds the same interval problem the command does:
/// fill a config (the plant, the law's parameters as ranges, the box), call a builder, and run
/// the returned Property through branch_and_bound. The configs are valid by contract (the
/// command checks each TOML key and names it); a builder throws std::invalid_argument on a
/// combination no builder covers.
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/expr/formula_plant.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/scalar/interval.hpp"

namespace asmc::lyapunov {

/// The linear plant x1'' = -K x1 - B x2 + G u (a LinearAffinePlantTpl), n = G.rows().
struct LinearPlantConfig {
  Eigen::MatrixXd stiffness, damping, input;
};
/// The plant of a verification problem: linear, the tethered satellite system (n = 2), the
/// hexapod of section 4.2 (n = 6; SMC problems with the sigma_min certificate only) or a
/// formula plant (expr/formula_plant.hpp: evaluated in intervals from the same programs, so
/// the bounds of f and g over a box are derived, never typed).
using ProblemPlant =
    std::variant<LinearPlantConfig, TssParameters, HexapodParameters, expr::FormulaPlant>;
/// Its number of degrees of freedom n.
int plant_dof(const ProblemPlant& plant);
/// The names of its coordinates (empty for a linear plant: numbered ones; q1..qn for a
/// formula plant).
std::vector<std::string> plant_coordinates(const ProblemPlant& plant);

/// The conventional or regularized SMC, sliding existence (2.4)-(2.6) or the decrease of
/// V = sigma^T sigma / 2 (2.3)-(2.5), on the box x1 x x2 x xi x (the law's parameters).
struct SmcProblemConfig {
  std::string name;
  SmcClaim claim = SmcClaim::SlidingExistence;
  bool regularized = false;  ///< (2.23)-(2.26), sliding existence (or the sigma_min certificate)
  bool sigma_min = false;    ///< certificate: interval bound on sigma_min(g) (hexapod: always)
  Eigen::VectorXd c, x1_target;
  /// Conventional law: k = L + rho (gain_from_bound) or a fixed k; regularized: fixed k, eps.
  bool gain_from_bound = true;
  bool cancel_known = true;
  Interval k, rho, L, eps;
  std::optional<Interval> rate;  ///< the claimed rho of (2.5) (LyapunovDecrease)
  IntervalVector x1, x2;
  std::optional<IntervalVector> xi;  ///< default [-L, L] (conventional, bound gain) or 0
  /// Hexapod, conventional law: the true mass and principal inertia (a mismatch); the law
  /// keeps the plant's.
  std::optional<Interval> mass;
  std::optional<IntervalVector> inertia;
};

/// The problem of the law the simulator runs (what is certified is what runs): c, x1*,
/// cancel_known and the gains of a ConventionalSmcLaw with gain Bound (k = L + rho) or Fixed,
/// as point intervals (std::invalid_argument for StateNorm). The Sign law is verified: the
/// boundary layer and the discretization are not part of the problem. The box, the claimed
/// rate and the certificate are the caller's.
SmcProblemConfig smc_problem_config(const ConventionalSmcLaw& law, SmcClaim claim);

/// The sigma_min certificate's report: the least lower bound on sigma_min(g) over the final
/// boxes (they cover the domain) and, regularized, the largest m(eps) of (2.25) it allows.
struct SigmaMinSummary {
  double sigma_min_g_lower = 0;
  std::optional<double> m_eps_upper;
};

/// A built SMC problem: the property and what a report or a replay needs of it.
struct SmcProblem {
  std::unique_ptr<Property> property;
  std::string equations;  ///< the seed's equations it checks
  /// c, x1_target and the parameter indices (after the 3n state and disturbance variables);
  /// regularized: k at gain_param = 0, eps at eps_param = 1.
  SmcLawData law;
  int eps_param = -1;
  Interval rate;  ///< the rate of V' <= -rate sqrt(2V): the claimed one, or the law's first
  int mass_param = -1, inertia_param = -1;  ///< hexapod mismatch (parameter indices)
  std::function<SigmaMinSummary(const BnbResult&)> sigma_min;  ///< empty without the certificate
};
SmcProblem build_smc_problem(const SmcProblemConfig& config, const ProblemPlant& plant);

/// A point of an SMC problem's domain read as the closed loop it stands for (a counterexample
/// replayed as a simulation): the state, the disturbance (held constant), the law's gains at
/// the point and, for a hexapod mismatch, the plant's true mass and inertia.
struct SmcPoint {
  Eigen::VectorXd x1, x2, xi;
  double k = 0;           ///< a fixed gain (conventional gain = "fixed", regularized)
  double rho = 0, L = 0;  ///< k = L + rho (conventional, gain_from_bound)
  double eps = 0;         ///< regularized
  std::optional<double> mass;
  std::optional<Eigen::Vector3d> inertia;
};
/// Where the variables sit (x1, x2, xi: n each, then the parameters): copyable, without the
/// property.
struct SmcLayout {
  int n = 0;
  SmcLawData law;
  int eps_param = -1, mass_param = -1, inertia_param = -1;
  SmcPoint point(const Eigen::VectorXd& x) const;
};
SmcLayout smc_layout(const SmcProblem& problem);

/// The adaptive law's condition (section 2.3.2) on the box x1 x x2 x xi x xi' x gamma0 x
/// k_min x varrho (linear or TSS plant).
struct AdaptiveProblemConfig {
  std::string name;
  Eigen::VectorXd c;
  bool cancel_known = true, per_component = true;
  Interval gamma0, k_min, varrho;
  Eigen::VectorXd k_max;  ///< n entries (per component) or 1
  IntervalVector x1, x2;
  std::optional<IntervalVector> xi, xi_rate;  ///< default 0
};
/// sup over the box of the gamma0 the condition asks for: an interval upper bound over the
/// final boxes and a lower bound attained at their midpoints.
struct AdaptiveSummary {
  double required_upper = 0, required_attained_lower = 0;
  bool holds_for_all_gamma0 = false;  ///< both below the box's least gamma0
};
struct AdaptiveProblem {
  std::unique_ptr<Property> property;
  std::function<AdaptiveSummary(const BnbResult&)> summary;
};
AdaptiveProblem build_adaptive_problem(const AdaptiveProblemConfig& config,
                                       const ProblemPlant& plant);

/// The storage function (3.14) of the observer-controller outside its mu-zone (property 5),
/// on the box x1_hat x x2_hat x e1 x e2 x xi (linear or TSS plant).
struct ObserverProblemConfig {
  std::string name;
  SuperTwistingParams<double> law;
  double rate = 0;  ///< the claimed rate of V' <= -rate sqrt(V)
  IntervalVector x1_hat, x2_hat, e1, e2;
  std::optional<IntervalVector> xi;  ///< default 0
};
struct ObserverSummary {
  double mu = 0;            ///< the mu-zone's radius
  double sqrt_V_upper = 0;  ///< sup of sqrt(V) over the final boxes
};
struct ObserverProblem {
  std::unique_ptr<Property> property;
  double mu = 0;
  std::function<ObserverSummary(const BnbResult&)> summary;
};
ObserverProblem build_observer_problem(const ObserverProblemConfig& config,
                                       const ProblemPlant& plant);
/// A point (x1_hat, x2_hat, e1, e2, xi; n = size / 5) read as the observer-controller's run:
/// the true state x = x_hat + e, the observer's state x_hat, the disturbance.
struct ObserverPoint {
  Eigen::VectorXd x1, x2, x1_hat, x2_hat, xi;
};
ObserverPoint observer_point(const Eigen::VectorXd& x);

/// sup of ||v|| over a box (its farthest corner).
double sup_norm(const IntervalVector& box);

}  // namespace asmc::lyapunov
