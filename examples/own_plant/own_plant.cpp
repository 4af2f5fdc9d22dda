// SPDX-License-Identifier: GPL-3.0-or-later
// A damped pendulum defined here, outside asmc, as a SecondOrderAffinePlant templated on
// the scalar: simulated under conventional SMC (2.4) and its sliding existence certified on
// a box by the interval verifier. Exit 0 only when both succeed (README.md).
//
//   q'' = -(grav/l) sin q - b/(m l^2) q' + 1/(m l^2) u + xi,   |xi| <= L.
#include <cmath>
#include <cstdio>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/law_controller.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/model/plant.hpp"
#include "asmc/sim/simulate.hpp"

namespace {

// The plant (2.1) with n = 1: coefficients in Scalar, evaluated in Scalar (double for the
// simulator, intervals and interval autodiff for the verifier).
template <class Scalar_>
struct PendulumTpl {
  using Scalar = Scalar_;
  Scalar m{1.0}, l{0.5}, grav{9.81}, b{0.1};

  int dof() const { return 1; }
  asmc::VecN<Scalar> drift(const asmc::VecN<Scalar>& x1, const asmc::VecN<Scalar>& x2,
                           const Scalar&) const {
    using std::sin;
    asmc::VecN<Scalar> f(1);
    f(0) = -(grav / l) * sin(x1(0)) - b * x2(0) / (m * l * l);
    return f;
  }
  asmc::MatN<Scalar> input_matrix(const asmc::VecN<Scalar>&, const Scalar&) const {
    asmc::MatN<Scalar> g(1, 1);
    g(0, 0) = Scalar(1.0) / (m * l * l);
    return g;
  }
  template <class S>
  PendulumTpl<S> cast() const {
    return {S(m), S(l), S(grav), S(b)};
  }
};
static_assert(asmc::SecondOrderAffinePlant<PendulumTpl<double>>);

// The pure law (2.4): u = -k g^{-1} Sign(sigma), sigma = x2 + c x1, nothing cancelled, so
// it slides only where k > |c x2 + f| + L. On the box below the largest |c x2 + f| + L is
// (c - b/(m l^2)) 2 + (grav/l) sin 1 + L = 20.71: k = 22 is certified, k = 20 refuted.
constexpr double kC = 2.0, kGain = 22.0, kLowGain = 20.0, kBoundL = 1.0;

asmc::ConventionalSmcLaw make_law() {
  asmc::ConventionalSmcLaw law;
  law.c = asmc::VecN<double>::Constant(1, kC);
  law.x1_target = asmc::VecN<double>::Zero(1);
  law.gain_mode = asmc::SmcGainMode::Fixed;
  law.k = kGain;
  law.cancel_known = false;
  return law;
}

// Simulation, sampled at h with a sinusoidal disturbance of amplitude L: tracks when the
// run completes and |sigma| stays within the sampled-sign band 2 k h over the last second.
bool simulate_tracks() {
  const asmc::PlantAdapter<PendulumTpl<double>> plant(PendulumTpl<double>{}, {"q"});
  const asmc::ConventionalSmcLaw law = make_law();
  const asmc::LawController<asmc::ConventionalSmcLaw> controller(plant, law);
  asmc::SimProblem problem;
  problem.plant = &plant;
  problem.controller = &controller;
  asmc::SinusoidDisturbance xi;
  xi.amplitude = kBoundL;
  xi.frequency = 3.0;
  problem.disturbance = xi;
  problem.x0 = Eigen::Vector2d(0.8, 0.0);
  asmc::SimSettings settings;
  settings.t_end = 5.0;
  settings.h = 1e-3;
  const asmc::SimResult r = asmc::simulate(problem, settings);

  const asmc::Recording& rec = r.recording;
  const Eigen::VectorXd t = rec.column("t");
  const Eigen::VectorXd sigma = rec.column(law.signal_names().front());
  double tail = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i)
    if (t(i) >= settings.t_end - 1.0) tail = std::max(tail, std::abs(sigma(i)));
  const double band = 2.0 * kGain * settings.h;
  const bool ok = !r.diverged && r.message.empty() && r.t_final >= settings.t_end - 1e-9 &&
                  tail <= band && std::abs(r.x_final(0)) < 0.05;
  std::printf(
      "simulation: t_final = %g s, q(T) = %.3g rad, max |sigma| over the last second = "
      "%.3g (band 2 k h = %.3g)%s%s -> %s\n",
      r.t_final, r.x_final(0), tail, band, r.diverged ? ", diverged: " : "", r.message.c_str(),
      ok ? "tracks" : "FAILS");
  return ok;
}

// The verifier's plant factory: the pendulum in the box's scalar (no plant parameters vary).
struct PendulumFactory {
  template <class S>
  PendulumTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return PendulumTpl<double>{}.cast<S>();
  }
};

// Sliding existence (2.4), s sigma' < 0 on each sign branch, over the box
// q in [-1, 1], q' in [-2, 2], xi in [-L, L] at the gain k.
asmc::lyapunov::BnbResult verify_sliding(double k) {
  using namespace asmc::lyapunov;
  SmcMargins<PendulumFactory> margins;
  margins.n = 1;
  margins.claim = SmcClaim::SlidingExistence;
  margins.law.c = Eigen::VectorXd::Constant(1, kC);
  margins.law.x1_target = Eigen::VectorXd::Zero(1);
  margins.law.gain_from_bound = false;
  margins.law.cancel_known = false;
  margins.law.gain_param = 0;
  asmc::IntervalVector box(4);
  box << asmc::Interval(-1.0, 1.0), asmc::Interval(-2.0, 2.0), asmc::Interval(-kBoundL, kBoundL),
      asmc::Interval(k);
  const MarginProperty<SmcMargins<PendulumFactory>> property(
      margins, "(2.4) sliding existence, pendulum", smc_variable_names(1, {"k"}, {"q"}), box, true);
  BnbSettings settings;
  settings.keep_leaves = false;
  settings.stop_at_counterexample = true;
  const BnbResult r = verify(property, settings);
  std::printf("verifier, k = %g: %s, %ld boxes, certified fraction %.6g", k,
              to_string(r.verdict).c_str(), r.boxes, r.certified_fraction);
  if (r.counterexample)
    std::printf(", counterexample q = %.4g, q' = %.4g, xi = %.4g", r.counterexample->point(0),
                r.counterexample->point(1), r.counterexample->point(2));
  std::printf("\n");
  return r;
}

// Certified at the simulated gain; refuted, with a counterexample, just below the threshold
// (the check can fail).
bool sliding_certified() {
  using asmc::lyapunov::Verdict;
  const bool certified = verify_sliding(kGain).verdict == Verdict::Certified;
  const asmc::lyapunov::BnbResult low = verify_sliding(kLowGain);
  return certified && low.verdict == Verdict::Refuted && low.counterexample.has_value();
}

}  // namespace

int main() {
  const bool tracks = simulate_tracks();
  const bool certified = sliding_certified();
  return tracks && certified ? 0 : 1;
}
