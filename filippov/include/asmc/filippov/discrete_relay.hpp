// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Time-stepping of a one-surface discontinuous system x' in F(x) (Filippov's set, (2.29))
/// at a fixed step dt: the textbook contrast between numerical chattering and the implicit
/// scheme (docs/filippov.md, "Discrete relays").
///
///  - Explicit Euler: x_{k+1} = x_k + dt f_lambda(t_k, x_k), lambda = 1 on h > 0, 0 on h < 0,
///    1/2 on h = 0 (Sign(0) = 0). Near an attracting surface the state chatters across it
///    with an amplitude of order dt.
///  - Implicit Euler in the set-valued part (Acary and Brogliato's scheme): the weight is
///    chosen at the end of the step, lambda in Sign(h(t_{k+1}, x_{k+1})), with
///    f_lambda = (1 - lambda) f^- + lambda f^+ evaluated at (t_k, x_k). When neither side is
///    consistent, lambda in [0, 1] solves h(t_{k+1}, x_{k+1}) = 0 (TOMS 748): the state lands
///    on the surface in finitely many steps and stays there, without chattering.
#include <vector>

#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

enum class RelayScheme { ExplicitEuler, ImplicitEuler };
std::string to_string(RelayScheme s);

struct DiscreteRelayResult {
  std::vector<double> t;
  std::vector<Vec> x;
  std::vector<double> lambda;   ///< the weight of the step that ends at t[k] (0 at k = 0)
  std::vector<double> surface;  ///< h(t[k], x[k])
  long switches = 0;  ///< consecutive steps on opposite sides (lambda 0 then 1 or 1 then 0)
  Vec x_final;
};

/// Steps from x0 at t0 to t_end (the last step shortened to land on t_end). Needs exactly one
/// surface; throws InputError otherwise, for dt <= 0, t_end <= t0, more than `max_steps`
/// steps or a state of the wrong dimension.
DiscreteRelayResult integrate_discrete_relay(const DiscontinuousSystem& sys, RelayScheme scheme,
                                             const Vec& x0, double t0, double t_end, double dt,
                                             long max_steps = 10000000);

}  // namespace asmc::filippov
