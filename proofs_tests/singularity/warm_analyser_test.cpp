// SPDX-License-Identifier: GPL-3.0-or-later
// The map's warm-started sigma_min / sigma_max (WarmAnalyser) against Eigen's JacobiSVD:
// random walks of nearby poses (a map row) and random jumps, 1e-9 relative.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include "asmc/singularity/analyser.hpp"

namespace sg = asmc::singularity;

namespace {

struct Svd {
  double det, s_min, s_max;
};

Svd reference(const asmc::Hexapod& h, const asmc::VecN<double>& q, double L) {
  const Eigen::MatrixXd W = sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
  return {W.determinant(), svd.singularValues()(5), svd.singularValues()(0)};
}

double unit(int k) {
  return k / 1000.0;
}

}  // namespace

TEST_CASE("SPEC 5: warm-started sigma_min and sigma_max equal JacobiSVD to 1e-9 relative",
          "[singularity][map]") {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  rc::prop("random walks and jumps of poses near the telescope workspace", [&] {
    sg::WarmAnalyser warm;
    asmc::VecN<double> q(6);
    q << unit(*rc::gen::inRange(-200, 200)), unit(*rc::gen::inRange(-200, 200)),
        0.4036 + unit(*rc::gen::inRange(-150, 150)), unit(*rc::gen::inRange(-700, 700)),
        unit(*rc::gen::inRange(-700, 700)), unit(*rc::gen::inRange(-1500, 1500));
    const int steps = *rc::gen::inRange(1, 60);
    const bool jumps = *rc::gen::arbitrary<bool>();
    for (int k = 0; k < steps; ++k) {
      asmc::VecN<double> d(6);
      for (int c = 0; c < 6; ++c) d(c) = unit(*rc::gen::inRange(-10, 10)) * (jumps ? 30 : 1);
      q += d;
      const Svd ref = reference(h, q, L);
      RC_PRE(ref.s_min > 1e-6 * ref.s_max);  // away from the locus (eigen-solver accuracy)
      const auto a = warm(h, q, L);
      RC_ASSERT(std::abs(a.sigma_min - ref.s_min) <= 1e-9 * ref.s_min);
      RC_ASSERT(std::abs(a.sigma_max - ref.s_max) <= 1e-9 * ref.s_max);
      RC_ASSERT(std::abs(a.det - ref.det) <= 1e-12 * std::max(1.0, std::abs(ref.det)));
    }
  });
}

TEST_CASE("SPEC 5: along a map row the warm start rarely needs the full solver",
          "[singularity][map]") {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  sg::WarmAnalyser warm;
  asmc::VecN<double> q(6);
  q << 0, 0, 0.4036, 0, 0, 0.349066;
  for (int i = 0; i < 400; ++i) {
    q(0) = -0.3 + 0.6 * i / 399.0;
    (void)warm(h, q, L);
  }
  CHECK(warm.fallbacks() <= 8);  // the cold start at most, and a few hard poses
}
