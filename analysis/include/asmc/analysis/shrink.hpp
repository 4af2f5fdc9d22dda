// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// RapidCheck-style greedy shrinking of a failing case of a property suite (docs/check.md,
/// "Shrinking"): revert parameters to the scenario's own values, round them, shorten the
/// horizon; a candidate is accepted when the same property still fails. Candidates of one
/// pass are evaluated in parallel (exec), the first failing one in a fixed order wins, so the
/// result does not depend on the number of threads.
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "asmc/analysis/sampling.hpp"

namespace asmc::analysis {

/// Round values that stay inside [lo, hi]: 0, then v to 1, 2, 3 significant digits.
std::vector<double> rounding_candidates(double v, double lo, double hi);

struct ShrinkSettings {
  int budget = 64;      ///< evaluations at most
  double t_end = 0;     ///< the failing case's horizon
  double h = 0;         ///< the scenario's sampling period (horizons are multiples)
  bool horizon = true;  ///< whether a shorter horizon keeps the property's meaning
  int threads = 1;
};

/// A case's result: {"properties": [{"holds": bool, "witness": number or null}, ...]} at
/// least (the first time the property fails, for the horizon pass).
using CaseEvaluator = std::function<nlohmann::json(const CaseValues&, double t_end)>;

struct Shrunk {
  CaseValues values;
  double t_end = 0;
  nlohmann::json result;
  int evaluations = 0, accepted = 0;
  bool interrupted = false;  ///< an interrupt stopped it (exec's interrupt_requested)
};

/// Shrinks `start` (whose `start_result` fails `property`).
Shrunk shrink(const std::vector<ParameterSpec>& specs, const CaseValues& start,
              const nlohmann::json& start_result, int property, const ShrinkSettings& settings,
              const CaseEvaluator& evaluate);

}  // namespace asmc::analysis
