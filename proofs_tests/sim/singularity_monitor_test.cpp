// SPDX-License-Identifier: GPL-3.0-or-later
// The singularity monitor of hexapod runs (issue 5): its columns against the full analyser,
// its events against profiles with known crossings, the path deviation against constructed
// offsets, and the analyser-driven eps of the regularized SMC (2.23) in a closed loop.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>

#include "asmc/control/controllers.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/sim/singularity_monitor.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/epsilon_policy.hpp"

using namespace asmc;
namespace sg = asmc::singularity;

namespace {

Recording pose_recording(const std::vector<VecN<double>>& poses, double dt) {
  Recording rec({"t", "X", "Y", "Z", "phi1", "phi2", "phi3"});
  for (std::size_t i = 0; i < poses.size(); ++i) {
    Eigen::VectorXd row(7);
    row << dt * static_cast<double>(i), poses[i];
    rec.append(row);
  }
  return rec;
}

VecN<double> rolled(double roll) {
  VecN<double> q(6);
  q << 0, 0, 0.4036, roll, 0, 0;
  return q;
}

}  // namespace

TEST_CASE("singularity monitor: columns equal the full analyser along a roll through det W = 0",
          "[sim][singularity]") {
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  // roll 0.55 -> 0.75 rad crosses the mechanism singular roll ~0.657 of the telescope hexapod
  std::vector<VecN<double>> poses;
  for (int i = 0; i <= 200; ++i) poses.push_back(rolled(0.55 + 0.001 * i));
  Recording rec = pose_recording(poses, 0.01);
  const std::vector<double> thresholds{0.1, 0.02};
  annotate_singularity({h, L, thresholds, {}}, rec);
  REQUIRE(rec.has("W_sigma_min"));
  REQUIRE_FALSE(rec.has("path_deviation"));
  double det_min = 1e300, det_max = -1e300;
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    const auto a = sg::analyse_pose(h, poses[i], L);
    const double s = rec.at(i, rec.index("W_sigma_min"));
    CHECK(s == Approx(a.sigma_min).margin(1e-9));
    CHECK(rec.at(i, rec.index("W_det")) == Approx(a.det).margin(1e-12));
    if (a.sigma_min > 1e-6) CHECK(rec.at(i, rec.index("W_condition")) == Approx(a.condition));
    int below = 0;
    for (double th : thresholds) below += a.sigma_min < th;
    CHECK(rec.at(i, rec.index("near_singular")) == below);
    det_min = std::min(det_min, a.det);
    det_max = std::max(det_max, a.det);
  }
  CHECK(det_min < 0);  // the path does cross the locus
  CHECK(det_max > 0);
  const SingularityTrace tr = trace_singularity(rec, thresholds);
  CHECK(tr.sigma_min < 1e-2);
  // each threshold: crossed below, then above (the singular pose is passed), in time order
  REQUIRE(tr.events.size() == 4);
  CHECK(tr.events[0].threshold == 0.1);
  CHECK(tr.events[0].entering);
  CHECK(tr.events[1].threshold == 0.02);
  CHECK(tr.events[1].entering);
  CHECK_FALSE(tr.events[2].entering);
  CHECK_FALSE(tr.events[3].entering);
  for (const auto& e : tr.events) {
    // the pose at the event time (the roll is linear in t) has sigma_min at the threshold,
    // up to the interpolation error over one record interval (0.001 rad)
    const auto a = sg::analyse_pose(h, rolled(0.55 + 0.1 * e.t), L);
    CHECK(a.sigma_min == Approx(e.threshold).margin(2e-3));
  }
}

TEST_CASE("singularity monitor: events of a piecewise-linear sigma_min profile are exact",
          "[sim][singularity]") {
  Recording rec({"t", "W_sigma_min", "W_condition"});
  // sigma = |t - 1| + 0.1 on t = 0, 0.1, ..., 2 (rows hit the vertex): crossings of 0.5 at
  // t = 0.6 and 1.4; 0.15 is crossed at 0.95 and 1.05; 1.2 is above only at the start
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    Eigen::VectorXd row(3);
    row << t, std::abs(t - 1) + 0.1, 1.0;
    rec.append(row);
  }
  const SingularityTrace tr = trace_singularity(rec, {0.5, 0.15, 1.2});
  REQUIRE(tr.events.size() == 5);
  CHECK(tr.events[0].t == 0.0);  // starts below 1.2
  CHECK(tr.events[0].threshold == 1.2);
  CHECK(tr.events[0].entering);
  CHECK(tr.events[0].sigma_min == Approx(1.1));
  const double expected[] = {0.6, 0.95, 1.05, 1.4};
  for (int k = 0; k < 4; ++k) {
    CHECK(tr.events[static_cast<std::size_t>(k + 1)].t == Approx(expected[k]).epsilon(1e-12));
    CHECK(tr.events[static_cast<std::size_t>(k + 1)].entering == (k < 2));
  }
  CHECK(tr.sigma_min == Approx(0.1));
  CHECK(tr.t_sigma_min == Approx(1.0));
}

TEST_CASE("singularity monitor: path deviation of a constructed offset from the segment",
          "[sim][singularity]") {
  rc::prop("deviation = length of an offset orthogonal to the segment", [] {
    const double L = *rc::gen::inRange(1, 2000) / 1000.0;
    auto coord = [] { return *rc::gen::inRange(-1000, 1000) / 1000.0; };
    VecN<double> a(6), b(6), n(6);
    for (int k = 0; k < 6; ++k) {
      a(k) = coord();
      b(k) = coord();
      n(k) = coord();
    }
    Eigen::Matrix<double, 6, 1> scale;
    scale << 1, 1, 1, L, L, L;
    const Eigen::Matrix<double, 6, 1> d = (b - a).cwiseProduct(scale);
    RC_PRE(d.norm() > 1e-3);
    Eigen::Matrix<double, 6, 1> ns = n.cwiseProduct(scale);
    ns -= ns.dot(d) / d.squaredNorm() * d;  // orthogonal to the segment in the scaled metric
    const double s = *rc::gen::inRange(0, 1000) / 1000.0;
    const VecN<double> q = a + s * (b - a) + VecN<double>(ns.cwiseQuotient(scale));
    RC_ASSERT(std::abs(path_deviation(q, a, b, L) - ns.norm()) <= 1e-12 * (1 + ns.norm()));
    // beyond the end b, the distance is to b
    const VecN<double> beyond = b + 0.5 * (b - a);
    RC_ASSERT(std::abs(path_deviation(beyond, a, b, L) - 0.5 * d.norm()) <= 1e-12 * d.norm());
  });
}

TEST_CASE("(2.23) the regularized SMC's eps is the analyser's policy at the recorded pose",
          "[sim][singularity][eq2.23]") {
  HexapodParameters p;
  const Hexapod h(p);
  const auto plant = make_hexapod_plant(p, "test");
  const double L = p.geometry.characteristic_length();
  sg::EpsilonLaw law;
  law.threshold = 0.3;
  law.eps_min = 0;
  law.eps_max = 1e-3;
  RegularizedConfig c;
  c.c = Eigen::VectorXd::Constant(6, 0.5);
  c.x1_target = rolled(0.50);
  c.rho = 0.2;
  c.xi_plus = 0;
  c.k_max = 1.0;
  c.epsilon = sg::sigma_min_epsilon(h, L, law);
  const RegularizedSmcController ctrl(*plant, c);
  SimProblem prob;
  prob.plant = plant.get();
  prob.controller = &ctrl;
  prob.x0 = Eigen::VectorXd::Zero(12);
  prob.x0.head(6) = rolled(0.62);  // sigma_min ~ 0.14: eps > 0
  SimSettings s;
  s.t_end = 0.2;
  s.h = 1e-3;
  s.abs_tol = s.rel_tol = 1e-9;
  const SimResult r = simulate_monitored(prob, s, {h, L, {0.3}, c.x1_target});
  REQUIRE_FALSE(r.diverged);
  const auto eps = r.recording.column("eps"), sigma = r.recording.column("W_sigma_min");
  int positive = 0;
  for (Eigen::Index i = 0; i < eps.size(); ++i) {
    CHECK(eps(i) == Approx(law(sigma(i))).margin(1e-15));
    positive += eps(i) > 0;
  }
  CHECK(positive == eps.size());  // the whole run is below the threshold
  // started on the path: the deviation is zero at t = 0 and stays small
  CHECK(r.recording.column("path_deviation")(0) == 0.0);
}
