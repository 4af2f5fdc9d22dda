// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// make_tss_plant: the double TSS behind the run-time Plant interface.
#include "asmc/model/tss.hpp"

namespace asmc {
namespace {

class TssPlant final : public Plant {
 public:
  explicit TssPlant(const Tss& tss) : tss_(tss) {}
  int dof() const override { return tss_.dof(); }
  VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const override {
    return tss_.drift(x1, x2, t);
  }
  MatN<double> input_matrix(const VecN<double>& x1, double t) const override {
    return tss_.input_matrix(x1, t);
  }
  void affine_terms(const VecN<double>& x1, const VecN<double>& x2, double t, VecN<double>& f,
                    MatN<double>& g) const override {
    tss_.affine_terms(x1, x2, t, f, g);
  }
  std::vector<std::string> coordinate_names() const override { return {"alpha", "beta"}; }
  bool has_invariant() const override { return true; }
  double invariant(const VecN<double>& x1, const VecN<double>& x2) const override {
    return tss_.jacobi_integral(Tss::Vec2(x1(0), x1(1)), Tss::Vec2(x2(0), x2(1)));
  }

 private:
  Tss tss_;
};

}  // namespace

std::unique_ptr<Plant> make_tss_plant(const Tss& tss) {
  return std::make_unique<TssPlant>(tss);
}

}  // namespace asmc
