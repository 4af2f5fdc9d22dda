// SPDX-License-Identifier: GPL-3.0-or-later
// Hexapod geometry (SPEC 10, semi-regular generator), validation, prebuilt instantiations
// and the run-time Plant of the hexapod.
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "asmc/common/errors.hpp"
#include "asmc/model/hexapod.hpp"

namespace asmc {

#define ASMC_HEXAPOD_INSTANTIATE(S) template class HexapodTpl<S>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_HEXAPOD_INSTANTIATE)
#undef ASMC_HEXAPOD_INSTANTIATE

HexapodGeometry HexapodGeometry::telescope() {
  // SPEC 10, micrometres: base plane z = -525000, mover plane z = -121400.
  const double base_um[6][2] = {{227600, 653800},   {-227600, 653800}, {-680000, -129700},
                                {-452300, -524000}, {452300, -524000}, {680000, -129700}};
  const double mover_um[6][2] = {{472800, 512200},   {-472800, 512200}, {-680000, 153300},
                                 {-207200, -665500}, {207200, -665500}, {680000, 153300}};
  HexapodGeometry g;
  for (int i = 0; i < 6; ++i) {
    g.base.col(i) << base_um[i][0] * 1e-6, base_um[i][1] * 1e-6, 0.0;
    g.platform.col(i) << mover_um[i][0] * 1e-6, mover_um[i][1] * 1e-6, 0.0;
  }
  g.home_position << 0.0, 0.0, (525000.0 - 121400.0) * 1e-6;
  return g;
}

double HexapodGeometry::characteristic_length() const {
  double s = 0;
  for (int i = 0; i < 6; ++i) s += platform.col(i).norm();
  return s / 6.0;
}

void HexapodGeometry::validate(const std::string& where) const {
  if (!base.allFinite() || !platform.allFinite() || !home_position.allFinite())
    throw InputError(where, "hexapod joint coordinates must be finite");
  const double scale = std::max(base.cwiseAbs().maxCoeff(), platform.cwiseAbs().maxCoeff());
  if (!(scale > 0)) throw InputError(where, "hexapod joints are all at the origin");
  const double tol = 1e-9 * scale;
  const double L = characteristic_length();
  if (!(L > tol)) throw InputError(where, "platform joints all at the platform origin");
  Eigen::Matrix<double, 6, 6> lines;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d B = home_position + platform.col(i);
    const Eigen::Vector3d d = B - base.col(i);
    const double l = d.norm();
    if (l <= tol) {
      std::ostringstream m;
      m << "leg " << i + 1 << " has zero length at the home pose";
      throw InputError(where, m.str());
    }
    const Eigen::Vector3d n = d / l;
    lines.block<1, 3>(i, 0) = n.transpose();
    lines.block<1, 3>(i, 3) = (B.cross(n) / L).transpose();
  }
  if (allow_singular_home) return;
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(lines);
  const auto s = svd.singularValues();
  if (!(s(5) > 1e-9 * s(0))) {
    std::ostringstream m;
    m << "the legs' line matrix is singular at the home pose (smallest/largest singular value "
      << s(5) / s(0)
      << "): degenerate joint geometry (set allow_singular_home = true to proceed; `asmc "
         "singularity` analyses such designs)";
    throw InputError(where, m.str());
  }
}

HexapodGeometry make_semi_regular_hexapod(const SemiRegularHexapod& p, const std::string& where,
                                          bool allow_singular_home) {
  const double pi = std::numbers::pi;
  auto positive = [&](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0)) throw InputError(where + "." + key, "must be positive");
  };
  positive(p.base_radius, "base_radius");
  positive(p.platform_radius, "platform_radius");
  positive(p.height, "height");
  auto half = [&](double v, const char* key) {
    if (!(std::isfinite(v) && v >= 0 && v < pi / 3))
      throw InputError(where + "." + key, "must lie in [0, pi/3) radians (0: a 3-3 design)");
  };
  half(p.base_half_angle, "base_half_angle");
  half(p.platform_half_angle, "platform_half_angle");
  HexapodGeometry g;
  for (int k = 0; k < 3; ++k) {
    const double c = pi / 2 + k * 2 * pi / 3;
    const double a[2] = {c - p.base_half_angle, c + p.base_half_angle};
    const double b[2] = {c - pi / 3 + p.platform_half_angle, c + pi / 3 - p.platform_half_angle};
    for (int j = 0; j < 2; ++j) {
      g.base.col(2 * k + j) << p.base_radius * std::cos(a[j]), p.base_radius * std::sin(a[j]), 0;
      g.platform.col(2 * k + j) << p.platform_radius * std::cos(b[j]),
          p.platform_radius * std::sin(b[j]), 0;
    }
  }
  g.home_position << 0, 0, p.height;
  g.allow_singular_home = allow_singular_home;
  g.validate(where);
  return g;
}

HexapodOrientation parse_hexapod_orientation(const std::string& name, const std::string& where) {
  if (name == "euler_zxz") return HexapodOrientation::EulerZXZ;
  if (name == "tait_bryan_xyz") return HexapodOrientation::TaitBryanXYZ;
  throw InputError(
      where, "unknown orientation '" + name + "' (expected \"euler_zxz\" or \"tait_bryan_xyz\")");
}

std::string to_string(HexapodOrientation o) {
  return o == HexapodOrientation::EulerZXZ ? "euler_zxz" : "tait_bryan_xyz";
}

void HexapodParameters::validate(const std::string& where) const {
  if (!(std::isfinite(mass) && mass > 0)) throw InputError(where + ".mass", "must be positive");
  if (!inertia.allFinite() || !(inertia.minCoeff() > 0))
    throw InputError(where + ".inertia", "principal moments must be positive");
  for (int k = 0; k < 3; ++k)
    if (inertia(k) > inertia((k + 1) % 3) + inertia((k + 2) % 3))
      throw InputError(where + ".inertia",
                       "principal moments violate the triangle inequality (no rigid body)");
  if (!gravity.allFinite()) throw InputError(where + ".gravity", "must be finite");
  geometry.validate(where + ".geometry");
  if (leg_stroke) leg_stroke->validate(where);
}

void LegStroke::validate(const std::string& where) const {
  if (!(std::isfinite(min_length) && min_length > 0))
    throw InputError(where + ".leg_length_min", "must be a positive length [m]");
  if (!(std::isfinite(max_length) && max_length > 0))
    throw InputError(where + ".leg_length_max", "must be a positive length [m]");
  if (!(min_length < max_length))
    throw InputError(where + ".leg_length_min",
                     "must be below leg_length_max (" + std::to_string(max_length) + " m)");
}

double LegStroke::excess(double length) const {
  return std::max({length - max_length, min_length - length, 0.0});
}

Eigen::Matrix<double, 6, 1> home_leg_lengths(const HexapodGeometry& g) {
  Eigen::Matrix<double, 6, 1> l;
  for (int i = 0; i < 6; ++i) l(i) = (g.home_position + g.platform.col(i) - g.base.col(i)).norm();
  return l;
}

LegStroke default_leg_stroke(const HexapodGeometry& g, double travel) {
  const Eigen::Matrix<double, 6, 1> l = home_leg_lengths(g);
  return {l.minCoeff() - travel, l.maxCoeff() + travel};
}

namespace {

class HexapodPlant final : public Plant {
 public:
  explicit HexapodPlant(const HexapodParameters& p) : model_(p) {}
  int dof() const override { return 6; }
  VecN<double> drift(const VecN<double>& x1, const VecN<double>& x2, double t) const override {
    return model_.drift(x1, x2, t);
  }
  MatN<double> input_matrix(const VecN<double>& x1, double t) const override {
    return model_.input_matrix(x1, t);
  }
  void affine_terms(const VecN<double>& x1, const VecN<double>& x2, double t, VecN<double>& f,
                    MatN<double>& g) const override {
    model_.affine_terms(x1, x2, t, f, g);
  }
  std::vector<std::string> coordinate_names() const override {
    return {"X", "Y", "Z", "phi1", "phi2", "phi3"};
  }
  bool has_invariant() const override { return true; }
  double invariant(const VecN<double>& x1, const VecN<double>& x2) const override {
    return model_.energy(x1, x2);
  }

 private:
  Hexapod model_;
};

}  // namespace

std::unique_ptr<Plant> make_hexapod_plant(const HexapodParameters& p, const std::string& where) {
  p.validate(where);
  return std::make_unique<HexapodPlant>(p);
}

}  // namespace asmc
