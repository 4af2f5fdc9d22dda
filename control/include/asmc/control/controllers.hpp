// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Double-valued controllers (asmc::Controller): each is LawController<Law> (law_controller.hpp)
/// of one scalar-templated law, so the controller the simulator runs is the law the verifier
/// instantiates with intervals. The law's parameters are the controller's configuration.
/// Each holds a reference to the plant (the known f and g): the plant must outlive it. Every
/// adaptive, filter and observer quantity is the internal state z.
///
/// Controller (law, header; internal state z):
///  - ConventionalSmcController: ConventionalSmcLaw (2.4)/(2.6), boundary layer
///    (conventional_smc.hpp); z empty.
///  - EquivalentAdaptiveSmcController: EquivalentAdaptiveSmcLaw (2.8), (2.17)-(2.18)
///    (equivalent_adaptation.hpp); z = (k, v).
///  - RegularizedSmcController: RegularizedSmcLaw (2.23), gain (2.26) (regularized_smc.hpp).
///  - ObserverSmcController: ObserverSmcLaw (3.10)-(3.13) (super_twisting.hpp);
///    z = (x1_hat, x2_hat).
///  - PidController, AdaptivePidController: PidLaw, AdaptivePidLaw (single-neuron PID)
///    (pid.hpp); z = integral of e (and the weights).
///  - LowpassDifferentiatorSmcController: LowpassDifferentiatorSmcLaw
///    (lowpass_differentiator.hpp); z = (y_p, y_d).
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
using ObserverSmcConfig = ObserverSmcLaw;

using ConventionalSmcController = LawController<ConventionalSmcLaw>;
using EquivalentAdaptiveSmcController = LawController<EquivalentAdaptiveSmcLaw>;
using RegularizedSmcController = LawController<RegularizedSmcLaw>;
using PidController = LawController<PidLaw>;
using AdaptivePidController = LawController<AdaptivePidLaw>;
using LowpassDifferentiatorSmcController = LawController<LowpassDifferentiatorSmcLaw>;
using ObserverSmcController = LawController<ObserverSmcLaw>;

extern template class LawController<ConventionalSmcLaw>;
extern template class LawController<EquivalentAdaptiveSmcLaw>;
extern template class LawController<RegularizedSmcLaw>;
extern template class LawController<PidLaw>;
extern template class LawController<AdaptivePidLaw>;
extern template class LawController<LowpassDifferentiatorSmcLaw>;
extern template class LawController<ObserverSmcLaw>;

}  // namespace asmc
