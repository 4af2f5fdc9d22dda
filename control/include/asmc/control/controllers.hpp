// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Double-valued controllers (asmc::Controller): each is LawController<Law> (law_controller.hpp)
/// of one scalar-templated law, so the controller the simulator runs is the law the verifier
/// instantiates with intervals. The law's parameters are the controller's configuration.
/// Each holds a reference to the plant (the known f and g): the plant must outlive it. Every
/// adaptive, filter and observer quantity is the internal state z.
///
/// | controller                          | law (header)                                 | z |
/// |-------------------------------------|----------------------------------------------|------------|
/// | ConventionalSmcController           | ConventionalSmcLaw (2.4)/(2.6), layer
/// (conventional_smc.hpp) | - | | EquivalentAdaptiveSmcController     | EquivalentAdaptiveSmcLaw
/// (2.8), (2.17)-(2.18) (equivalent_adaptation.hpp) | k, v | | RegularizedSmcController |
/// RegularizedSmcLaw (2.23), gain (2.26) (regularized_smc.hpp) | - | | ObserverSmcController |
/// (3.10)-(3.13) (super_twisting.hpp)           | x1_hat, x2_hat | | PidController | PidLaw
/// (pid.hpp)                             | integral of e | | AdaptivePidController               |
/// AdaptivePidLaw, single-neuron PID (pid.hpp)  | integral, weights | |
/// LowpassDifferentiatorSmcController  | LowpassDifferentiatorSmcLaw (lowpass_differentiator.hpp) |
/// y_p, y_d |
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "asmc/control/controller.hpp"
#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/equivalent_adaptation.hpp"
#include "asmc/control/law_controller.hpp"
#include "asmc/control/lowpass_differentiator.hpp"
#include "asmc/control/pid.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/model/plant.hpp"

namespace asmc {

/// The configuration of each controller is its double law.
using SmcConfig = ConventionalSmcLaw;
using EquivalentAdaptiveConfig = EquivalentAdaptiveSmcLaw;
using RegularizedConfig = RegularizedSmcLaw;
using PidConfig = PidLaw;
using AdaptivePidConfig = AdaptivePidLaw;
using LowpassDifferentiatorConfig = LowpassDifferentiatorSmcLaw;

using ConventionalSmcController = LawController<ConventionalSmcLaw>;
using EquivalentAdaptiveSmcController = LawController<EquivalentAdaptiveSmcLaw>;
using RegularizedSmcController = LawController<RegularizedSmcLaw>;
using PidController = LawController<PidLaw>;
using AdaptivePidController = LawController<AdaptivePidLaw>;
using LowpassDifferentiatorSmcController = LawController<LowpassDifferentiatorSmcLaw>;

extern template class LawController<ConventionalSmcLaw>;
extern template class LawController<EquivalentAdaptiveSmcLaw>;
extern template class LawController<RegularizedSmcLaw>;
extern template class LawController<PidLaw>;
extern template class LawController<AdaptivePidLaw>;
extern template class LawController<LowpassDifferentiatorSmcLaw>;

struct ObserverSmcConfig {
  SuperTwistingParams<double> law;
  Eigen::VectorXd x1_hat0, x2_hat0;  // observer initial state (default 0)
};

class ObserverSmcController final : public Controller {
 public:
  ObserverSmcController(const Plant& plant, ObserverSmcConfig config);
  std::string name() const override { return "adaptive_smc_observer"; }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override;
  std::vector<std::string> state_names() const override;
  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override;
  /// mu of (3.17) for this controller.
  double mu_zone() const;
  /// No ideal form: the observer (3.11) switches on e1 = y - x1_hat (second-order sliding).
  std::string no_switching_form_reason() const override;

 private:
  struct Eval {
    VecN<double> x1h, x2h, e1, sigma, f, u;
    MatN<double> g;
    double lambda, kappa, k;
  };
  Eval prepare(const Measurement& m, const Eigen::VectorXd& z) const;
  const Plant& plant_;
  ObserverSmcConfig cfg_;
};

}  // namespace asmc
