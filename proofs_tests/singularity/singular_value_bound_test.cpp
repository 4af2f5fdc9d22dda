// SPDX-License-Identifier: GPL-3.0-or-later
// Interval enclosures of the smallest singular value (singularity/singular_value_bound.hpp):
// sound for random interval matrices, positive and below the sampled minimum over a
// singular-free pose box of the telescope hexapod (W and G of (4.9)), 0 on a box crossing a
// mechanism singular pose.
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/plucker.hpp"
#include "asmc/singularity/singular_value_bound.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::Hexapod;
using asmc::HexapodParameters;
using asmc::Interval;
using asmc::IntervalVector;
using asmc::MatN;
using asmc::VecN;
namespace sg = asmc::singularity;

double sigma_min(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues().minCoeff();
}

/// How many of 200 members sample(k) of an interval matrix (k = 0, 1: two corners) have a
/// sigma_min outside s; the double SVD is accurate to ~n eps ||M||: that much slack, no more.
template <class Sample>
int misses_outside(const Interval& s, Sample&& sample) {
  int misses = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::MatrixXd M = sample(k);
    const double v = sigma_min(M);
    const double slack = 64 * static_cast<double>(M.rows()) * 2.3e-16 * (M.norm() + 1);
    misses += v < s.lower() - slack || v > s.upper() + slack;
  }
  return misses;
}

IntervalVector pose_box(const VecN<double>& centre, const VecN<double>& half) {
  IntervalVector b(6);
  for (int k = 0; k < 6; ++k) b(k) = Interval(centre(k) - half(k), centre(k) + half(k));
  return b;
}

/// Dense samples of a pose box: its 64 corners and `count` uniform points (fixed seed).
std::vector<VecN<double>> samples(const IntervalVector& b, int count) {
  std::vector<VecN<double>> out;
  std::mt19937_64 gen(20261215);
  for (int s = 0; s < 64 + count; ++s) {
    VecN<double> q(6);
    for (int k = 0; k < 6; ++k)
      q(k) = s < 64 ? ((s >> k) & 1 ? b(k).upper() : b(k).lower())
                    : std::uniform_real_distribution<double>(b(k).lower(), b(k).upper())(gen);
    out.push_back(q);
  }
  return out;
}

VecN<double> pose(double x, double y, double z, double a, double b, double c) {
  VecN<double> q(6);
  q << x, y, z, a, b, c;
  return q;
}

}  // namespace

TEST_CASE("(2.25) sigma_min enclosure of interval matrices: every member's sigma_min inside",
          "[eq2.25][interval][singularity]") {
  rc::prop("no member of a random interval matrix falls outside", [] {
    const int n = *rc::gen::inRange(1, 7);
    const Eigen::VectorXd mid = *asmc_test::vector_in(n * n, -2.0, 2.0);
    const double radius = *asmc_test::in_range(0.0, 0.05);
    const Eigen::VectorXd frac = *asmc_test::vector_in(n * n, 0.0, 1.0);
    MatN<Interval> A(n, n);
    for (int i = 0; i < n * n; ++i)
      A(i) = Interval(mid(i) - radius * frac(i), mid(i) + radius * frac(i));
    const Interval s = sg::enclose_smallest_singular_value(A);
    RC_ASSERT(s.lower() >= 0.0);
    std::mt19937_64 gen(*rc::gen::arbitrary<std::uint32_t>());
    RC_ASSERT(misses_outside(s, [&](int k) {
                Eigen::MatrixXd M(n, n);
                for (int i = 0; i < n * n; ++i)
                  M(i) = k < 2 ? (k == 0 ? A(i).lower() : A(i).upper())
                               : std::uniform_real_distribution<double>(A(i).lower(),
                                                                        A(i).upper())(gen);
                return M;
              }) == 0);
  });
}

TEST_CASE("(2.25) mean-value sigma_min enclosure: every member's sigma_min inside",
          "[eq2.25][interval][singularity]") {
  // A(q) = A0 + sum_k q_k A_k + q_k^2 Q_k over a box of q around c: the slopes over the box
  // are A_k + (q_k + c_k) Q_k (exact for a quadratic), offsets q_k - c_k
  rc::prop("no A(q), q in the box, falls outside", [] {
    const int n = *rc::gen::inRange(1, 7), m = *rc::gen::inRange(1, 4);
    const Eigen::VectorXd a0 = *asmc_test::vector_in(n * n, -2.0, 2.0);
    std::vector<Eigen::MatrixXd> Ak, Qk;
    for (int k = 0; k < m; ++k) {
      const Eigen::VectorXd a = *asmc_test::vector_in(n * n, -1.0, 1.0);
      const Eigen::VectorXd b = *asmc_test::vector_in(n * n, -1.0, 1.0);
      Ak.push_back(Eigen::Map<const Eigen::MatrixXd>(a.data(), n, n));
      Qk.push_back(Eigen::Map<const Eigen::MatrixXd>(b.data(), n, n));
    }
    const Eigen::VectorXd c = *asmc_test::vector_in(m, -1.0, 1.0);
    const Eigen::VectorXd r = *asmc_test::vector_in(m, 0.0, 0.05);
    const auto value = [&](const Eigen::VectorXd& q) {
      Eigen::MatrixXd A = Eigen::Map<const Eigen::MatrixXd>(a0.data(), n, n);
      for (int k = 0; k < m; ++k) A += q(k) * Ak[k] + q(k) * q(k) * Qk[k];
      return A;
    };
    MatN<Interval> at_c = value(c).cast<Interval>();  // entries rounded: widen by an ulp
    for (int i = 0; i < n * n; ++i)
      at_c(i) =
          Interval(std::nextafter(at_c(i).lower(), -1e300), std::nextafter(at_c(i).upper(), 1e300));
    std::vector<MatN<Interval>> slopes;
    IntervalVector off(m);
    for (int k = 0; k < m; ++k) {
      const Interval qk(c(k) - r(k), c(k) + r(k));
      off(k) = qk - Interval(c(k));
      slopes.push_back(MatN<Interval>(Ak[k].cast<Interval>()) +
                       MatN<Interval>(Qk[k].cast<Interval>()) * (qk + Interval(c(k))));
    }
    const Interval s = sg::enclose_smallest_singular_value(at_c, slopes, off);
    RC_ASSERT(s.lower() >= 0.0);
    std::mt19937_64 gen(*rc::gen::arbitrary<std::uint32_t>());
    RC_ASSERT(misses_outside(s, [&](int t) {
                Eigen::VectorXd q(m);
                for (int k = 0; k < m; ++k)
                  q(k) =
                      t < 2 ? c(k) + (t == 0 ? -r(k) : r(k))
                            : std::uniform_real_distribution<double>(c(k) - r(k), c(k) + r(k))(gen);
                return value(q);
              }) == 0);
  });
}

TEST_CASE("(4.9) sigma_min of W and G over random hexapod pose boxes: every pose inside",
          "[eq4.9][interval][singularity]") {
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  rc::prop("every sampled pose's sigma_min lies in each form's enclosure", [&] {
    const Eigen::VectorXd dc = *asmc_test::vector_in(6, -1.0, 1.0);
    const Eigen::VectorXd fr = *asmc_test::vector_in(6, 0.0, 1.0);
    VecN<double> centre = pose(0.03 * dc(0), 0.03 * dc(1), 0.4036 + 0.03 * dc(2), 0.05 * dc(3),
                               0.05 * dc(4), 0.05 * dc(5));
    VecN<double> half =
        pose(0.02 * fr(0), 0.02 * fr(1), 0.02 * fr(2), 0.05 * fr(3), 0.05 * fr(4), 0.05 * fr(5));
    const IntervalVector box = pose_box(centre, half);
    std::mt19937_64 gen(*rc::gen::arbitrary<std::uint32_t>());
    for (const auto form :
         {sg::PoseEnclosure::Natural, sg::PoseEnclosure::MeanValue, sg::PoseEnclosure::Best}) {
      const Interval w = sg::enclose_line_matrix_sigma_min(h, box, L, form);
      const Interval g = sg::enclose_input_matrix_sigma_min(h, box, form);
      for (int t = 0; t < 40; ++t) {
        VecN<double> q(6);
        for (int k = 0; k < 6; ++k)
          q(k) = t < 2
                     ? (t == 0 ? box(k).lower() : box(k).upper())
                     : std::uniform_real_distribution<double>(box(k).lower(), box(k).upper())(gen);
        const double sw =
            sigma_min(sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L));
        const double sgm = sigma_min(h.input_matrix(q, 0.0));
        RC_ASSERT(w.lower() <= sw * (1 + 1e-12));
        RC_ASSERT(sw <= w.upper() * (1 + 1e-12));
        RC_ASSERT(g.lower() <= sgm * (1 + 1e-12));
        RC_ASSERT(sgm <= g.upper() * (1 + 1e-12));
      }
    }
  });
}

TEST_CASE(
    "(4.9) telescope hexapod: a singular-free pose box has a positive sigma_min bound "
    "below the sampled minimum, for W and for G",
    "[eq4.9][appC][singularity]") {
  const HexapodParameters p;  // Tait-Bryan orientation, regular at home
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  const IntervalVector box =
      pose_box(pose(0, 0, 0.4036, 0, 0, 0), pose(0.01, 0.01, 0.01, 0.01, 0.01, 0.02));
  const Interval w = sg::enclose_line_matrix_sigma_min(h, box, L);
  // G = M^-1 L^T is wider over a box (E^-1, 1/m, 1/J): also on a 10x smaller box
  const IntervalVector gbox =
      pose_box(pose(0, 0, 0.4036, 0, 0, 0), pose(1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 2e-3));
  const Interval g = sg::enclose_input_matrix_sigma_min(h, gbox);
  // before/after on `box` itself (docs/verification.md): the natural extension gives G no
  // positive bound; the mean-value form with the preconditioned Cholesky and the product
  // bound sigma_min(L) / sigma_max(M) does
  const Interval w_nat = sg::enclose_line_matrix_sigma_min(h, box, L, sg::PoseEnclosure::Natural);
  const Interval g_nat = sg::enclose_input_matrix_sigma_min(h, box, sg::PoseEnclosure::Natural);
  const Interval g_box = sg::enclose_input_matrix_sigma_min(h, box);
  INFO("+-10 mm: W natural [" << w_nat.lower() << ", " << w_nat.upper() << "] best [" << w.lower()
                              << ", " << w.upper() << "]; G natural [" << g_nat.lower() << ", "
                              << g_nat.upper() << "] best [" << g_box.lower() << ", "
                              << g_box.upper() << "]");
  CHECK(g_nat.lower() == 0.0);
  CHECK(g_box.lower() > 0.5 * 0.00378);  // sampled minimum 0.00378
  CHECK(w.lower() > w_nat.lower());
  double w_min = 1e300, g_min = 1e300, w_max = 0, g_max = 0;
  for (const auto& q : samples(box, 4000)) {
    const double sw = sigma_min(sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L));
    w_min = std::min(w_min, sw), w_max = std::max(w_max, sw);
  }
  for (const auto& q : samples(gbox, 4000)) {
    const double sgm = sigma_min(h.input_matrix(q, 0.0));
    g_min = std::min(g_min, sgm), g_max = std::max(g_max, sgm);
  }
  for (const auto& q : samples(box, 4000)) {
    const double sgm = sigma_min(h.input_matrix(q, 0.0));
    CHECK(g_box.lower() <= sgm);
    CHECK(sgm <= g_box.upper());
  }
  INFO("W: [" << w.lower() << ", " << w.upper() << "] sampled [" << w_min << ", " << w_max
              << "]; G: [" << g.lower() << ", " << g.upper() << "] sampled [" << g_min << ", "
              << g_max << "]");
  CHECK(w.lower() > 0.0);
  CHECK(g.lower() > 0.0);
  CHECK(w.lower() <= w_min);
  CHECK(g.lower() <= g_min);
  CHECK(w_max <= w.upper());
  CHECK(g_max <= g.upper());
  // not vacuous: within a factor 2 of the sampled minimum on a box this small
  CHECK(w.lower() > 0.5 * w_min);
  CHECK(g.lower() > 0.5 * g_min);
}

TEST_CASE("(4.9) a pose box crossing a mechanism singular pose is not certified",
          "[eq4.9][appC][singularity]") {
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  // the singular roll at Y = 0 (study 5.2.1.m): located by the analyser's root finder
  const VecN<double> start = pose(0, 0, 0.4036, 0.55, 0, 0);
  const double t = sg::distance_to_singularity(h, start, pose(0, 0, 0, 1, 0, 0), L, 0.3);
  REQUIRE(t > 0.0);
  const VecN<double> singular = start + t * pose(0, 0, 0, 1, 0, 0);
  REQUIRE(sg::analyse_pose(h, singular, L).mechanism_singular);
  const IntervalVector box = pose_box(singular, pose(1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3));
  CHECK(sg::enclose_line_matrix_sigma_min(h, box, L).lower() == 0.0);
  CHECK(sg::enclose_input_matrix_sigma_min(h, box).lower() == 0.0);
  // and a box of the same size 0.1 rad away is certified
  const IntervalVector away = pose_box(VecN<double>(singular - pose(0, 0, 0, 0.1, 0, 0)),
                                       pose(1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3));
  CHECK(sg::enclose_input_matrix_sigma_min(h, away).lower() > 0.0);
}
