// SPDX-License-Identifier: GPL-3.0-or-later
/// Identities of the lumped-mass tether (docs/flexible-tether.md): the analytic sparse
/// Jacobian equals the AutoDiff Jacobian of the same generic source; the Jacobi integral is
/// a first integral of the undamped field and decreases with damping; slack segments carry
/// no force; the initial state reproduces the requested end-body angles; the rigid-rod limit
/// conserves its own Jacobi integral.
#include <cmath>

#include "asmc/model/flexible_tether.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::AutoDiff;
using asmc::FlexibleTether;
using asmc::FlexibleTetherParameters;
using ADVec = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;

FlexibleTetherParameters small_tether(int n, double damping) {
  FlexibleTetherParameters p;
  p.segments = n;
  p.damping = damping;
  return p;
}

/// A spinning tether state, perturbed node by node by `noise` (relative to l0, and to the
/// spin speed for the velocities); the perturbation makes some segments slack.
Eigen::VectorXd perturbed_state(const FlexibleTether& m, const Eigen::VectorXd& noise,
                                double scale) {
  Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0.3, 0.2, 0.1, -0.2));
  const double l0 = m.rest_length(), v = m.parameters().omega_z * l0;
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += scale * noise(i) * ((i % 6) < 3 ? l0 : v);
  return x;
}

Eigen::MatrixXd autodiff_jacobian(const FlexibleTether& m, const Eigen::VectorXd& x) {
  const auto mad = m.cast<AutoDiff>();
  const ADVec xad = asmc::make_independent(x);
  ADVec f;
  mad.derivative(xad, f);
  return asmc::jacobian_of(f, x.size());
}

}  // namespace

TEST_CASE("flexible tether: analytic sparse Jacobian equals AutoDiff", "[tether][model]") {
  rc::prop("random taut and slack states, damped and undamped", [] {
    const int n = *rc::gen::inRange(1, 6);
    const double damping = *rc::gen::element(0.0, 2e5);
    const FlexibleTether m(small_tether(n, damping));
    const double scale = *rc::gen::element(1e-4, 0.05);
    const auto noise = *asmc_test::vector_in(int(m.size()), -1.0, 1.0);
    const Eigen::VectorXd x = perturbed_state(m, noise, scale);
    FlexibleTether::SparseMatrix J = m.jacobian_pattern();
    m.jacobian(x, J);
    const Eigen::MatrixXd dense = Eigen::MatrixXd(J);
    const Eigen::MatrixXd ad = autodiff_jacobian(m, x);
    RC_ASSERT((dense - ad).norm() <= 1e-9 * (1.0 + ad.norm()));
    // Every non-zero of the true Jacobian lies inside the declared pattern.
    auto mask = m.jacobian_pattern();
    for (Eigen::Index k = 0; k < mask.nonZeros(); ++k) mask.valuePtr()[k] = 1.0;
    const Eigen::MatrixXd in_pattern = Eigen::MatrixXd(mask);
    RC_ASSERT((ad.array() != 0.0 && in_pattern.array() == 0.0).count() == 0);
    RC_ASSERT(mask.nonZeros() == J.nonZeros());
  });
}

TEST_CASE("flexible tether: Jacobi integral is a first integral without damping",
          "[tether][model]") {
  rc::prop("dE/dt = grad E . f = 0 (c = 0), <= 0 (c > 0)", [] {
    const int n = *rc::gen::inRange(1, 8);
    const double scale = *rc::gen::element(1e-4, 0.02);
    for (double damping : {0.0, 1e5}) {
      const FlexibleTether m(small_tether(n, damping));
      const auto noise = *asmc_test::vector_in(int(m.size()), -1.0, 1.0);
      const Eigen::VectorXd x = perturbed_state(m, noise, scale);
      const auto mad = m.cast<AutoDiff>();
      const ADVec xad = asmc::make_independent(x);
      const Eigen::VectorXd grad = mad.jacobi_integral(xad).derivatives();
      Eigen::VectorXd f;
      m.derivative(x, f);
      const double rate = grad.dot(f);
      const double size = grad.cwiseAbs().dot(f.cwiseAbs());
      if (damping == 0.0)
        RC_ASSERT(std::abs(rate) <= 1e-11 * size);
      else
        RC_ASSERT(rate <= 1e-11 * size);
    }
  });
}

TEST_CASE("flexible tether: a slack segment carries no force", "[tether][model]") {
  const FlexibleTether m(small_tether(4, 1e5));
  Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0, 0, 0, 0));
  const Eigen::VectorXd taut = m.tensions(x);
  CHECK((taut.array() > 0).all());
  // Push bead 2 halfway towards bead 1: segment 1 is shorter than l0 (slack), segment 2
  // longer (taut); the bead 1 equation sees only segment 0.
  x.segment<3>(12) = (x.segment<3>(6) + x.segment<3>(12)) / 2;
  const Eigen::VectorXd t = m.tensions(x);
  CHECK(t(1) == 0.0);
  CHECK(t(2) > taut(2));
  Eigen::VectorXd f;
  m.derivative(x, f);
  const double w0 = m.orbital_rate();
  const Eigen::Vector3d r1 = x.segment<3>(6), v1 = x.segment<3>(9);
  const Eigen::Vector3d hill(2 * w0 * v1(1) + 3 * w0 * w0 * r1(0), -2 * w0 * v1(0),
                             -w0 * w0 * r1(2));
  const Eigen::Vector3d d = x.segment<3>(6) - x.segment<3>(0);
  const Eigen::Vector3d pull = -t(0) * d.normalized() / m.node_mass(1);
  CHECK((f.segment<3>(9) - hill - pull).norm() <= 1e-12 * pull.norm());
  // Compress every segment: only the orbital terms remain.
  Eigen::VectorXd shrunk = x;
  for (int i = 0; i < m.nodes(); ++i) shrunk.segment<3>(6 * i) *= 0.5;
  CHECK(m.tensions(shrunk).norm() == 0.0);
  FlexibleTether::SparseMatrix J = m.jacobian_pattern();
  m.jacobian(shrunk, J);
  CHECK(Eigen::MatrixXd(J).cwiseAbs().maxCoeff() == 1.0);  // r' = v entries only (w0^2 << 1)
}

TEST_CASE("flexible tether: initial state reproduces the end-body angles", "[tether][model]") {
  rc::prop("angles(x0, 0) = requested, centre of mass at rest at the origin", [] {
    const int n = *rc::gen::inRange(1, 30);
    const FlexibleTether m(small_tether(n, 0));
    const Eigen::Vector4d a(*asmc_test::in_range(-3, 3), *asmc_test::in_range(-1.2, 1.2),
                            *asmc_test::in_range(-1, 1), *asmc_test::in_range(-1, 1));
    const Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, a);
    RC_ASSERT((m.angles(x, 0.0) - a).norm() <= 1e-12);
    Eigen::Vector3d cm = Eigen::Vector3d::Zero(), momentum = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.nodes(); ++i) {
      cm += m.node_mass(i) * x.segment<3>(6 * i);
      momentum += m.node_mass(i) * x.segment<3>(6 * i + 3);
    }
    RC_ASSERT(cm.norm() <= 1e-9 * m.parameters().tether_length * 2250);
    RC_ASSERT(momentum.norm() <= 1e-9 * m.parameters().tether_length * 2250);
    // The rigid rod agrees on the angles at t = 0.
    const asmc::RigidTether rigid(m.orbital_rate(), m.parameters().omega_z);
    RC_ASSERT((rigid.angles(asmc::rigid_tether_initial_state(m, a), 0.0) - a).norm() <= 1e-12);
  });
}

TEST_CASE("flexible tether: in the spin's relative equilibrium the tension balances the spin",
          "[tether][model]") {
  const FlexibleTether m(small_tether(8, 0));
  const Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d::Zero());
  const Eigen::VectorXd t = m.tensions(x);
  // In the plane (beta = 0) at angle 0 the rod lies on the x axis and spins at omega_z:
  // the radial acceleration of every node must be the centripetal -omega_z^2 x (Hill's
  // 2 w0 y' + 3 w0^2 x carries the frame's part), up to the neglected gravity gradient.
  Eigen::VectorXd f;
  m.derivative(x, f);
  const double wz = m.parameters().omega_z, w0 = m.orbital_rate();
  for (int i = 0; i < m.nodes(); ++i) {
    const double xi = x(6 * i);
    const double expected = -wz * wz * xi;
    CHECK(std::abs(f(6 * i + 3) - expected) <= 4 * w0 * w0 * std::abs(xi) + 1e-9 * std::abs(xi));
  }
  // The tension peaks near the centre of mass (all outer mass pulls on it).
  Eigen::Index peak;
  t.maxCoeff(&peak);
  CHECK(peak == 0);  // the carrier is heavy: the centre of mass sits in the first segment
}

TEST_CASE("rigid tether: Jacobi integral is a first integral", "[tether][model]") {
  rc::prop("grad E . f = 0", [] {
    const double w0 = *asmc_test::in_range(1e-3, 1), wz = *asmc_test::in_range(-3, 3);
    const asmc::RigidTether rigid(w0, wz);
    const Eigen::Vector4d x(*asmc_test::in_range(-3, 3), *asmc_test::in_range(-1.4, 1.4),
                            *asmc_test::in_range(-3, 3), *asmc_test::in_range(-3, 3));
    const asmc::RigidTetherTpl<AutoDiff> rad{AutoDiff(w0), AutoDiff(wz)};
    const auto xad = asmc::make_independent(x);
    const Eigen::Matrix<AutoDiff, 4, 1> x4 = xad;
    const Eigen::VectorXd grad = rad.jacobi_integral(x4).derivatives();
    const Eigen::Vector4d f = rigid.derivative(x);
    RC_ASSERT(std::abs(grad.dot(f)) <= 1e-12 * grad.cwiseAbs().dot(f.cwiseAbs()));
    // Without orbital rate the rod spins uniformly in the plane (phi = phi' = 0).
    const asmc::RigidTether free_spin(0.0, wz);
    const Eigen::Vector4d f0 = free_spin.derivative(Eigen::Vector4d(x(0), 0, x(2), 0));
    RC_ASSERT(f0.tail<2>().norm() == 0.0);
  });
}

TEST_CASE("flexible tether: bad parameters name the parameter", "[tether][model]") {
  auto p = small_tether(0, 0);
  CHECK_THROWS_WITH(FlexibleTether(p), Catch::StartsWith("segments"));
  p = small_tether(3, -1);
  CHECK_THROWS_WITH(FlexibleTether(p), Catch::StartsWith("damping"));
  p = small_tether(3, 0);
  p.elastic_modulus = -1;
  CHECK_THROWS_WITH(FlexibleTether(p), Catch::StartsWith("elastic_modulus"));
  p = small_tether(3, 0);
  p.module_mass = std::nan("");
  CHECK_THROWS_WITH(FlexibleTether(p), Catch::StartsWith("module_mass"));
}

TEST_CASE("flexible tether: the end-body force pair realizes the torque about the centre of mass",
          "[tether][model][force_pair]") {
  rc::prop("moment of the pair about z and about the horizontal normal equals tau", [] {
    const int n = *rc::gen::inRange(1, 5);
    const FlexibleTether m(small_tether(n, 0.0));
    const auto noise = *asmc_test::vector_in(int(m.size()), -1.0, 1.0);
    const double alpha = *asmc_test::in_range(-3.1, 3.1), beta = *asmc_test::in_range(-1.2, 1.2);
    Eigen::VectorXd x = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(alpha, beta, 0, 0));
    x += 0.01 * m.rest_length() * noise;  // bent, stretched, slack: the pair sees only d
    const Eigen::Vector2d tau = *asmc_test::vector_in(2, -1e5, 1e5);
    const Eigen::Vector3d f = m.end_force_pair(x, tau);
    // The carrier gets -f, the module +f: zero net force, the moment about any point
    // (the centre of mass included) is d x f.
    const Eigen::Vector3d d = m.end_vector(x);
    const Eigen::Vector3d moment = d.cross(f);
    const double rho = std::hypot(d(0), d(1));
    const Eigen::Vector3d horizontal_normal(d(1) / rho, -d(0) / rho, 0.0);  // turns d to +beta
    const double scale = 1e-9 * (1.0 + tau.cwiseAbs().maxCoeff());
    RC_ASSERT(std::abs(moment(2) - tau(0)) <= scale);
    RC_ASSERT(std::abs(moment.dot(horizontal_normal) - tau(1)) <= scale);
    RC_ASSERT(std::abs(f.dot(d)) <= scale * d.norm());  // no axial load on the tether
    // Virtual work of the rigid rotations that raise alpha and beta: the generalized forces.
    RC_ASSERT(std::abs(f.dot(Eigen::Vector3d::UnitZ().cross(d)) - tau(0)) <= scale);
    RC_ASSERT(std::abs(f.dot(horizontal_normal.cross(d)) - tau(1)) <= scale);
    // Raising beta by the rotation about horizontal_normal really raises the elevation of d.
    const Eigen::Vector3d raised = d + 1e-6 * horizontal_normal.cross(d);
    RC_ASSERT(std::atan2(raised(2), std::hypot(raised(0), raised(1))) > std::atan2(d(2), rho));
  });
}

TEST_CASE("flexible tether: rod inertia of the dumbbell and the matched tether length",
          "[tether][model]") {
  FlexibleTetherParameters p = small_tether(1, 0.0);
  const FlexibleTether m(p);
  const double m0 = p.carrier_mass + p.tether_mass / 2, m1 = p.module_mass + p.tether_mass / 2;
  CHECK(m.rod_inertia() ==
        Approx(m0 * m1 / (m0 + m1) * p.tether_length * p.tether_length).epsilon(1e-12));
  rc::prop("with_rod_inertia gives the requested inertia for every N", [] {
    const int n = *rc::gen::inRange(1, 50);
    const double target = *asmc_test::in_range(10.0, 1e9);
    const auto q = asmc::with_rod_inertia(small_tether(n, 0.0), target);
    RC_ASSERT(std::abs(FlexibleTether(q).rod_inertia() - target) <= 1e-10 * target);
  });
  CHECK_THROWS_AS(asmc::with_rod_inertia(p, -1.0), asmc::InputError);
}
