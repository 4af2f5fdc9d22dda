// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `Plant`: the double-valued, type-erased view of any SecondOrderAffinePlant, used where
/// the plant is chosen at run time (scenario files, the simulator, controllers that need
/// the known parts f and g). The model itself stays a template (affine_plant.hpp); this is
/// only its double instantiation behind a virtual interface.
#include <memory>
#include <string>
#include <vector>

#include "asmc/model/affine_plant.hpp"

namespace asmc {

class Plant {
 public:
  virtual ~Plant() = default;
  virtual int dof() const = 0;
  /// f(x, t) of (2.1).
  virtual VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const = 0;
  /// g(x1, t) of (2.1).
  virtual MatN<double> input_matrix(const VecN<double>& x1, double t) const = 0;
  /// f and g at one point, what they share (the TSS's sines and cosines, the hexapod's
  /// geometry) computed once: the closed loop's right-hand side calls this once per call
  /// (sim/, issue 17). Must equal drift() and input_matrix() bit for bit.
  virtual void affine_terms(const VecN<double>& x1, const VecN<double>& x2, double t,
                            VecN<double>& f, MatN<double>& g) const {
    f = drift(x1, x2, t);
    g = input_matrix(x1, t);
  }
  /// Names of x1 components (x2 names are "d" + name), for CSV headers.
  virtual std::vector<std::string> coordinate_names() const = 0;
  /// A conserved quantity of the free, undisturbed motion, if the plant has one.
  virtual bool has_invariant() const { return false; }
  virtual double invariant(const VecN<double>&, const VecN<double>&) const { return 0.0; }
};

/// Wraps a double-scalar model satisfying SecondOrderAffinePlant.
template <SecondOrderAffinePlant Model>
class PlantAdapter final : public Plant {
 public:
  PlantAdapter(Model model, std::vector<std::string> names)
      : model_(std::move(model)), names_(std::move(names)) {}
  int dof() const override { return model_.dof(); }
  VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const override {
    return model_.drift(x1, x2, t);
  }
  MatN<double> input_matrix(const VecN<double>& x1, double t) const override {
    return model_.input_matrix(x1, t);
  }
  void affine_terms(const VecN<double>& x1, const VecN<double>& x2, double t, VecN<double>& f,
                    MatN<double>& g) const override {
    if constexpr (requires { model_.affine_terms(x1, x2, t, f, g); })
      model_.affine_terms(x1, x2, t, f, g);
    else
      Plant::affine_terms(x1, x2, t, f, g);
  }
  std::vector<std::string> coordinate_names() const override { return names_; }
  const Model& model() const { return model_; }

 private:
  Model model_;
  std::vector<std::string> names_;
};

}  // namespace asmc
