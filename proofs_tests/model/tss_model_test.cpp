// SPDX-License-Identifier: GPL-3.0-or-later
/// Identities of the TSS model (4.1)-(4.4): AutoDiff vs double, D symmetric positive
/// definite and equal to the Hessian of L in qdot, Ddot - 2C skew, the Jacobi integral as
/// qdot . dL/dqdot - L with dE/dt = qdot . tau, parameter validation, the Plant adapter,
/// and the seed's printed forms that these identities refute (docs/errata/tss.md).
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "asmc/model/tss.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::AutoDiff;
using asmc::Tss;
using Vec2 = Tss::Vec2;
using Mat2 = Tss::Mat2;
constexpr double kPi = std::numbers::pi;

/// Random state (q, qdot) in [-pi, pi]^2 x [-3, 3]^2.
rc::Gen<Eigen::VectorXd> gen_state() {
  return rc::gen::apply(
      [](Eigen::VectorXd q, Eigen::VectorXd qd) {
        Eigen::VectorXd x(4);
        x << q, qd;
        return x;
      },
      asmc_test::vector_in(2, -kPi, kPi), asmc_test::vector_in(2, -3.0, 3.0));
}

/// Random physically admissible parameters around Table 1.
rc::Gen<asmc::TssParameters> gen_parameters() {
  return rc::gen::apply(
      [](double is, double iy, double ipi, double wz, double m, double l) {
        asmc::TssParameters p;
        p.inertia_s = is;
        p.inertia_y = iy;
        p.inertia_pi = ipi;
        p.omega_z = wz;
        p.mass = m;
        p.tether_length = l;
        return p;
      },
      asmc_test::in_range(1.0, 1e4), asmc_test::in_range(1.0, 1e4), asmc_test::in_range(-5e3, 5e3),
      asmc_test::in_range(-5.0, 5.0), asmc_test::in_range(1.0, 5e3), asmc_test::in_range(1.0, 5e3));
}

asmc::VecN<double> vecn(double a, double b) {
  asmc::VecN<double> v(2);
  v << a, b;
  return v;
}

/// An AutoDiff vector with values v and one derivative direction dv.
Eigen::Matrix<AutoDiff, 2, 1> along(const Vec2& v, const Vec2& dv) {
  Eigen::Matrix<AutoDiff, 2, 1> r;
  for (int i = 0; i < 2; ++i) {
    r(i) = AutoDiff(v(i), 1, 0);
    r(i).derivatives()(0) = dv(i);
  }
  return r;
}

}  // namespace

TEST_CASE("(4.3) TSS AutoDiff instantiation agrees with double", "[eq4.3][tss][model]") {
  const Tss tss;
  const asmc::TssTpl<AutoDiff> tss_ad = tss.cast<AutoDiff>();
  rc::prop("values equal, Jacobian of f matches central differences", [&] {
    const Eigen::VectorXd x = *gen_state();
    const auto xad = asmc::make_independent(x);
    asmc::VecN<AutoDiff> x1(2), x2(2);
    x1 << xad(0), xad(1);
    x2 << xad(2), xad(3);
    const asmc::VecN<AutoDiff> f_ad = tss_ad.drift(x1, x2, AutoDiff(0.0));
    const asmc::MatN<AutoDiff> g_ad = tss_ad.input_matrix(x1, AutoDiff(0.0));
    const asmc::VecN<double> f = tss.drift(vecn(x(0), x(1)), vecn(x(2), x(3)), 0.0);
    const asmc::MatN<double> g = tss.input_matrix(vecn(x(0), x(1)), 0.0);
    for (int i = 0; i < 2; ++i) {
      RC_ASSERT(std::abs(f_ad(i).value() - f(i)) <= 1e-14 * (1.0 + std::abs(f(i))));
      for (int j = 0; j < 2; ++j) RC_ASSERT(std::abs(g_ad(i, j).value() - g(i, j)) <= 1e-18);
    }
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      Eigen::VectorXd xp = x, xm = x;
      xp(k) += h;
      xm(k) -= h;
      const asmc::VecN<double> fp = tss.drift(vecn(xp(0), xp(1)), vecn(xp(2), xp(3)), 0.0);
      const asmc::VecN<double> fm = tss.drift(vecn(xm(0), xm(1)), vecn(xm(2), xm(3)), 0.0);
      for (int i = 0; i < 2; ++i) {
        const double fd = (fp(i) - fm(i)) / (2 * h);
        const double ad = f_ad(i).derivatives()(k);
        RC_ASSERT(std::abs(fd - ad) <= 1e-5 * (1.0 + std::abs(ad)));
      }
    }
  });
}

TEST_CASE("(4.3) TSS D(q) is symmetric positive definite and the qdot-Hessian of L",
          "[eq4.3][tss][model]") {
  rc::prop("D = D^T > 0 and dL/dqdot(qdot) - dL/dqdot(0) = D qdot", [] {
    const Tss tss(*gen_parameters());
    const Eigen::VectorXd x = *gen_state();
    const Vec2 q = x.head<2>(), qd = x.tail<2>();
    const Mat2 D = tss.mass_matrix(q);
    RC_ASSERT(D == D.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(D);
    RC_ASSERT(eig.eigenvalues().minCoeff() > 0.0);
    // The momentum p = dL/dqdot by AutoDiff of the Lagrangian; T is quadratic in qdot, so
    // p(qdot) - p(0) = D qdot exactly (up to round-off).
    const asmc::TssTpl<AutoDiff> ad = tss.cast<AutoDiff>();
    auto momentum = [&](const Vec2& v) {
      Eigen::Matrix<AutoDiff, 2, 1> qa, va;
      for (int i = 0; i < 2; ++i) {
        qa(i) = AutoDiff(q(i), Eigen::VectorXd::Zero(2));
        va(i) = AutoDiff(v(i), 2, i);
      }
      return Vec2(ad.lagrangian(qa, va).derivatives());
    };
    const Vec2 dp = momentum(qd) - momentum(Vec2::Zero());
    const Vec2 Dqd = D * qd;
    RC_ASSERT((dp - Dqd).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + D.maxCoeff() * qd.norm()));
  });
}

TEST_CASE("(4.3) TSS Ddot - 2C is skew-symmetric", "[eq4.3][tss][model]") {
  rc::prop("N = dD/dt - 2 C(q, qdot) satisfies N + N^T = 0", [] {
    const Tss tss(*gen_parameters());
    const Eigen::VectorXd x = *gen_state();
    const Vec2 q = x.head<2>(), qd = x.tail<2>();
    // Ddot = dD/dq . qdot: one AutoDiff direction along qdot.
    const auto D_ad = tss.cast<AutoDiff>().mass_matrix(along(q, qd));
    Mat2 Ddot;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        Ddot(i, j) = D_ad(i, j).derivatives().size() ? D_ad(i, j).derivatives()(0) : 0.0;
    const Mat2 N = Ddot - 2.0 * tss.velocity_matrix(q, qd);
    const double scale = 1.0 + tss.velocity_matrix(q, qd).cwiseAbs().maxCoeff();
    RC_ASSERT((N + N.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale);
    // C qdot computed with and without forming C.
    const Vec2 Cqd = tss.velocity_matrix(q, qd) * qd;
    RC_ASSERT((Cqd - tss.velocity_terms(q, qd)).cwiseAbs().maxCoeff() <= 1e-12 * scale * 4);
  });
}

TEST_CASE("(4.3) TSS Jacobi integral is qdot . dL/dqdot - L and dE/dt = qdot . tau",
          "[eq4.3][tss][model]") {
  rc::prop("definition of E and power balance along the forced motion", [] {
    const Tss tss(*gen_parameters());
    const Eigen::VectorXd x = *gen_state();
    const Vec2 q = x.head<2>(), qd = x.tail<2>();
    const Vec2 tau = *asmc_test::vector_in(2, -1e4, 1e4);
    const asmc::TssTpl<AutoDiff> ad = tss.cast<AutoDiff>();

    Eigen::Matrix<AutoDiff, 2, 1> qa, va;
    for (int i = 0; i < 2; ++i) {
      qa(i) = AutoDiff(q(i), Eigen::VectorXd::Zero(2));
      va(i) = AutoDiff(qd(i), 2, i);
    }
    const AutoDiff L = ad.lagrangian(qa, va);
    const double E_def = qd.dot(Vec2(L.derivatives())) - L.value();
    const double E = tss.jacobi_integral(q, qd);
    const double scale =
        1.0 + std::abs(tss.kinetic_energy(q, qd)) + std::abs(tss.potential_energy(q));
    RC_ASSERT(std::abs(E - E_def) <= 1e-12 * scale);

    // dE/dt = dE/dq qdot + dE/dqdot qddot with qddot of the coded model must equal the
    // power of the torques: the equations of motion conserve E when tau = 0.
    const Vec2 qdd = tss.acceleration(q, qd, tau);
    const AutoDiff Edot = ad.jacobi_integral(along(q, qd), along(qd, qdd));
    const double power = qd.dot(tau);
    const double pscale = 1.0 + qd.cwiseAbs().dot(tau.cwiseAbs() + tss.gravity_terms(q).cwiseAbs() +
                                                  tss.velocity_terms(q, qd).cwiseAbs());
    RC_ASSERT(std::abs(Edot.derivatives()(0) - power) <= 1e-11 * pscale);
  });
}

TEST_CASE("(4.3) TSS drift and input matrix are the forward dynamics", "[eq4.3][tss][model]") {
  rc::prop("f + g tau = D^-1 (tau - C qdot - G)", [] {
    const Tss tss(*gen_parameters());
    const Eigen::VectorXd x = *gen_state();
    const Vec2 q = x.head<2>(), qd = x.tail<2>();
    const Vec2 tau = *asmc_test::vector_in(2, -1e4, 1e4);
    const asmc::VecN<double> x1 = vecn(q(0), q(1)), x2 = vecn(qd(0), qd(1)),
                             u = vecn(tau(0), tau(1));
    const asmc::VecN<double> a = tss.drift(x1, x2, 0.0) + tss.input_matrix(x1, 0.0) * u;
    // Independent route: solve D a = tau - C qdot - G with a general LU.
    const Mat2 D = tss.mass_matrix(q);
    const Vec2 expected =
        D.lu().solve(tau - tss.velocity_matrix(q, qd) * qd - tss.gravity_terms(q));
    const double scale =
        (tau.cwiseAbs() + tss.gravity_terms(q).cwiseAbs() + tss.velocity_terms(q, qd).cwiseAbs())
            .maxCoeff() /
        D.diagonal().minCoeff();
    for (int i = 0; i < 2; ++i) RC_ASSERT(std::abs(a(i) - expected(i)) <= 1e-13 * (1.0 + scale));
    // g = D^-1.
    const asmc::MatN<double> g = tss.input_matrix(x1, 0.0);
    RC_ASSERT((g * D - Mat2::Identity()).cwiseAbs().maxCoeff() <= 1e-15);
  });
}

TEST_CASE("(4.3) TSS equilibrium at the origin", "[eq4.3][tss][model]") {
  const Tss tss;
  const asmc::VecN<double> f = tss.drift(vecn(0, 0), vecn(0, 0), 0.0);
  CHECK(f(0) == 0.0);
  CHECK(f(1) == 0.0);
  // At rest away from the origin the gravity gradient pulls alpha back: f_1 < 0 for alpha > 0.
  CHECK(tss.drift(vecn(0.1, 0.0), vecn(0, 0), 0.0)(0) < 0.0);
}

TEST_CASE("TSS parameter validation names the parameter", "[tss][model]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* name;
    double asmc::TssParameters::*field;
    bool positive;
  };
  const Case cases[] = {{"inertia_s", &asmc::TssParameters::inertia_s, true},
                        {"inertia_y", &asmc::TssParameters::inertia_y, true},
                        {"inertia_pi", &asmc::TssParameters::inertia_pi, false},
                        {"omega_z", &asmc::TssParameters::omega_z, false},
                        {"mu", &asmc::TssParameters::mu, true},
                        {"orbit_radius", &asmc::TssParameters::orbit_radius, true},
                        {"mass", &asmc::TssParameters::mass, true},
                        {"tether_length", &asmc::TssParameters::tether_length, true}};
  for (const Case& c : cases) {
    INFO(c.name);
    const std::vector<double> bad =
        c.positive ? std::vector<double>{0.0, -1.0, nan, inf} : std::vector<double>{nan, -inf};
    for (double v : bad) {
      asmc::TssParameters p;
      p.*(c.field) = v;
      try {
        Tss tss(p);
        FAIL("accepted " << c.name << " = " << v);
      } catch (const asmc::InputError& e) {
        CHECK(std::string(e.what()).rfind(std::string(c.name) + ":", 0) == 0);
      }
    }
    if (!c.positive) {
      asmc::TssParameters p;
      p.*(c.field) = -1.0;
      CHECK_NOTHROW(Tss(p));
    }
  }
}

TEST_CASE("TSS behind the Plant interface", "[tss][model]") {
  const Tss tss;
  const std::unique_ptr<asmc::Plant> plant = asmc::make_tss_plant(tss);
  REQUIRE(plant->dof() == 2);
  CHECK(plant->coordinate_names() == std::vector<std::string>{"alpha", "beta"});
  REQUIRE(plant->has_invariant());
  const asmc::VecN<double> x1 = vecn(0.3, -0.2), x2 = vecn(0.5, 0.4);
  CHECK(plant->invariant(x1, x2) == tss.jacobi_integral(Vec2(0.3, -0.2), Vec2(0.5, 0.4)));
  CHECK(plant->drift(x1, x2, 0.0) == tss.drift(x1, x2, 0.0));
  CHECK(plant->input_matrix(x1, 0.0) == tss.input_matrix(x1, 0.0));
}

// ---- The seed's printed forms, refuted (docs/errata/tss.md) --------------------------

TEST_CASE("(4.1) the seed's printed T is not 1/2 <omega, I omega>", "[eq4.1][tss][model]") {
  const Tss tss;
  const auto& p = tss.parameters();
  const double Is = p.inertia_s, Iy = p.inertia_y, wz = p.omega_z;
  auto seed_T = [&](double a, double b, double ad, double bd) {  // (4.1) without T_CI
    return 0.5 * (Is * (ad * ad + wz * wz * std::sin(b) * std::sin(b) + ad * wz * std::sin(b)) +
                  (Iy * std::cos(a) * std::cos(a) + Is * std::sin(a) * std::sin(a)) *
                      (bd * bd + wz * wz * std::cos(b) * std::cos(b))) +
           0.25 * bd * wz * std::cos(a) * std::sin(2 * a) * (Iy - Is);
  };
  // Pure spin (qdot = 0, beta = 0, alpha = pi/2): omega = (0, wz, 0), T = 1/2 I_y wz^2.
  CHECK(tss.kinetic_energy(Vec2(kPi / 2, 0), Vec2(0, 0)) ==
        Approx(0.5 * Iy * wz * wz).epsilon(1e-14));
  // The seed gives 1/2 I_s wz^2 there (its cos^2 beta term carries J(alpha), not K(alpha)).
  CHECK(seed_T(kPi / 2, 0, 0, 0) == Approx(0.5 * Is * wz * wz).epsilon(1e-14));
  // Cross term alpha' wz sin beta: the seed's coefficient is half the right one.
  const double dT_right = tss.kinetic_energy(Vec2(0, kPi / 2), Vec2(1, 0)) -
                          tss.kinetic_energy(Vec2(0, kPi / 2), Vec2(-1, 0));
  const double dT_seed = seed_T(0, kPi / 2, 1, 0) - seed_T(0, kPi / 2, -1, 0);
  CHECK(dT_right == Approx(2 * Is * wz).epsilon(1e-14));
  CHECK(dT_seed == Approx(Is * wz).epsilon(1e-14));
}

TEST_CASE("(4.3) the seed's printed C qdot + G is not the Euler-Lagrange residual",
          "[eq4.3][tss][model]") {
  const Tss tss;
  const auto& p = tss.parameters();
  const double Is = p.inertia_s, Iy = p.inertia_y, wz = p.omega_z, mu = p.mu, r = p.orbit_radius,
               M = p.mass, l = p.tether_length, Ipi = p.inertia_pi;
  const double r3 = r * r * r;
  // At rest (qdot = 0) C qdot vanishes, so the residual is G alone. At (alpha, beta) =
  // (pi/4, 0) the right G_1 is k_alpha/2 + wz^2 (I_s - I_y)/2 (gravity gradient + centrifugal);
  // the seed's row 1 reads (mu M l^2 / r^3) sin(alpha) + ... instead.
  const double a = kPi / 4, b = 0.0;
  const Vec2 G = tss.gravity_terms(Vec2(a, b));
  const double k_alpha = mu * M * l * l / r3;
  CHECK(G(0) == Approx(0.5 * k_alpha + 0.5 * wz * wz * (Is - Iy)).epsilon(1e-13));
  const double seed_G1 = std::sin(2 * a) * (Is - Iy) * wz * wz * std::cos(b) +
                         mu * M * l * l / r3 * std::sin(a) + Is / 4 * wz * std::cos(b);
  CHECK(std::abs(seed_G1 - G(0)) > 0.1 * std::abs(G(0)));
  // Row 2 at (alpha, beta) = (0, pi/4): the right G_2 = -3 mu I_Pi / (2 r^3) (Pi_station
  // = k_beta/2 cos^2 beta, derivative -k_beta sin b cos b); the seed prints the gravity term
  // with the opposite sign and adds centrifugal terms that do not vanish at alpha = 0.
  const double a2 = 0.0, b2 = kPi / 4;
  const Vec2 G2 = tss.gravity_terms(Vec2(a2, b2));
  CHECK(G2(1) == Approx(-1.5 * mu * Ipi / r3).epsilon(1e-13));
  const double J2 = Iy * std::cos(a2) * std::cos(a2) + Is * std::sin(a2) * std::sin(a2);
  const double seed_G2_gravity = 1.5 * mu / r3 * std::sin(2 * b2) * Ipi;
  CHECK(seed_G2_gravity == Approx(-G2(1)).epsilon(1e-13));
  const double seed_G2 = 0.25 * wz * std::cos(b2) * std::sin(2 * a2) * (Iy - Is) + seed_G2_gravity +
                         0.5 * wz * wz * std::sin(b2) * (Is * std::sin(b2) - J2);
  CHECK(std::abs(seed_G2 - G2(1)) > 100.0);
  // The seed's G_1 has a term I_s wz cos(beta) / 4 without any angle factor: with it the
  // origin at rest would not be an equilibrium. The derived G vanishes there.
  CHECK(tss.gravity_terms(Vec2(0, 0)).cwiseAbs().maxCoeff() == 0.0);
  const double seed_G1_origin = Is / 4 * wz;
  CHECK(seed_G1_origin > 1000.0);
  // Velocity terms at q = 0, qdot = (0, 1): the right (C qdot)_1 is the gyroscopic
  // g12 = wz (I_s + (I_s - I_y)) = 14000 N m per rad/s; the seed's row 1 of C gives
  // 1/2 wz (I_y - I_s) = -2000.
  const Vec2 c = tss.velocity_terms(Vec2(0, 0), Vec2(0, 1));
  CHECK(c(0) == Approx(wz * (2 * Is - Iy)).epsilon(1e-14));
  const double seed_c1 = 0.5 * wz * (Iy - Is) * std::cos(0.0) * std::cos(0.0);
  CHECK(std::abs(seed_c1 - c(0)) > 10000.0);
}
