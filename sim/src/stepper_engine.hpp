// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to sim/: the odeint steppers behind one interface. Kept in its own header so the
// uBLAS-based Rosenbrock stepper can live in a C++17 translation unit (docs/contributing.md).
#include <Eigen/Dense>
#include <functional>
#include <memory>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asmc::detail {

using State = Eigen::VectorXd;
using Rhs = std::function<void(const State&, State&, double)>;

class StepperEngine {
 public:
  virtual ~StepperEngine() = default;
  /// Advances x from t0 to t1 (fixed steppers take `fixed_steps` equal steps). Throws
  /// std::runtime_error on step-size underflow.
  virtual void advance(State& x, double t0, double t1, int fixed_steps) = 0;
};

/// What the controlled steppers need (kept free of C++20 headers: see above).
struct EngineSettings {
  double abs_tol = 1e-10, rel_tol = 1e-10, h = 1e-3;
  long long* steps = nullptr;  // accepted-step counter
};

std::unique_ptr<StepperEngine> make_rosenbrock_engine(const EngineSettings& s, Rhs rhs);

/// The step loop of every controlled stepper: try_step until t1, keeping the step size.
template <class Controlled, class System, class X, class TryResult>
void advance_controlled(Controlled& stepper, System&& sys, X& x, double t0, double t1,
                        double& dt_keep, double h, long long& steps, TryResult success) {
  double t = t0;
  if (dt_keep <= 0) dt_keep = std::min(h, t1 - t0);
  int failures = 0;
  while (t1 - t > 1e-14 * std::max(1.0, std::abs(t1))) {
    const bool clipped = dt_keep > t1 - t;
    double dt = clipped ? t1 - t : dt_keep;
    if (stepper.try_step(sys, x, t, dt) == success) {
      ++steps;
      failures = 0;
      if (!clipped) dt_keep = dt;  // the grown proposal
    } else {
      dt_keep = dt;
      if (++failures > 500 || dt < 1e-15) throw std::runtime_error("step size underflow");
    }
  }
}

}  // namespace asmc::detail
