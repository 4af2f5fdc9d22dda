// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/controller.hpp"

#include <stdexcept>

namespace asmc {

void Controller::switching_surfaces(const Eigen::VectorXd&, Eigen::VectorXd&,
                                    Eigen::MatrixXd&) const {
  throw std::logic_error(name() + ": no Sign(sigma) switching form");
}

Eigen::VectorXd Controller::switched_control(const Measurement&, const Eigen::VectorXd&) const {
  throw std::logic_error(name() + ": no Sign(sigma) switching form");
}

}  // namespace asmc
