// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/controller.hpp"

#include <stdexcept>

namespace asmc {

void Controller::switching_surfaces(const Eigen::VectorXd&, Eigen::VectorXd&,
                                    Eigen::MatrixXd&) const {
  throw std::logic_error(name() + ": no Sign(sigma) switching form");
}

void Controller::evaluate_switched(const Measurement&, const Eigen::VectorXd&,
                                   const Eigen::VectorXd&, Eigen::VectorXd&,
                                   Eigen::VectorXd&) const {
  throw std::logic_error(name() + ": no Sign(sigma) switching form");
}

std::string Controller::no_switching_form_reason() const {
  return "its discontinuities are not Sign(sigma) of the plant state alone (or it has none)";
}

}  // namespace asmc
