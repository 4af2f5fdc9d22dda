// SPDX-License-Identifier: GPL-3.0-or-later
// Greedy shrinking of a failing case (asmc/analysis/shrink.hpp).
#include "asmc/analysis/shrink.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "asmc/exec/executor.hpp"

namespace asmc::analysis {
namespace {

using Candidates = std::vector<std::pair<CaseValues, double>>;

/// Pass 0: each parameter back to the scenario's own value.
void revert(const Shrunk& cur, Candidates& out) {
  for (std::size_t i = 0; i < cur.values.size(); ++i) {
    if (cur.values[i].is_null()) continue;
    CaseValues c = cur.values;
    c[i] = nullptr;
    out.emplace_back(c, cur.t_end);
  }
}

/// Pass 1: each component of a drawn parameter rounded (rounding_candidates).
void round_values(const std::vector<ParameterSpec>& specs, const Shrunk& cur, Candidates& out) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParameterSpec& p = specs[i];
    if (cur.values[i].is_null() || !p.values.empty()) continue;
    const nlohmann::json& v = cur.values[i];
    for (Eigen::Index k = 0; k < p.low.size(); ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const double x = p.vector ? v[ks].get<double>() : v.get<double>();
      for (double r : rounding_candidates(x, p.low(k), p.high(k))) {
        CaseValues c = cur.values;
        if (p.vector)
          c[i][ks] = r;
        else
          c[i] = r;
        out.emplace_back(c, cur.t_end);
      }
    }
  }
}

/// Pass 2: shorter horizons (just past the witness, 1/4, 1/2, 3/4 of the current one).
void shorten(const ShrinkSettings& s, const Shrunk& cur, int property, Candidates& out) {
  const nlohmann::json& w = cur.result["properties"][static_cast<std::size_t>(property)]["witness"];
  std::vector<double> ts;
  if (w.is_number() && std::isfinite(w.get<double>()))
    ts.push_back(std::stod(number_text(std::ceil(w.get<double>() * 1.05 / s.h) * s.h)));
  for (double f : {0.25, 0.5, 0.75}) ts.push_back(std::stod(number_text(f * cur.t_end)));
  std::sort(ts.begin(), ts.end());
  for (double t : ts)
    if (t < cur.t_end && t >= 10 * s.h) out.emplace_back(cur.values, t);
}

}  // namespace

std::vector<double> rounding_candidates(double v, double lo, double hi) {
  std::vector<double> out;
  auto add = [&](double r) {
    if (r >= lo && r <= hi && r != v && std::find(out.begin(), out.end(), r) == out.end())
      out.push_back(r);
  };
  add(0.0);
  if (v != 0) {
    const double e = std::floor(std::log10(std::abs(v)));
    for (int d = 0; d < 3; ++d) {
      const double scale = std::pow(10.0, e - d);
      // std::round(v / scale) * scale is not exact in binary: print and parse back
      add(std::stod(number_text(std::round(v / scale) * scale)));
    }
  }
  return out;
}

Shrunk shrink(const std::vector<ParameterSpec>& specs, const CaseValues& start,
              const nlohmann::json& start_result, int property, const ShrinkSettings& s,
              const CaseEvaluator& evaluate) {
  Shrunk cur{start, s.t_end, start_result, 0, 0, false};
  const auto k = static_cast<std::size_t>(property);
  for (bool progress = true; progress && cur.evaluations < s.budget;) {
    progress = false;
    for (int pass = 0; pass < 3 && !progress; ++pass) {
      Candidates cand;
      if (pass == 0) revert(cur, cand);
      if (pass == 1) round_values(specs, cur, cand);
      if (pass == 2 && s.horizon) shorten(s, cur, property, cand);
      const int room = s.budget - cur.evaluations;
      if (static_cast<int>(cand.size()) > room) cand.resize(static_cast<std::size_t>(room));
      if (cand.empty()) continue;
      std::vector<nlohmann::json> results;
      const bool done = exec::run_parallel(
          cand.size(), [&](std::size_t i) { return evaluate(cand[i].first, cand[i].second); },
          s.threads, results);
      if (!done) {
        cur.interrupted = true;
        return cur;
      }
      cur.evaluations += static_cast<int>(cand.size());
      for (std::size_t i = 0; i < cand.size(); ++i)
        if (!results[i]["properties"][k]["holds"].get<bool>()) {
          cur.values = cand[i].first;
          cur.t_end = cand[i].second;
          cur.result = results[i];
          ++cur.accepted;
          progress = true;
          break;
        }
    }
  }
  return cur;
}

}  // namespace asmc::analysis
