// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/filippov/regularization.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "asmc/common/errors.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc::filippov {

namespace {
namespace odeint = boost::numeric::odeint;
using Stepper = odeint::runge_kutta_dopri5<Vec, double, Vec, double, odeint::vector_space_algebra>;

void require(const DiscontinuousSystem& sys, const Vec& x0, double width, double t0, double t_end) {
  if (!sys.has_inputs() || sys.surface_count() != 1)
    throw InputError("regularization", "needs the input form f(x, u) and exactly one surface");
  if (!(width > 0)) throw InputError("regularization.widths", "must be positive");
  if (!(t_end > t0)) throw InputError("t_end", "must be greater than t0");
  if (x0.size() != sys.dimension()) throw InputError("x0", "wrong dimension");
}
}  // namespace

RegularizedResult integrate_hysteresis(const DiscontinuousSystem& sys, const Vec& x0, double delta,
                                       double t0, double t_end, double tol) {
  require(sys, x0, delta, t0, t_end);
  RegularizedResult r;
  Vec h;
  sys.surfaces(t0, x0, h);
  unsigned side = h(0) > 0 ? 1u : 0u;
  auto rhs = [&](const Vec& x, Vec& dx, double t) {
    ++r.rhs_calls;
    sys.field(t, x, side, dx);
  };
  const double max_dt = (t_end - t0) / 100.0;
  auto dense = odeint::make_dense_output(tol, tol, max_dt, Stepper());
  dense.initialize(x0, t0, std::min(1e-4, max_dt));
  double t = t0;
  Vec x = x0, xt(x0.size());
  while (t < t_end) {
    const auto [a, b] = dense.do_step(rhs);
    ++r.steps;
    const double e = std::min(b, t_end);
    // witness: distance to the switching threshold of the current side
    auto g = [&](double ts) {
      dense.calc_state(ts, xt);
      Vec hh;
      sys.surfaces(ts, xt, hh);
      return side ? hh(0) + delta : delta - hh(0);
    };
    const double ga = g(a), gb = g(e);
    if (gb < 0 && ga > 0) {
      boost::uintmax_t iters = 200;
      auto root = boost::math::tools::toms748_solve(
          g, a, e, ga, gb, boost::math::tools::eps_tolerance<double>(52), iters);
      t = root.second;
      dense.calc_state(t, x);
      side ^= 1u;
      ++r.switches;
      dense.initialize(x, t, std::min(dense.current_time_step(), max_dt));
      continue;
    }
    t = e;
    dense.calc_state(t, x);
  }
  r.x_final = x;
  return r;
}

RegularizedResult integrate_boundary_layer(const DiscontinuousSystem& sys, const Vec& x0,
                                           double eps, double t0, double t_end, double tol) {
  require(sys, x0, eps, t0, t_end);
  RegularizedResult r;
  auto rhs = [&](const Vec& x, Vec& dx, double t) {
    ++r.rhs_calls;
    Vec h;
    sys.surfaces(t, x, h);
    Vec l = Vec::Constant(1, (1.0 + sat(h(0) / eps)) / 2.0);
    sys.blended_field(t, x, l, dx, nullptr);
  };
  Vec x = x0;
  auto stepper = odeint::make_controlled(tol, tol, Stepper());
  r.steps = static_cast<long>(
      odeint::integrate_adaptive(stepper, rhs, x, t0, t_end, std::min(1e-4, eps)));
  r.x_final = x;
  return r;
}

}  // namespace asmc::filippov
