// SPDX-License-Identifier: GPL-3.0-or-later
// Seeded case draws, grids and Latin hypercubes (asmc/analysis/sampling.hpp).
#include "asmc/analysis/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace asmc::analysis {
namespace {

/// splitmix64: a small, well-mixed, portable generator (the same draws on every platform).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Uniform in [0, 1) from 53 random bits of the draw (seed, case, parameter, component).
double unit(std::uint64_t seed, std::size_t index, std::size_t param, Eigen::Index comp) {
  std::uint64_t h = mix(seed);
  h = mix(h ^ static_cast<std::uint64_t>(index));
  h = mix(h ^ (static_cast<std::uint64_t>(param) << 32) ^ static_cast<std::uint64_t>(comp));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// The value at u in [0, 1] of a scalar parameter's range (linear or log scale).
double at(const ParameterSpec& p, double u) {
  return p.distribution == "log_uniform"
             ? std::exp(std::log(p.low(0)) + u * (std::log(p.high(0)) - std::log(p.low(0))))
             : p.low(0) + u * (p.high(0) - p.low(0));
}

/// The value as number_text prints it, read back.
double printed(double v) {
  return std::stod(number_text(v));
}

}  // namespace

double unit_draw(std::uint64_t seed, std::size_t a, std::size_t b, std::size_t c) {
  return unit(seed, a, b, static_cast<Eigen::Index>(c));
}

CaseValues sample_case(const std::vector<ParameterSpec>& specs, std::uint64_t seed,
                       std::size_t index) {
  CaseValues out;
  for (std::size_t p = 0; p < specs.size(); ++p) {
    const ParameterSpec& s = specs[p];
    if (!s.values.empty()) {
      const auto k = static_cast<std::size_t>(unit(seed, index, p, 0) * s.values.size());
      out.push_back(s.values[std::min(k, s.values.size() - 1)]);
      continue;
    }
    nlohmann::json v = nlohmann::json::array();
    for (Eigen::Index i = 0; i < s.low.size(); ++i) {
      const double u = unit(seed, index, p, i);
      const double x =
          s.distribution == "log_uniform"
              ? std::exp(std::log(s.low(i)) + u * (std::log(s.high(i)) - std::log(s.low(i))))
              : s.low(i) + u * (s.high(i) - s.low(i));
      v.push_back(std::clamp(x, s.low(i), s.high(i)));
    }
    out.push_back(s.vector ? v : v[0]);
  }
  return out;
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::vector<nlohmann::json> grid_axis(const ParameterSpec& p) {
  std::vector<nlohmann::json> axis = p.values;
  if (axis.empty())
    for (int k = 0; k < p.steps; ++k)
      axis.emplace_back(printed(at(p, p.steps == 1 ? 0.0 : double(k) / (p.steps - 1))));
  return axis;
}

std::vector<CaseValues> grid_points(const std::vector<std::vector<nlohmann::json>>& axes) {
  std::size_t total = 1;
  for (const auto& axis : axes) total *= axis.size();
  std::vector<CaseValues> points;
  points.reserve(total);
  for (std::size_t i = 0; i < total; ++i) {
    CaseValues v(axes.size());
    std::size_t r = i;
    for (std::size_t a = axes.size(); a-- > 0;) {
      v[a] = axes[a][r % axes[a].size()];
      r /= axes[a].size();
    }
    points.push_back(v);
  }
  return points;
}

std::vector<CaseValues> latin_hypercube(const std::vector<ParameterSpec>& specs, std::size_t n,
                                        std::uint64_t seed) {
  std::vector<CaseValues> points(n, CaseValues(specs.size()));
  for (std::size_t a = 0; a < specs.size(); ++a) {
    std::vector<std::size_t> strata(n);
    std::iota(strata.begin(), strata.end(), 0);
    for (std::size_t i = n; i-- > 1;) {  // seeded Fisher-Yates
      const auto j = static_cast<std::size_t>(unit_draw(seed, a, i, 0) * double(i + 1));
      std::swap(strata[i], strata[std::min(j, i)]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double u = (double(strata[i]) + unit_draw(seed, a, i, 1)) / double(n);
      points[i][a] = printed(at(specs[a], u));
    }
  }
  return points;
}

}  // namespace asmc::analysis
