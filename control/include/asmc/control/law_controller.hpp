// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `LawController<Law>`: the one adapter that turns a double law (law.hpp) into the
/// `Controller` the simulator, the ideal mode and `check` run. It only gathers the law's
/// inputs (measurement, internal state, and f and g of the plant, each read once per call,
/// where the law says) and calls the law's member functions:
///
///   evaluate:  s = law.switching(p),            u = law.control(p, s), dz = law.rate(p, s, u)
///   sample:    s = law.sampled_switching(p, h)  (explicit Sign(sigma) if the law has none),
///              u, dz as above, z <- z + h dz, then law.project(z) if the law has one
///   ideal:     law.sigma(p), law.sigma_gradient(); u, dz for the given s
///
/// so the double controller and the law the verifier instantiates with intervals are one
/// source. The plant must outlive the controller.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "asmc/control/controller.hpp"
#include "asmc/control/law.hpp"
#include "asmc/model/plant.hpp"

namespace asmc {

/// The plant as a law reads it inside the closed loop: f and g at the point the closed loop
/// evaluated (`known`) are taken from there, anywhere else the plant is asked.
struct PlantWithKnownTerms {
  const Plant& plant;
  const PlantTerms& known;
  VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const {
    if (t == known.t && x1 == known.x1 && x2 == known.x2) return known.f;
    return plant.drift(x1, x2, t);
  }
  MatN<double> input_matrix(const VecN<double>& x1, double t) const {
    if (t == known.t && x1 == known.x1) return known.g;
    return plant.input_matrix(x1, t);
  }
};

template <class Law>
class LawController final : public Controller {
 public:
  /// Checks the law's parameters for the plant's dof (InputError naming the law and key).
  LawController(const Plant& plant, Law law) : plant_(plant), law_(std::move(law)) {
    law_.prepare(plant_.dof());
  }
  const Law& law() const { return law_; }
  std::string name() const override { return law_.name(); }
  int dof() const override { return plant_.dof(); }
  Eigen::VectorXd initial_state() const override { return law_.initial_state(); }
  std::vector<std::string> state_names() const override { return law_.state_names(); }

  /// The law's inputs at this measurement and internal state.
  LawPoint<double> point(const Measurement& m, const Eigen::VectorXd& z) const {
    const int n = plant_.dof();
    return make_law_point(law_, plant_, VecN<double>(m.x.head(n)), VecN<double>(m.x.segment(n, n)),
                          VecZ<double>(z), m.t);
  }

  void evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                Eigen::VectorXd& dz) const override {
    const LawPoint<double> p = point(m, z);
    evaluate_at(p, law_.switching(p), u, dz);
  }
  void evaluate_known(const Measurement& m, const Eigen::VectorXd& z, const PlantTerms& known,
                      Eigen::VectorXd& u, Eigen::VectorXd& dz) const override {
    const int n = plant_.dof();
    const LawPoint<double> p =
        make_law_point(law_, PlantWithKnownTerms{plant_, known}, VecN<double>(m.x.head(n)),
                       VecN<double>(m.x.segment(n, n)), VecZ<double>(z), m.t);
    evaluate_at(p, law_.switching(p), u, dz);
  }

  void sample(const Measurement& m, double h, Eigen::VectorXd& z,
              Eigen::VectorXd& u) const override {
    const LawPoint<double> p = point(m, z);
    VecN<double> s;
    if constexpr (requires { law_.sampled_switching(p, h); })
      s = law_.sampled_switching(p, h);
    else
      s = law_.switching(p);
    const VecN<double> control = law_.control(p, s);
    if (z.size() > 0) {
      VecZ<double> next = p.z + h * law_.rate(p, s, control);
      if constexpr (requires(VecZ<double> & v) { law_.project(v); }) law_.project(next);
      z = next;
    }
    u = control;
  }

  bool has_switching_form() const override { return law_.has_switching_form(); }
  std::string no_switching_form_reason() const override {
    if constexpr (requires { law_.no_switching_form_reason(); })
      return law_.no_switching_form_reason();
    else
      return Controller::no_switching_form_reason();
  }
  void switching_surfaces(const Eigen::VectorXd& x, Eigen::VectorXd& sigma,
                          Eigen::MatrixXd& gradient) const override {
    if constexpr (requires { law_.sigma_gradient(); }) {
      if (law_.has_switching_form()) {
        const int n = plant_.dof();
        LawPoint<double> p;
        p.x1 = x.head(n);
        p.x2 = x.segment(n, n);
        sigma = law_.sigma(p);
        gradient = law_.sigma_gradient();
        return;
      }
    }
    throw std::logic_error(name() + ": " + no_switching_form_reason());
  }
  void evaluate_switched(const Measurement& m, const Eigen::VectorXd& z, const Eigen::VectorXd& s,
                         Eigen::VectorXd& u, Eigen::VectorXd& dz) const override {
    if (!has_switching_form()) throw std::logic_error(name() + ": " + no_switching_form_reason());
    evaluate_at(point(m, z), s, u, dz);
  }

  std::vector<std::string> signal_names() const override { return law_.signal_names(); }
  Eigen::VectorXd signals(const Measurement& m, const Eigen::VectorXd& z) const override {
    return law_.signals(point(m, z));
  }

 private:
  void evaluate_at(const LawPoint<double>& p, const VecN<double>& s, Eigen::VectorXd& u,
                   Eigen::VectorXd& dz) const {
    const VecN<double> control = law_.control(p, s);
    dz = law_.rate(p, s, control);
    u = control;
  }
  const Plant& plant_;
  Law law_;
};

}  // namespace asmc
