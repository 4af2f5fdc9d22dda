// SPDX-License-Identifier: GPL-3.0-or-later
/// The TSS under Boost.Odeint: conservation of the Jacobi integral by the free motion and
/// the convergence orders of RK4 and Dormand-Prince (fixed step) on (4.3).
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_resize.hpp>
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <cmath>
#include <vector>

#include "asmc/model/tss.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace odeint = boost::numeric::odeint;
// Dynamic-size state, as in sim/: fixed-size Eigen states trip GCC 12's
// -Wmaybe-uninitialized inside odeint's stepper copies.
using State = Eigen::VectorXd;
using Dopri5 =
    odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;
using Rk4 = odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra>;

/// Free, undisturbed TSS (tau = 0): x = (alpha, beta, alpha', beta').
struct FreeTss {
  const asmc::Tss& tss;
  void operator()(const State& x, State& dxdt, double t) const {
    asmc::VecN<double> x1(2), x2(2);
    x1 << x(0), x(1);
    x2 << x(2), x(3);
    const asmc::VecN<double> f = tss.drift(x1, x2, t);
    dxdt << x(2), x(3), f(0), f(1);
  }
};

double energy(const asmc::Tss& tss, const State& x) {
  return tss.jacobi_integral(asmc::Tss::Vec2(x(0), x(1)), asmc::Tss::Vec2(x(2), x(3)));
}

/// Reference solution at t_end by tight adaptive Dormand-Prince.
State reference(const asmc::Tss& tss, State x, double t_end) {
  odeint::integrate_adaptive(odeint::make_controlled(1e-15, 1e-15, Dopri5()), FreeTss{tss}, x, 0.0,
                             t_end, 1e-4);
  return x;
}

template <class Stepper>
double fixed_step_error(const asmc::Tss& tss, const State& x0, double t_end, int n,
                        const State& ref) {
  Stepper stepper;
  State x = x0;
  const double h = t_end / n;
  for (int k = 0; k < n; ++k) stepper.do_step(FreeTss{tss}, x, k * h, h);
  return (x - ref).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("(4.3) TSS Jacobi integral is conserved by the free motion", "[eq4.3][tss][model]") {
  const asmc::Tss tss;
  State x(4);
  x << 0.3, 0.2, 0.5, -0.4;
  const double E0 = energy(tss, x);
  // The state is far from E = 0, so the relative drift is meaningful.
  REQUIRE(std::abs(E0) > 1e3);
  std::vector<double> times;
  for (int k = 0; k <= 1000; ++k) times.push_back(0.1 * k);
  double max_drift = 0.0;
  std::size_t samples = 0;
  odeint::integrate_times(odeint::make_dense_output(1e-13, 1e-13, Dopri5()), FreeTss{tss}, x,
                          times.begin(), times.end(), 1e-3, [&](const State& s, double) {
                            max_drift = std::max(max_drift, std::abs(energy(tss, s) - E0));
                            ++samples;
                          });
  REQUIRE(samples == times.size());
  INFO("max |E(t) - E(0)| / |E(0)| over 100 s = " << max_drift / std::abs(E0));
  CHECK(max_drift / std::abs(E0) < 1e-9);
  // The motion is not trivial: the state left its start (so E is tested on a real orbit).
  CHECK(std::abs(x(0) - 0.3) + std::abs(x(1) - 0.2) > 1e-3);
}

TEST_CASE("(4.3) odeint RK4 and Dormand-Prince show orders 4 and 5 on the TSS",
          "[eq4.3][tss][model]") {
  const asmc::Tss tss;
  State x0(4);
  x0 << 0.3, 0.2, 0.5, -0.4;
  const double t_end = 1.0;
  const State ref = reference(tss, x0, t_end);
  SECTION("runge_kutta4: error ratio ~ 2^4 when halving h") {
    for (int n : {100, 200}) {
      const double e1 = fixed_step_error<Rk4>(tss, x0, t_end, n, ref);
      const double e2 = fixed_step_error<Rk4>(tss, x0, t_end, 2 * n, ref);
      INFO("n = " << n << " errors " << e1 << " " << e2 << " ratio " << e1 / e2);
      CHECK(e1 / e2 > 13.0);
      CHECK(e1 / e2 < 19.0);
    }
  }
  SECTION("runge_kutta_dopri5 as fixed step: error ratio ~ 2^5 when halving h") {
    for (int n : {100, 200}) {
      const double e1 = fixed_step_error<Dopri5>(tss, x0, t_end, n, ref);
      const double e2 = fixed_step_error<Dopri5>(tss, x0, t_end, 2 * n, ref);
      INFO("n = " << n << " errors " << e1 << " " << e2 << " ratio " << e1 / e2);
      CHECK(e1 / e2 > 24.0);
      CHECK(e1 / e2 < 42.0);
    }
  }
}
