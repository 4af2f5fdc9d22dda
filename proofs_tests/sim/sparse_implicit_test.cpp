// SPDX-License-Identifier: GPL-3.0-or-later
/// The sparse Rosenbrock stepper (sim/sparse_implicit.hpp): order 2 on a stiff linear system
/// with a known solution, one symbolic analysis for the whole run, error control that tracks
/// the tolerance, and on the flexible tether: conservation of the Jacobi integral (undamped,
/// uncontrolled) to the integrator's tolerance and tension-only (slack) behaviour.
#include <cmath>
#include <vector>

#include "asmc/model/flexible_tether.hpp"
#include "asmc/sim/sparse_implicit.hpp"
#include "asmc/sim/tether_run.hpp"
#include "asmc_test/rc.hpp"

namespace {

using Sparse = asmc::SparseOdeSystem::Sparse;

/// x' = A x: an oscillator (omega = 3) and two stiff decays (-1e4, -1e7) coupled to it.
asmc::SparseOdeSystem stiff_linear() {
  std::vector<Eigen::Triplet<double, int>> t{{0, 1, 3.0},  {1, 0, -3.0}, {2, 2, -1e4}, {2, 0, 1e4},
                                             {3, 3, -1e7}, {3, 2, 1e7},  {0, 0, 0.0},  {1, 1, 0.0}};
  Sparse a(4, 4);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  asmc::SparseOdeSystem s;
  s.pattern = a;
  s.rhs = [a](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = a * x; };
  s.jacobian = [a](double, const Eigen::VectorXd&, Sparse& J) { J = a; };
  return s;
}

Eigen::VectorXd run(asmc::SparseRosenbrock& stepper, const Eigen::VectorXd& x0, double h, int n) {
  Eigen::VectorXd x = x0, next;
  for (int i = 0; i < n; ++i) {
    stepper.step(i * h, x, h, next, 1.0, 0.0);
    x = next;
  }
  return x;
}

asmc::FlexibleTether tether(int n, double omega_z) {
  asmc::FlexibleTetherParameters p;
  p.segments = n;
  p.omega_z = omega_z;
  return asmc::FlexibleTether(p);
}

asmc::SparseOdeSystem tether_system(const asmc::FlexibleTether& m) {
  asmc::SparseOdeSystem s;
  s.pattern = m.jacobian_pattern();
  s.rhs = [&m](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { m.derivative(x, dx); };
  s.jacobian = [&m](double, const Eigen::VectorXd& x, Sparse& J) { m.jacobian(x, J); };
  return s;
}

}  // namespace

TEST_CASE("ROS2 on KLU: second order on a stiff linear system", "[sim][sparse]") {
  asmc::SparseRosenbrock stepper(stiff_linear());
  const Eigen::VectorXd x0 = Eigen::Vector4d(1, 0, 0, 0);
  // The stiff components follow the oscillator (x2 ~ x0, x3 ~ x2) after the transient; the
  // smooth part has the exact solution x0 = cos 3t, x1 = -sin 3t.
  const double t = 1.0;
  std::vector<double> err;
  for (int n : {100, 200, 400}) {
    const Eigen::VectorXd x = run(stepper, x0, t / n, n);
    err.push_back(std::hypot(x(0) - std::cos(3 * t), x(1) + std::sin(3 * t)));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[0] / err[1] == Approx(4).epsilon(0.15));
  CHECK(err[1] / err[2] == Approx(4).epsilon(0.15));
  // L-stability: with h 1e5 times the fastest time scale the stiff parts stay bounded.
  const Eigen::VectorXd x = run(stepper, Eigen::Vector4d(1, 0, 5, -5), 0.01, 100);
  CHECK(std::abs(x(2) - x(0)) < 1e-2);
  CHECK(std::abs(x(3) - x(2)) < 1e-2);
}

TEST_CASE("ROS2 on KLU: error control tracks the tolerance, one symbolic analysis",
          "[sim][sparse]") {
  asmc::SparseRosenbrock stepper(stiff_linear());
  std::vector<double> err;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    asmc::SparseImplicitSettings s;
    s.t_end = 2.0;
    s.abs_tol = tol;
    s.rel_tol = tol;
    int observed = 0;
    const auto r =
        asmc::integrate_sparse_implicit(stepper, Eigen::Vector4d(1, 0, 1, 1), 0.0, s,
                                        [&](double, const Eigen::VectorXd&) { ++observed; });
    REQUIRE_FALSE(r.failed);
    CHECK(r.t == 2.0);
    CHECK(observed == r.counters.steps + 1);
    CHECK(r.counters.symbolic_analyses == 1);
    CHECK(r.counters.factorizations >= r.counters.steps);
    err.push_back(std::hypot(r.x(0) - std::cos(6.0), r.x(1) + std::sin(6.0)));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[1] < err[0] / 10);
  CHECK(err[2] < err[1] / 10);
  CHECK(err[2] < 1e-5);
}

TEST_CASE("ROS2 on KLU: record instants are hit exactly", "[sim][sparse]") {
  asmc::SparseRosenbrock stepper(stiff_linear());
  asmc::SparseImplicitSettings s;
  s.t_end = 1.0;
  s.record_every = 0.125;
  std::vector<double> times;
  asmc::integrate_sparse_implicit(stepper, Eigen::Vector4d(1, 0, 0, 0), 0.0, s,
                                  [&](double t, const Eigen::VectorXd&) { times.push_back(t); });
  REQUIRE(times.size() == 9);
  for (std::size_t i = 0; i < times.size(); ++i) CHECK(times[i] == 0.125 * double(i));
}

TEST_CASE("flexible tether: Jacobi integral conserved to the integrator's tolerance",
          "[sim][sparse][tether]") {
  const auto m = tether(6, 2.0);
  asmc::SparseRosenbrock stepper(tether_system(m));
  const Eigen::VectorXd x0 =
      asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0.1, 0.05, 0.2, -0.1));
  const double e0 = m.jacobi_integral(x0);
  std::vector<double> drift;
  for (double tol : {1e-6, 1e-8}) {
    asmc::SparseImplicitSettings s;
    s.t_end = 3.0;
    s.abs_tol = tol;
    s.rel_tol = tol;
    double worst = 0;
    const auto r =
        asmc::integrate_sparse_implicit(stepper, x0, 0.0, s, [&](double, const Eigen::VectorXd& x) {
          worst = std::max(worst, std::abs(m.jacobi_integral(x) - e0) / std::abs(e0));
        });
    REQUIRE_FALSE(r.failed);
    drift.push_back(worst);
  }
  INFO("relative drift " << drift[0] << " " << drift[1]);
  CHECK(drift[0] < 1e2 * 1e-6);
  CHECK(drift[1] < 1e2 * 1e-8);
  CHECK(drift[1] < drift[0] / 10);
}

TEST_CASE("flexible tether: a slack segment lets the docking module fly freely",
          "[sim][sparse][tether]") {
  // No spin: the tether hangs nearly unstretched; the module is thrown towards the carrier
  // at 10 m/s, so its segment goes slack. While slack the module is a free particle of the
  // orbital frame: its own Jacobi integral m (|v|^2 - w0^2 (3 x^2 - z^2)) / 2 is conserved
  // and the slack segment's tension is exactly zero.
  const auto m = tether(4, 0.0);
  asmc::SparseRosenbrock stepper(tether_system(m));
  Eigen::VectorXd x0 = asmc::flexible_tether_initial_state(m, Eigen::Vector4d(0.2, 0.1, 0, 0));
  const Eigen::Vector3d e = m.end_vector(x0).normalized();
  x0.segment<3>(6 * 4 + 3) = -10.0 * e + Eigen::Vector3d(0, 1.0, 0.5);
  const double w0 = m.orbital_rate();
  auto module_energy = [&](const Eigen::VectorXd& x) {
    const Eigen::Vector3d r = x.segment<3>(24), v = x.segment<3>(27);
    return 0.5 * (v.squaredNorm() - w0 * w0 * (3 * r(0) * r(0) - r(2) * r(2)));
  };
  const double e0 = module_energy(x0);
  const Eigen::Vector3d r0 = x0.segment<3>(24);
  const double scale =
      0.5 * (x0.segment<3>(27).squaredNorm() + w0 * w0 * (3 * r0(0) * r0(0) + r0(2) * r0(2)));
  asmc::SparseImplicitSettings s;
  s.t_end = 20.0;
  s.rel_tol = 1e-8;
  s.abs_tol = 1e-8;
  s.record_every = 0.5;
  int slack_samples = 0;
  double worst = 0;
  const auto r =
      asmc::integrate_sparse_implicit(stepper, x0, 0.0, s, [&](double t, const Eigen::VectorXd& x) {
        if (t > 0 && m.tensions(x)(3) == 0.0) ++slack_samples;
        worst = std::max(worst, std::abs(module_energy(x) - e0) / scale);
      });
  REQUIRE_FALSE(r.failed);
  CHECK(slack_samples == 40);  // slack after t = 0 to the end (the module moves 200 m of 500)
  CHECK(worst < 1e-6);
}

TEST_CASE("flexible tether: end-body angles converge to the rigid rod as E grows",
          "[sim][sparse][tether]") {
  // Tilted out of plane and moving out of plane, spinning at omega_z = 2 rad/s (Table 1).
  const Eigen::Vector4d angles(0.0, 0.1, 0.0, 0.2);
  asmc::TetherRunSettings s;
  s.integrator.t_end = 0.5;
  s.integrator.record_every = 0.01;
  s.integrator.rel_tol = 1e-8;
  s.rigid_reference = false;  // the study turns it on
  const auto runs = asmc::run_tether_convergence(asmc::FlexibleTetherParameters{}, angles, s,
                                                 {1e9, 1e11}, {2, 3});
  REQUIRE(runs.size() == 4);
  for (std::size_t k = 0; k < runs.size(); ++k) {  // E the slower index
    CHECK(runs[k].elastic_modulus == (k < 2 ? 1e9 : 1e11));
    CHECK(runs[k].segments == (k % 2 == 0 ? 2 : 3));
    CHECK(runs[k].result.recording.rows() == 0);  // dropped: a study keeps the numbers
  }
  for (std::size_t n = 0; n < 2; ++n) {
    const auto &soft = runs[n].result, &stiff = runs[n + 2].result;
    INFO("N = " << runs[n].segments << ": alpha " << soft.max_alpha_error << " -> "
                << stiff.max_alpha_error << ", beta " << soft.max_beta_error << " -> "
                << stiff.max_beta_error);
    REQUIRE(soft.max_beta_error > 0);  // the rigid reference ran
    // The elastic deviation scales like the static strain, 1/E: two decades of E, at least 30x.
    CHECK(stiff.max_alpha_error < soft.max_alpha_error / 30);
    CHECK(stiff.max_beta_error < soft.max_beta_error / 30);
    CHECK(stiff.max_alpha_error < 1e-4);
    CHECK(stiff.max_beta_error < 1e-4);
  }
}
