// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/filippov/discrete_relay.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>

#include "asmc/common/errors.hpp"

namespace asmc::filippov {

std::string to_string(RelayScheme s) {
  return s == RelayScheme::ExplicitEuler ? "explicit_euler" : "implicit_euler";
}

namespace {

/// One step's two one-sided fields at (t_k, x_k) and the map lambda -> h(t_{k+1}, x_{k+1}).
struct Step {
  const DiscontinuousSystem& sys;
  double t_next, dt;
  Vec x, f_minus, f_plus;

  Vec end_state(double lambda) const {
    return x + dt * ((1.0 - lambda) * f_minus + lambda * f_plus);
  }
  double surface_at_end(double lambda) const {
    Vec h;
    sys.surfaces(t_next, end_state(lambda), h);
    return h(0);
  }
};

double explicit_weight(double h) {
  return h > 0 ? 1.0 : (h < 0 ? 0.0 : 0.5);
}

/// lambda in Sign(h(x_{k+1})): a consistent side, else the weight that lands on h = 0.
double implicit_weight(const Step& s, double h_now) {
  const double s1 = s.surface_at_end(1.0), s0 = s.surface_at_end(0.0);
  const bool plus_ok = s1 > 0, minus_ok = s0 < 0;
  if (plus_ok && minus_ok) return h_now >= 0 ? 1.0 : 0.0;  // repelling: keep the side
  if (plus_ok) return 1.0;
  if (minus_ok) return 0.0;
  if (s1 == 0) return 1.0;
  if (s0 == 0) return 0.0;
  // s1 < 0 < s0: the surface is reached inside [0, 1]
  boost::uintmax_t iters = 200;
  const auto root =
      boost::math::tools::toms748_solve([&](double l) { return s.surface_at_end(l); }, 0.0, 1.0, s0,
                                        s1, boost::math::tools::eps_tolerance<double>(52), iters);
  const double a = root.first, b = root.second;
  return std::abs(s.surface_at_end(a)) <= std::abs(s.surface_at_end(b)) ? a : b;
}

void check_arguments(const DiscontinuousSystem& sys, const Vec& x0, double t0, double t_end,
                     double dt, long max_steps) {
  if (sys.surface_count() != 1)
    throw InputError("discrete_relay",
                     "needs exactly one surface (got " + std::to_string(sys.surface_count()) + ")");
  if (!(dt > 0)) throw InputError("discrete_relay.dt", "must be positive");
  if (!(t_end > t0)) throw InputError("t_end", "must be greater than t0");
  if (x0.size() != sys.dimension()) throw InputError("x0", "wrong dimension");
  if (!((t_end - t0) / dt <= static_cast<double>(max_steps)))
    throw InputError("discrete_relay.dt",
                     "(t_end - t0) / dt is more than " + std::to_string(max_steps) + " steps");
}

}  // namespace

DiscreteRelayResult integrate_discrete_relay(const DiscontinuousSystem& sys, RelayScheme scheme,
                                             const Vec& x0, double t0, double t_end, double dt,
                                             long max_steps) {
  check_arguments(sys, x0, t0, t_end, dt, max_steps);
  DiscreteRelayResult r;
  Vec h;
  sys.surfaces(t0, x0, h);
  r.t.push_back(t0);
  r.x.push_back(x0);
  r.lambda.push_back(0.0);
  r.surface.push_back(h(0));
  const auto steps = static_cast<long>(std::ceil((t_end - t0) / dt - 1e-9));
  for (long k = 0; k < steps; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    const double t_next = k + 1 == steps ? t_end : t0 + static_cast<double>(k + 1) * dt;
    Step s{sys, t_next, t_next - t, r.x.back(), Vec(), Vec()};
    sys.field(t, s.x, 0u, s.f_minus);
    sys.field(t, s.x, 1u, s.f_plus);
    const double h_now = r.surface.back();
    const double lambda =
        scheme == RelayScheme::ExplicitEuler ? explicit_weight(h_now) : implicit_weight(s, h_now);
    Vec x = s.end_state(lambda);
    if (!x.allFinite())
      throw NumericalFailure("discrete relay: the state is not finite at t = " +
                             std::to_string(t_next));
    sys.surfaces(t_next, x, h);
    if ((lambda == 0.0 || lambda == 1.0) && k > 0 && lambda != r.lambda.back() &&
        (r.lambda.back() == 0.0 || r.lambda.back() == 1.0))
      ++r.switches;
    r.t.push_back(t_next);
    r.x.push_back(std::move(x));
    r.lambda.push_back(lambda);
    r.surface.push_back(h(0));
  }
  r.x_final = r.x.back();
  return r;
}

}  // namespace asmc::filippov
