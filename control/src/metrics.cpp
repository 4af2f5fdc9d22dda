// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/metrics.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "asmc/common/errors.hpp"

namespace asmc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Samples column `col` of y (at increasing times t) linearly at s_j = s0 + j dt, j < M, in
/// one forward sweep (the sample times increase too).
void resample(const Eigen::VectorXd& t, const Eigen::MatrixXd& y, Eigen::Index col, double s0,
              double dt, double* out, Eigen::Index M) {
  Eigen::Index j = 1;
  for (Eigen::Index i = 0; i < M; ++i) {
    const double s = s0 + double(i) * dt;
    while (j < t.size() - 1 && t(j) <= s) ++j;
    const double a = (s - t(j - 1)) / (t(j) - t(j - 1));
    out[i] = (1 - a) * y(j - 1, col) + a * y(j, col);
  }
}

/// Sum of |X_k|^2 over the two-sided frequencies min(k, M - k) / (M dt) >= f_c of the DFT X of
/// the real sequence x (length M), from FFTW's half spectrum: O(M log M) for every M. Plans are
/// made under a lock (FFTW's planner is not thread-safe; executing a plan is).
double high_frequency_energy(std::vector<double>& x, double dt, double f_c) {
  const auto M = static_cast<int>(x.size());
  const int half = M / 2 + 1;
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> X(
      static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * half)), &fftw_free);
  static std::mutex planner;
  fftw_plan plan;
  {
    const std::lock_guard<std::mutex> lock(planner);
    plan = fftw_plan_dft_r2c_1d(M, x.data(), X.get(), FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  double sum = 0;
  for (int k = 0; k < half; ++k) {
    const double f = double(std::min(k, M - k)) / (double(M) * dt);
    if (f < f_c) continue;
    const double weight = (k == 0 || 2 * k == M) ? 1.0 : 2.0;  // X_{M-k} = conj(X_k)
    sum += weight * (X.get()[k][0] * X.get()[k][0] + X.get()[k][1] * X.get()[k][1]);
  }
  const std::lock_guard<std::mutex> lock(planner);
  fftw_destroy_plan(plan);
  return sum;
}

void check_inputs(const Eigen::VectorXd& t, const Eigen::MatrixXd& u, const Eigen::MatrixXd& sigma,
                  const MetricsOptions& o, const Eigen::MatrixXd& error) {
  const Eigen::Index N = t.size();
  if (N < 3) throw InputError("metrics", "need at least 3 samples");
  if (u.rows() != N || sigma.rows() != N || (error.size() > 0 && error.rows() != N))
    throw InputError("metrics", "t, u, sigma (and error) must have the same number of rows");
  if (!(o.sampling_period > 0)) throw InputError("metrics", "sampling period must be > 0");
  for (Eigen::Index j = 1; j < N; ++j)
    if (!(t(j) > t(j - 1))) throw InputError("metrics", "times must increase");
}

/// Reaching: the first sample with |sigma| <= tol; settling: the sample after the last one
/// outside the band around the error (sigma when no error is given).
void reaching_and_settling(const Eigen::VectorXd& t, const Eigen::MatrixXd& sigma,
                           const MetricsOptions& o, const Eigen::MatrixXd& error,
                           PerformanceMetrics& m) {
  const Eigen::Index N = t.size();
  const double s0 = sigma.row(0).norm();
  const double tol = o.sigma_tolerance >= 0 ? o.sigma_tolerance : std::max(1e-2 * s0, 1e-12);
  m.reaching_time = kNaN;
  for (Eigen::Index j = 0; j < N; ++j)
    if (sigma.row(j).norm() <= tol) {
      m.reached = true;
      m.reaching_time = t(j);
      break;
    }
  const Eigen::MatrixXd& e = error.size() > 0 ? error : sigma;
  const double band = o.settling_band * e.row(0).norm();
  m.settling_time = kNaN;
  Eigen::Index last_out = -1;
  for (Eigen::Index j = 0; j < N; ++j)
    if (e.row(j).norm() > band) last_out = j;
  if (last_out < N - 1) {
    m.settled = true;
    m.settling_time = t(last_out + 1);
  }
}

/// Total variation, sign switches and sigma RMS over the steady window [t(j0), end].
void window_statistics(const Eigen::MatrixXd& u, const Eigen::MatrixXd& sigma, Eigen::Index j0,
                       double duration, PerformanceMetrics& m) {
  const Eigen::Index N = u.rows();
  double tv = 0, s2 = 0;
  long switches = 0;
  std::vector<double> last_sign(u.cols(), 0.0);
  for (Eigen::Index j = j0; j < N; ++j) {
    if (j > j0) tv += (u.row(j) - u.row(j - 1)).cwiseAbs().sum();
    s2 += sigma.row(j).squaredNorm();
    for (Eigen::Index i = 0; i < u.cols(); ++i) {
      const double s = (u(j, i) > 0) - (u(j, i) < 0);
      if (s != 0) {
        if (last_sign[i] != 0 && s != last_sign[i]) ++switches;
        last_sign[i] = s;
      }
    }
  }
  m.total_variation_per_second = tv / duration;
  m.switches_per_second = switches / duration;
  m.sigma_rms = std::sqrt(s2 / double(N - j0));
}

/// High-frequency RMS of u by Parseval on a uniform resampling of the steady window at the
/// median step.
double high_frequency_rms(const Eigen::VectorXd& t, const Eigen::MatrixXd& u, Eigen::Index j0,
                          const PerformanceMetrics& m) {
  const Eigen::Index N = t.size();
  std::vector<double> dts;
  for (Eigen::Index j = j0 + 1; j < N; ++j) dts.push_back(t(j) - t(j - 1));
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double dt = dts[dts.size() / 2];
  const double duration = m.window_end - m.window_start;
  const auto M = static_cast<Eigen::Index>(std::floor(duration / dt)) + 1;
  if (M > std::numeric_limits<int>::max())
    throw InputError("metrics",
                     "steady window too long for the FFT (" + std::to_string(M) + " samples)");
  double hf2 = 0;
  std::vector<double> x(static_cast<std::size_t>(M));
  for (Eigen::Index i = 0; i < u.cols(); ++i) {
    resample(t, u, i, m.window_start, dt, x.data(), M);
    hf2 += high_frequency_energy(x, dt, m.cutoff_frequency);
  }
  return std::sqrt(hf2) / double(M);
}

}  // namespace

PerformanceMetrics compute_metrics(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                                   const Eigen::MatrixXd& sigma, const MetricsOptions& o,
                                   const Eigen::MatrixXd& error) {
  check_inputs(t, u, sigma, o, error);
  const Eigen::Index N = t.size();
  PerformanceMetrics m;
  m.sampling_period = o.sampling_period;
  m.cutoff_frequency = o.cutoff_fraction / o.sampling_period;
  reaching_and_settling(t, sigma, o, error, m);
  m.peak_u = u.cwiseAbs().maxCoeff();  // whole run: peak and energy (trapezoid)
  for (Eigen::Index j = 1; j < N; ++j)
    m.energy += 0.5 * (t(j) - t(j - 1)) * (u.row(j).squaredNorm() + u.row(j - 1).squaredNorm());

  const double w0 = o.window_start >= 0
                        ? o.window_start
                        : (m.reached ? m.reaching_time + o.window_margin : t(N - 1));
  m.window_start = std::min(w0, t(N - 1));
  m.window_end = t(N - 1);
  const Eigen::Index j0 = std::lower_bound(t.data(), t.data() + N, m.window_start) - t.data();
  const double duration = m.window_end - m.window_start;
  if (N - j0 < 3 || !(duration > 0)) {
    m.total_variation_per_second = m.high_frequency_rms = m.switches_per_second = m.sigma_rms =
        kNaN;
    return m;
  }
  window_statistics(u, sigma, j0, duration, m);
  m.high_frequency_rms = high_frequency_rms(t, u, j0, m);
  return m;
}

std::string to_string(const PerformanceMetrics& m) {
  std::ostringstream os;
  os.precision(6);
  os << "sampling_period " << m.sampling_period << "\n"
     << "cutoff_frequency " << m.cutoff_frequency << "\n"
     << "window " << m.window_start << " " << m.window_end << "\n"
     << "reaching_time " << m.reaching_time << "\n"
     << "settling_time " << m.settling_time << "\n"
     << "total_variation_per_second " << m.total_variation_per_second << "\n"
     << "high_frequency_rms " << m.high_frequency_rms << "\n"
     << "switches_per_second " << m.switches_per_second << "\n"
     << "sigma_rms " << m.sigma_rms << "\n"
     << "peak_u " << m.peak_u << "\n"
     << "energy " << m.energy << "\n";
  return os.str();
}

}  // namespace asmc
