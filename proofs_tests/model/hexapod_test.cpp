// SPDX-License-Identifier: GPL-3.0-or-later
// Hexapod (4.5)-(4.9), appendices A and B: rotation, leg geometry, input matrix by virtual
// work, rate map against AutoDiff, energy conservation of the free motion, validation.
#include <utility>
// (odeint headers need <utility> first)
#include <boost/numeric/odeint/integrate/integrate_const.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::AutoDiff;
using asmc::Hexapod;
using asmc::HexapodOrientation;
using asmc::HexapodParameters;
using asmc::VecN;

constexpr double pi = std::numbers::pi;

const HexapodOrientation kOrientations[] = {HexapodOrientation::EulerZXZ,
                                            HexapodOrientation::TaitBryanXYZ};

HexapodParameters params(HexapodOrientation o) {
  HexapodParameters p;
  p.orientation = o;
  return p;
}

/// A pose near home: position within 5 cm of home, angles in a box that keeps the
/// rate map regular (phi2 in [0.2, 1.2] rad for z-x-z, |phi2| <= 0.5 rad for x-y-z).
rc::Gen<VecN<double>> pose_gen(HexapodOrientation o) {
  const double lo2 = o == HexapodOrientation::EulerZXZ ? 0.2 : -0.5;
  const double hi2 = o == HexapodOrientation::EulerZXZ ? 1.2 : 0.5;
  return rc::gen::apply(
      [](Eigen::VectorXd p, double a, double b, double c) {
        VecN<double> q(6);
        q << p(0), p(1), 0.4036 + p(2), a, b, c;
        return q;
      },
      asmc_test::vector_in(3, -0.05, 0.05), asmc_test::in_range(-0.3, 0.3),
      asmc_test::in_range(lo2, hi2), asmc_test::in_range(-0.3, 0.3));
}

Eigen::Matrix3d rotation_by_axes(HexapodOrientation o, const Eigen::Vector3d& phi) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  if (o == HexapodOrientation::EulerZXZ)
    return (AngleAxisd(phi(0), Vector3d::UnitZ()) * AngleAxisd(phi(1), Vector3d::UnitX()) *
            AngleAxisd(phi(2), Vector3d::UnitZ()))
        .toRotationMatrix();
  return (AngleAxisd(phi(0), Vector3d::UnitX()) * AngleAxisd(phi(1), Vector3d::UnitY()) *
          AngleAxisd(phi(2), Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace

TEST_CASE("(A) rotation is orthonormal with det +1 and equals its elementary factors",
          "[appA][hexapod]") {
  for (auto o : kOrientations) {
    rc::prop("R^T R = I, det R = 1", [o](double a0, double b0, double c0) {
      // arbitrary angles, reduced to a few turns so the test is about R, not sin of 1e300
      const Eigen::Vector3d phi(std::fmod(a0, 20.0), std::fmod(b0, 20.0), std::fmod(c0, 20.0));
      RC_PRE(phi.allFinite());
      const Eigen::Matrix3d R = asmc::hexapod_rotation<double>(o, phi);
      RC_ASSERT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-14);
      RC_ASSERT(std::abs(R.determinant() - 1.0) < 1e-14);
      RC_ASSERT((R - rotation_by_axes(o, phi)).cwiseAbs().maxCoeff() < 1e-14);
    });
  }
}

TEST_CASE("(4.6) leg lengths of the SPEC 10 hexapod match a direct computation",
          "[eq4.6][hexapod]") {
  // Direct from SPEC 10's micrometre table: |mover_i - base_i| at home.
  const double base_um[6][3] = {{227600, 653800, -525000},   {-227600, 653800, -525000},
                                {-680000, -129700, -525000}, {-452300, -524000, -525000},
                                {452300, -524000, -525000},  {680000, -129700, -525000}};
  const double mover_um[6][3] = {{472800, 512200, -121400},  {-472800, 512200, -121400},
                                 {-680000, 153300, -121400}, {-207200, -665500, -121400},
                                 {207200, -665500, -121400}, {680000, 153300, -121400}};
  for (auto o : kOrientations) {
    const Hexapod h(params(o));
    VecN<double> q(6);
    // home, and a pose rotated 0.1 rad about the vertical through the platform origin,
    // lifted 1 cm: for both parametrizations a rotation about z is (phi1 = 0.1) alone.
    for (int pose = 0; pose < 2; ++pose) {
      const double yaw = pose == 0 ? 0.0 : 0.1, lift = pose == 0 ? 0.0 : 0.01;
      q << 0, 0, 0.4036 + lift, (o == HexapodOrientation::EulerZXZ ? yaw : 0.0), 0,
          (o == HexapodOrientation::EulerZXZ ? 0.0 : yaw);
      const auto l = h.leg_lengths(q);
      for (int i = 0; i < 6; ++i) {
        const double x = mover_um[i][0] * std::cos(yaw) - mover_um[i][1] * std::sin(yaw);
        const double y = mover_um[i][0] * std::sin(yaw) + mover_um[i][1] * std::cos(yaw);
        const double dx = x - base_um[i][0], dy = y - base_um[i][1],
                     dz = mover_um[i][2] + lift * 1e6 - base_um[i][2];
        const double expected = std::sqrt(dx * dx + dy * dy + dz * dz) * 1e-6;
        CHECK(l(i) == Approx(expected).epsilon(1e-13));
      }
    }
  }
  // leg 1 at home by hand: (245200, -141600, 403600) um
  const Hexapod h(params(HexapodOrientation::TaitBryanXYZ));
  VecN<double> q(6);
  q << 0, 0, 0.4036, 0, 0, 0;
  CHECK(h.leg_lengths(q)(0) == Approx(0.49301781).epsilon(1e-8));
}

TEST_CASE("(B) G by virtual work: M G F = L^T F with L = dl/dq by AutoDiff",
          "[appB][eq4.9][hexapod]") {
  for (auto o : kOrientations) {
    const Hexapod h(params(o));
    const auto had = h.cast<AutoDiff>();
    rc::prop("M(q) G(q) F == (dl/dq)^T F", [&] {
      const VecN<double> q = *pose_gen(o);
      const Eigen::VectorXd F = *asmc_test::vector_in(6, -1000.0, 1000.0);
      const auto qa = asmc::make_independent(q);
      const VecN<AutoDiff> qad = qa;
      const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> l = had.leg_lengths(qad);
      const Eigen::MatrixXd L = asmc::jacobian_of(l, 6);
      const Eigen::VectorXd lhs = h.mass_matrix(q) * h.input_matrix(q, 0.0) * F;
      const Eigen::VectorXd rhs = L.transpose() * F;
      RC_ASSERT((lhs - rhs).norm() <= 1e-10 * (1.0 + rhs.norm()));
      // and the analytic leg Jacobian agrees with AutoDiff
      RC_ASSERT((h.leg_jacobian(q) - L).cwiseAbs().maxCoeff() < 1e-12);
    });
  }
}

TEST_CASE("(4.8) corrected: body angular velocity w = E(phi) phi' equals vee(R^T R')",
          "[eq4.8][appA][hexapod]") {
  for (auto o : kOrientations) {
    rc::prop("E phi' from R^T dR/dt, and E' phi' from d/dt(E phi')", [o] {
      const Eigen::Vector3d phi = *asmc_test::vector_in(3, -3.0, 3.0);
      const Eigen::Vector3d dphi = *asmc_test::vector_in(3, -2.0, 2.0);
      // phi(t) = phi + t dphi, differentiated in t at t = 0 by AutoDiff (one direction)
      Eigen::Matrix<AutoDiff, 3, 1> pt;
      for (int k = 0; k < 3; ++k) pt(k) = AutoDiff(phi(k), Eigen::VectorXd::Constant(1, dphi(k)));
      const Eigen::Matrix<AutoDiff, 3, 3> R = asmc::hexapod_rotation<AutoDiff>(o, pt);
      Eigen::Matrix3d Rv, dR;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          Rv(i, j) = R(i, j).value();
          dR(i, j) = R(i, j).derivatives()(0);
        }
      const Eigen::Matrix3d W = Rv.transpose() * dR;  // skew(w)
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      RC_ASSERT((W + W.transpose()).cwiseAbs().maxCoeff() < 1e-12);
      const Eigen::Vector3d Ew = asmc::hexapod_rate_map<double>(o, phi) * dphi;
      RC_ASSERT((Ew - w).norm() < 1e-12);
      // E' phi': d/dt [E(phi(t))] dphi
      const Eigen::Matrix<AutoDiff, 3, 3> Et = asmc::hexapod_rate_map<AutoDiff>(o, pt);
      Eigen::Vector3d Edot = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)  // constant entries (0, 1) carry no derivative
          if (Et(i, j).derivatives().size() > 0) Edot(i) += Et(i, j).derivatives()(0) * dphi(j);
      RC_ASSERT((Edot - asmc::hexapod_rate_map_drift<double>(o, phi, dphi)).norm() < 1e-12);
      RC_ASSERT(std::abs(asmc::hexapod_rate_map_determinant<double>(o, phi) -
                         asmc::hexapod_rate_map<double>(o, phi).determinant()) < 1e-12);
      // inverse rate map
      const double det = asmc::hexapod_rate_map_determinant<double>(o, phi);
      RC_PRE(std::abs(det) > 1e-3);
      RC_ASSERT((asmc::hexapod_inverse_rate_map<double>(o, phi, Ew) - dphi).norm() <
                1e-9 / std::abs(det));
    });
  }
}

TEST_CASE("(4.7) free motion conserves T + V and angular momentum (dense-output Dormand-Prince)",
          "[eq4.7][hexapod]") {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  for (auto o : kOrientations) {
    for (bool with_gravity : {false, true}) {
      HexapodParameters p = params(o);
      if (!with_gravity) p.gravity.setZero();
      const Hexapod h(p);
      auto rhs = [&h](const State& x, State& dx, double) {
        VecN<double> q(6), dq(6);
        for (int i = 0; i < 6; ++i) q(i) = x[i], dq(i) = x[6 + i];
        const VecN<double> a = h.drift(q, dq, 0.0);
        for (int i = 0; i < 6; ++i) dx[i] = dq(i), dx[6 + i] = a(i);
      };
      auto energy = [&h](const State& x) {
        VecN<double> q(6), dq(6);
        for (int i = 0; i < 6; ++i) q(i) = x[i], dq(i) = x[6 + i];
        return h.energy(q, dq);
      };
      // tumbling platform: all three body rates excited, the middle angle kept away
      // from the coordinate singularity over the 3 s run
      const double phi2 = o == HexapodOrientation::EulerZXZ ? 1.2 : 0.1;
      State x = {0.01, -0.02, 0.40, 0.3, phi2, -0.2, 0.05, 0.02, -0.01, 0.15, 0.08, -0.12};
      // angular momentum about the centre of mass, base frame: h = R J w (conserved too;
      // it pins the gyroscopic term w x J w, which does no work)
      auto momentum = [&h](const State& x) {
        VecN<double> q(6), dq(6);
        for (int i = 0; i < 6; ++i) q(i) = x[i], dq(i) = x[6 + i];
        const Eigen::Vector3d w =
            asmc::hexapod_rate_map<double>(h.orientation(), q.tail<3>()) * dq.tail<3>();
        return Eigen::Vector3d(h.rotation(q) * h.inertia().cwiseProduct(w));
      };
      const double e0 = energy(x);
      const Eigen::Vector3d h0 = momentum(x);
      double worst = 0, worst_h = 0;
      auto stepper = odeint::make_dense_output(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>());
      odeint::integrate_const(stepper, rhs, x, 0.0, 3.0, 0.05, [&](const State& s, double) {
        worst = std::max(worst, std::abs(energy(s) - e0));
        worst_h = std::max(worst_h, (momentum(s) - h0).norm());
      });
      INFO("orientation " << asmc::to_string(o) << " gravity " << with_gravity << " E0 " << e0);
      CHECK(std::abs(x[3] - 0.3) > 0.1);  // the platform did tumble
      CHECK(worst <= 1e-10 * std::abs(e0));
      CHECK(worst_h <= 1e-10 * h0.norm());
      CHECK(e0 != 0.0);
    }
  }
}

TEST_CASE("(4.9) z-x-z input matrix loses rank at phi2 -> 0, x-y-z does not",
          "[eq4.9][appA][hexapod]") {
  VecN<double> q(6);
  const Hexapod zxz(params(HexapodOrientation::EulerZXZ));
  const Hexapod xyz(params(HexapodOrientation::TaitBryanXYZ));
  double prev = 0;
  for (double phi2 : {1e-1, 1e-2, 1e-3, 1e-4}) {
    q << 0, 0, 0.4036, 0.2, phi2, -0.2;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(zxz.input_matrix(q, 0.0));
    const double cond = svd.singularValues()(0) / svd.singularValues()(5);
    CHECK(cond > 9.0 * prev);  // grows like 1/phi2
    prev = cond;
  }
  q << 0, 0, 0.4036, 0, 0, 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(xyz.input_matrix(q, 0.0));
  CHECK(svd.singularValues()(5) > 1e-3 * svd.singularValues()(0));
}

TEST_CASE("(4.5) degenerate geometries are refused naming the key", "[eq4.5][hexapod]") {
  const std::string where = "file.toml: plant.geometry";
  auto message = [&](const asmc::HexapodGeometry& g) {
    try {
      g.validate(where);
    } catch (const asmc::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message(asmc::HexapodGeometry::telescope()).empty());
  {
    // coincident joints (a 6-5 design) are accepted when the legs stay independent; two legs
    // on one line (both joints coincide) make the line matrix singular at home
    auto g = asmc::HexapodGeometry::telescope();
    g.base.col(3) = g.base.col(1);
    CHECK(message(g).empty());
    g.platform.col(3) = g.platform.col(1);
    const auto m = message(g);
    CHECK(m.find(where) == 0);
    CHECK(m.find("line matrix is singular") != std::string::npos);
    CHECK(m.find("allow_singular_home") != std::string::npos);
    g.allow_singular_home = true;
    CHECK(message(g).empty());
  }
  {
    auto g = asmc::HexapodGeometry::telescope();
    g.platform.col(0) = g.base.col(0) - g.home_position;  // leg 1 of zero length
    CHECK(message(g).find("leg 1 has zero length") != std::string::npos);
  }
  {
    // platform joints straight above the base joints: six parallel legs (rank 3)
    auto g = asmc::HexapodGeometry::telescope();
    g.platform = g.base;
    CHECK(message(g).find("line matrix is singular") != std::string::npos);
  }
  {
    // base and platform joints all on the x axis: coplanar legs
    auto g = asmc::HexapodGeometry::telescope();
    for (int i = 0; i < 6; ++i) {
      g.base.col(i) = Eigen::Vector3d(0.1 * i - 0.25, 0, 0);
      g.platform.col(i) = Eigen::Vector3d(0.25 - 0.1 * i, 0, 0);
    }
    CHECK(message(g).find("line matrix is singular") != std::string::npos);
  }
  {
    // the default semi-regular hexapod is fine; zero half-angles (joint pairs coincide: the
    // 3-3 octahedral design, regular at home) too; negative or 60-degree ones are refused
    asmc::SemiRegularHexapod s;
    CHECK_NOTHROW(asmc::make_semi_regular_hexapod(s, where));
    s.base_half_angle = 0;
    s.platform_half_angle = 0;
    CHECK_NOTHROW(asmc::make_semi_regular_hexapod(s, where));
    s.base_half_angle = -0.1;
    CHECK_THROWS_AS(asmc::make_semi_regular_hexapod(s, where), asmc::InputError);
    s.base_half_angle = std::numbers::pi / 3;
    CHECK_THROWS_AS(asmc::make_semi_regular_hexapod(s, where), asmc::InputError);
    s = asmc::SemiRegularHexapod{};
    s.height = -1;
    CHECK_THROWS_WITH(asmc::make_semi_regular_hexapod(s, where),
                      Catch::Contains("plant.geometry.height"));
  }
  {
    HexapodParameters p;
    p.mass = -1;
    CHECK_THROWS_WITH(p.validate("s.toml: plant"), Catch::Contains("s.toml: plant.mass"));
    p = HexapodParameters{};
    p.inertia << 1, 1, 3;
    CHECK_THROWS_WITH(p.validate("s.toml: plant"), Catch::Contains("plant.inertia"));
  }
}

TEST_CASE("SPEC 10: the semi-regular generator reproduces the telescope hexapod", "[hexapod]") {
  const auto t = asmc::HexapodGeometry::telescope();
  const auto s = asmc::make_semi_regular_hexapod(asmc::SemiRegularHexapod{}, "gen");
  CHECK((t.base - s.base).cwiseAbs().maxCoeff() < 1e-3);
  CHECK((t.platform - s.platform).cwiseAbs().maxCoeff() < 1e-3);
  CHECK((t.home_position - s.home_position).norm() < 1e-12);
}

TEST_CASE("make_hexapod_plant: names and invariant", "[hexapod]") {
  const auto plant = asmc::make_hexapod_plant(HexapodParameters{});
  CHECK(plant->dof() == 6);
  CHECK(plant->coordinate_names() ==
        std::vector<std::string>{"X", "Y", "Z", "phi1", "phi2", "phi3"});
  REQUIRE(plant->has_invariant());
  VecN<double> q(6), dq(6);
  q << 0, 0, 0.5, 0, 0, 0;
  dq << 1, 0, 0, 0, 0, 0;
  // T = 1/2 m v^2 = 125 J, V = -m g.p = 250 * 9.80665 * 0.5
  CHECK(plant->invariant(q, dq) == Approx(125.0 + 250.0 * 9.80665 * 0.5));
  HexapodParameters bad;  // legs 1 and 2 on one line: singular at home (G not invertible)
  bad.geometry.base.col(0) = bad.geometry.base.col(1);
  bad.geometry.platform.col(0) = bad.geometry.platform.col(1);
  CHECK_THROWS_AS(asmc::make_hexapod_plant(bad, "x"), asmc::InputError);
}
