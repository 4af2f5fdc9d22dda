// SPDX-License-Identifier: GPL-3.0-or-later
// extreme_eigenvalues (the map kernel's lambda_min, lambda_max of W^T W) against Eigen's full
// symmetric solver, on random spectra with and without clustered or repeated extremes.
#include "asmc/singularity/extreme_eigenvalues.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/map.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace sg = asmc::singularity;
using Mat6 = sg::Mat6<double>;

/// An orthogonal matrix: the Q of the QR of a random matrix.
Mat6 orthogonal(const Eigen::VectorXd& entries) {
  return Eigen::HouseholderQR<Mat6>(Eigen::Map<const Mat6>(entries.data())).householderQ();
}

/// Q diag(lambda) Q^T.
Mat6 with_spectrum(const Eigen::VectorXd& lambda, const Eigen::VectorXd& entries) {
  const Mat6 Q = orthogonal(entries);
  return Q * lambda.asDiagonal() * Q.transpose();
}

/// A certified answer is Eigen's within the margin plus the rounding of G's similarity
/// transforms (a few eps |G|).
void check_certified(const Mat6& G, const sg::ExtremeEigenvalues& e) {
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(G, Eigen::EigenvaluesOnly);
  const double slack = e.margin + 1e-14 * G.norm();
  RC_ASSERT(std::abs(e.min - eig.eigenvalues()(0)) <= slack);
  RC_ASSERT(std::abs(e.max - eig.eigenvalues()(5)) <= slack);
}

}  // namespace

TEST_CASE("SPEC 5: extreme eigenvalues equal Eigen's on random spectra, certified",
          "[singularity][fast]") {
  rc::prop("six eigenvalues in [0.01, 5]", [] {
    const Eigen::VectorXd lambda = *asmc_test::vector_in(6, 0.01, 5);
    const Mat6 G = with_spectrum(lambda, *asmc_test::vector_in(36, -1, 1));
    const auto e = sg::extreme_eigenvalues(G);
    if (e.certified) check_certified(G, e);
    // a failure to certify is allowed only next to a close second eigenvalue
    Eigen::VectorXd s = lambda;
    std::sort(s.data(), s.data() + 6);
    if (s(1) - s(0) > 1e-3 * s(5) && s(5) - s(4) > 1e-3 * s(5)) RC_ASSERT(e.certified);
  });
}

TEST_CASE("SPEC 5: extreme eigenvalues with clustered or repeated extremes are right or refused",
          "[singularity][fast]") {
  rc::prop("lambda_k = lambda_1 (1 + (k - 1) delta) for k up to 5, delta from 0 to 1e-3", [] {
    Eigen::VectorXd lambda = *asmc_test::vector_in(6, 0.5, 5);
    const int exponent = *rc::gen::inRange(3, 17);  // 16: 1 + 1e-16 rounds to 1, a double root
    const int cluster = *rc::gen::inRange(2, 6);
    for (int k = 0; k < cluster; ++k) lambda(k) = 0.2 * (1 + k * std::pow(10.0, -exponent));
    // W = U diag(sqrt(lambda)) V^T, so W^T W = V diag(lambda) V^T
    const Mat6 W = orthogonal(*asmc_test::vector_in(36, -1, 1)) * lambda.cwiseSqrt().asDiagonal() *
                   orthogonal(*asmc_test::vector_in(36, -1, 1)).transpose();
    const Mat6 G = W.transpose() * W;
    const auto e = sg::extreme_eigenvalues(G);
    RC_TAG(e.certified ? "certified" : "refused");
    if (e.certified) check_certified(G, e);
    // the kernel answers either way (Eigen's QR when refused), as JacobiSVD of W does
    sg::FastWorkspace ws;
    const auto fast = sg::analyse_fast_lines(W, ws);
    RC_ASSERT(ws.qr_solves == (e.certified ? 0 : 1));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(W)};
    RC_ASSERT(std::abs(fast.sigma_min - svd.singularValues()(5)) <= 1e-9 * fast.sigma_min);
    RC_ASSERT(std::abs(fast.sigma_max - svd.singularValues()(0)) <= 1e-9 * fast.sigma_max);
  });
}

TEST_CASE("SPEC 5: extreme eigenvalues of a diagonal matrix are its extreme entries",
          "[singularity][fast]") {
  Mat6 G = Mat6::Zero();
  G.diagonal() << 3, 1.5, 4, 0.25, 2, 1;
  const auto e = sg::extreme_eigenvalues(G);
  CHECK(e.certified);
  CHECK(e.min == 0.25);
  CHECK(e.max == 4);
}

TEST_CASE("SPEC 5: extreme eigenvalues of a matrix with a NaN are not certified",
          "[singularity][fast]") {
  Mat6 G = Mat6::Identity();
  G(2, 3) = G(3, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(sg::extreme_eigenvalues(G).certified);
}

namespace {

/// visit(slice, G) for the Gram matrix W^T W of the telescope hexapod's line matrix at each
/// of n x n poses of two map slices (0: X-Y, 1: roll-yaw; +-0.3 about Z = 0.4036, yaw 0.35).
template <class Visit>
void for_each_slice_gram(int n, Visit&& visit) {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  const std::array<std::array<int, 2>, 2> slices{{{0, 1}, {3, 5}}};
  for (int slice = 0; slice < 2; ++slice) {
    const auto& axes = slices[static_cast<std::size_t>(slice)];
    asmc::VecN<double> q = asmc::VecN<double>::Zero(6);
    q(2) = 0.4036;
    q(5) = 0.35;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        q(axes[0]) = -0.3 + 0.6 * i / (n - 1);
        q(axes[1]) = -0.3 + 0.6 * j / (n - 1);
        const Mat6 W = sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L);
        visit(slice, Mat6(W.transpose() * W));
      }
  }
}

}  // namespace

TEST_CASE("SPEC 5: the map kernel certifies its extremes on almost every pose",
          "[singularity][fast]") {
  // the telescope hexapod is nearly 3-fold symmetric, so lambda_1 ~ lambda_2 on much of the
  // workspace: the Laguerre start keeps Halley's iteration on the smallest one
  std::array<long, 2> refused{0, 0}, poses{0, 0};
  for_each_slice_gram(60, [&](int slice, const Mat6& G) {
    refused[static_cast<std::size_t>(slice)] += !sg::extreme_eigenvalues(G).certified;
    ++poses[static_cast<std::size_t>(slice)];
  });
  for (std::size_t slice = 0; slice < 2; ++slice) {
    INFO("slice " << slice << ": " << refused[slice] << " of " << poses[slice]);
    CHECK(refused[slice] <= poses[slice] / 100);
  }
}

namespace {

/// The same double, bit for bit (two NaNs of either sign count as the same).
bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// extreme_eigenvalues (Halley's steps side by side) against Boost's halley_iterate per extreme.
bool same_as_boost(const Mat6& G) {
  const auto e = sg::extreme_eigenvalues(G), b = sg::extreme_eigenvalues_by_boost(G);
  return same_bits(e.min, b.min) && same_bits(e.max, b.max) && same_bits(e.margin, b.margin) &&
         e.certified == b.certified;
}

}  // namespace

TEST_CASE("SPEC 5: the side-by-side Halley steps give Boost's doubles", "[singularity][fast]") {
  rc::prop("random spectra, clustered extremes, scaled", [] {
    Eigen::VectorXd lambda = *asmc_test::vector_in(6, 0.01, 5);
    const int exponent = *rc::gen::inRange(1, 17);
    const int cluster = *rc::gen::inRange(1, 6);
    for (int k = 0; k < cluster; ++k) lambda(k) = 0.2 * (1 + k * std::pow(10.0, -exponent));
    if (*rc::gen::arbitrary<bool>()) lambda(5) = lambda(4) * (1 + std::pow(10.0, -exponent));
    const double scale = std::pow(10.0, *rc::gen::inRange(-8, 9));
    const Mat6 G = scale * with_spectrum(lambda, *asmc_test::vector_in(36, -1, 1));
    RC_ASSERT(same_as_boost(G));
  });
  // the map's Gram matrices (an X-Y and a roll-yaw slice of the telescope hexapod), a
  // diagonal one, a singular one and one with a NaN
  long differ = 0;
  for_each_slice_gram(80, [&](int, const Mat6& G) { differ += !same_as_boost(G); });
  CHECK(differ == 0);
  Mat6 G = Mat6::Zero();
  G.diagonal() << 3, 1.5, 4, 0.25, 2, 1;
  CHECK(same_as_boost(G));
  G(0, 0) = 0;
  CHECK(same_as_boost(G));
  CHECK(same_as_boost(Mat6::Ones()));
  G(2, 3) = G(3, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(same_as_boost(G));
}
