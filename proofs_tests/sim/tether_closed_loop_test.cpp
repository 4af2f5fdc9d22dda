// SPDX-License-Identifier: GPL-3.0-or-later
/// A controller designed on the rigid model (4.3) closing the loop around the flexible tether
/// (sim/tether_closed_loop.hpp, docs/flexible-tether.md "Closed loop"): with the tether matched
/// to the design inertia and growing axial stiffness, the sampled flexible loop tends to the
/// same controller on the rigid rod (RigidTether as the affine plant (2.1)).
#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/tether_closed_loop.hpp"
#include "asmc_test/rc.hpp"

namespace {

asmc::SimSettings sampled(double t_end) {
  asmc::SimSettings s;
  s.t_end = t_end;
  s.h = 1e-3;
  s.abs_tol = 1e-11;
  s.rel_tol = 1e-11;
  return s;
}

/// The 5.1.1 loop (c = 1, k = L + rho, rho = 5, x1* = (5, 0), xi = sin(10 t)), with a boundary
/// layer so the law is Lipschitz and nearby plants give nearby sample sequences.
asmc::SmcConfig smc_5_1_1() {
  asmc::SmcConfig c;
  c.c = Eigen::Vector2d(1, 1);
  c.x1_target = Eigen::Vector2d(5, 0);
  c.rho = 5;
  c.bound_L = std::sqrt(2.0);
  c.boundary_layer = 0.05;
  return c;
}

double max_angle_difference(const asmc::Recording& a, const asmc::Recording& b) {
  REQUIRE(a.rows() == b.rows());
  double worst = 0;
  for (const char* c : {"alpha", "beta"})
    worst = std::max(worst, (a.column(c) - b.column(c)).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

TEST_CASE("(4.3) SMC on the flexible tether: the stiff matched loop tends to the rigid-rod loop",
          "[tether][sim][closed_loop]") {
  const asmc::Tss tss;  // Table 1: the design model, I_s = 5000
  const auto design = asmc::make_tss_plant(tss);
  const asmc::ConventionalSmcController smc(*design, smc_5_1_1());
  asmc::SimProblem problem{
      design.get(), &smc, asmc::SinusoidDisturbance{}, {}, Eigen::Vector4d(0.2, 0.1, 0.0, 0.0)};
  asmc::FlexibleTetherParameters p;
  p.segments = 1;  // the dumbbell: axial flexibility only (docs: N > 1 bends as a string)
  p.carrier_mass = tss.parameters().mass;
  p = asmc::with_rod_inertia(p, tss.parameters().inertia_s);
  const asmc::FlexibleTether matched(p);
  REQUIRE(matched.rod_inertia() == Approx(5000).epsilon(1e-12));
  const asmc::PlantAdapter<asmc::RigidTether> rod(
      asmc::RigidTether(matched.orbital_rate(), p.omega_z, matched.rod_inertia()),
      {"alpha", "beta"});
  asmc::SimProblem rigid_problem = problem;
  rigid_problem.plant = &rod;
  const asmc::SimResult rigid = asmc::simulate(rigid_problem, sampled(0.5));
  REQUIRE_FALSE(rigid.diverged);
  std::vector<double> difference;
  for (double e : {1e9, 1e10, 1e11}) {
    asmc::FlexibleLoopSettings loop;
    loop.tether = p;
    loop.tether.elastic_modulus = e;
    loop.abs_tol = 1e-9;
    loop.rel_tol = 1e-9;
    const asmc::SimResult flex = asmc::simulate_flexible(problem, sampled(0.5), loop);
    REQUIRE_FALSE(flex.diverged);
    difference.push_back(max_angle_difference(flex.recording, rigid.recording));
  }
  INFO("max angle difference at E = 1e9, 1e10, 1e11: " << difference[0] << ", " << difference[1]
                                                       << ", " << difference[2]);
  // The rigid loop turns alpha by about a radian in this half second; the elastic stretch
  // (strain T / EA) is the only difference, so it falls about tenfold per decade of E.
  const double motion = (rigid.recording.column("alpha").array() - 0.2).abs().maxCoeff();
  CHECK(motion > 0.3);
  CHECK(difference[1] < 0.3 * difference[0]);
  CHECK(difference[2] < 0.3 * difference[1]);
  CHECK(difference[2] < 0.01 * motion);
}
