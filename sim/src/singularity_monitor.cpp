// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/singularity_monitor.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "asmc/singularity/analyser.hpp"

namespace asmc {

std::vector<std::string> singularity_columns(const SingularityMonitorSpec& spec) {
  std::vector<std::string> names{"W_sigma_min", "W_condition", "W_det", "E_det", "near_singular"};
  if (spec.path_target.size() > 0) names.push_back("path_deviation");
  return names;
}

double path_deviation(const VecN<double>& q, const VecN<double>& a, const VecN<double>& b,
                      double length) {
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, length, length, length;
  const Eigen::Matrix<double, 6, 1> d = (b - a).cwiseProduct(scale),
                                    r = (q - a).cwiseProduct(scale);
  const double dd = d.squaredNorm();
  const double s = dd > 0 ? std::clamp(r.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (r - s * d).norm();
}

void annotate_singularity(const SingularityMonitorSpec& spec, Recording& rec) {
  if (!(spec.length > 0)) throw std::invalid_argument("singularity monitor: length must be > 0");
  static const char* pose_names[] = {"X", "Y", "Z", "phi1", "phi2", "phi3"};
  std::size_t pose_cols[6];
  for (int k = 0; k < 6; ++k) {
    if (!rec.has(pose_names[k]))
      throw std::invalid_argument(std::string("singularity monitor: the run records no column ") +
                                  pose_names[k] + " (hexapod runs only)");
    pose_cols[k] = rec.index(pose_names[k]);
  }
  const bool path = spec.path_target.size() > 0;
  if (path && spec.path_target.size() != 6)
    throw std::invalid_argument("singularity monitor: path_target needs 6 coordinates");
  const auto names = singularity_columns(spec);
  const auto n = static_cast<Eigen::Index>(rec.rows());
  Eigen::MatrixXd cols(n, static_cast<Eigen::Index>(names.size()));
  VecN<double> q(6), q0(6);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 6; ++k) q(k) = rec.at(static_cast<std::size_t>(i), pose_cols[k]);
    if (i == 0) q0 = q;
    const auto a = singularity::analyse_fast(spec.hexapod, q, spec.length);
    int below = 0;
    for (double th : spec.thresholds) below += a.sigma_min < th ? 1 : 0;
    cols.row(i).head<5>() << a.sigma_min,
        a.sigma_min > 0 ? a.sigma_max / a.sigma_min : std::numeric_limits<double>::infinity(),
        a.det, a.rate_map_det, below;
    if (path) cols(i, 5) = path_deviation(q, q0, spec.path_target, spec.length);
  }
  for (std::size_t j = 0; j < names.size(); ++j)
    rec.add_column(names[j], cols.col(static_cast<Eigen::Index>(j)));
}

SingularityTrace trace_singularity(const Recording& rec, const std::vector<double>& thresholds) {
  const Eigen::VectorXd t = rec.column("t"), s = rec.column("W_sigma_min"),
                        c = rec.column("W_condition");
  SingularityTrace out;
  if (s.size() == 0) return out;
  Eigen::Index imin = 0;
  out.sigma_min = s.minCoeff(&imin);
  out.t_sigma_min = t(imin);
  out.condition_max = c.maxCoeff();
  for (double th : thresholds)
    if (s(0) < th) out.events.push_back({t(0), s(0), th, true});
  for (Eigen::Index i = 1; i < s.size(); ++i)
    for (double th : thresholds) {
      const bool was = s(i - 1) < th, is = s(i) < th;
      if (was == is) continue;
      const double w = (th - s(i - 1)) / (s(i) - s(i - 1));  // s(i) != s(i - 1) here
      out.events.push_back({t(i - 1) + w * (t(i) - t(i - 1)), th, th, is});
    }
  std::stable_sort(out.events.begin(), out.events.end(),
                   [](const SingularityEvent& a, const SingularityEvent& b) { return a.t < b.t; });
  return out;
}

SimResult simulate_monitored(const SimProblem& problem, const SimSettings& settings,
                             const SingularityMonitorSpec& spec) {
  SimResult r = simulate(problem, settings);
  annotate_singularity(spec, r.recording);
  return r;
}

}  // namespace asmc
