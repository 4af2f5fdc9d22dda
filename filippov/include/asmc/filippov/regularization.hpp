// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Two regularizations of a switching input, for the experiment of docs/filippov.md: as
/// their width shrinks, a hysteresis relay tends to the Filippov solution (the time
/// average of the two one-sided fields, weighted by (2.31)) and a boundary-layer
/// saturation to Utkin's (the field at the equivalent control (2.36)).
/// Both need the input form (2.32) and a single surface.
#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

struct RegularizedResult {
  Vec x_final;
  long steps = 0, rhs_calls = 0, switches = 0;
};

/// Hysteresis relay of half-width delta: the input is u^+ once h >= delta and u^- once
/// h <= -delta, otherwise it keeps its last value (the initial one from the sign of h(x0),
/// u^- if h(x0) = 0). Switches are located with TOMS 748 on the dense output.
RegularizedResult integrate_hysteresis(const DiscontinuousSystem& sys, const Vec& x0, double delta,
                                       double t0, double t_end, double tol = 1e-11);

/// Boundary layer of half-width eps: lambda = (1 + sat(h/eps))/2, u = (1-lambda) u^- + lambda u^+.
RegularizedResult integrate_boundary_layer(const DiscontinuousSystem& sys, const Vec& x0,
                                           double eps, double t0, double t_end, double tol = 1e-11);

}  // namespace asmc::filippov
