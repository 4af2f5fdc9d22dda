// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Chattering and performance metrics of a recorded run (used by every study).
///
/// Inputs: times t (N, increasing), u (N x n), sigma (N x m), optionally the tracking error
/// e = x1 - x1* (N x n), and the controller's sampling period h. Definitions:
/// - reaching time: first t with ||sigma(t)|| <= sigma_tolerance (default 1e-2 ||sigma(0)||,
///   at least 1e-12);
/// - steady window: [reaching time + window_margin, t_end] unless window_start >= 0 is given;
///   over it:
///   - total variation of u per second: sum_j ||u_{j+1} - u_j||_1 / duration;
///   - high-frequency RMS of u: the RMS of the part of u above the cutoff
///     f_c = cutoff_fraction / h (default a tenth of the sampling rate), from the discrete
///     Fourier transform (FFTW's real transform, O(n log n) for every length) of u resampled
///     linearly on the median recorded spacing, by Parseval;
///   - switches per second: sign changes of the components of u (zeros skipped), summed over
///     components, divided by the duration;
///   - sliding accuracy: RMS of ||sigma||;
/// - settling time: first t after which ||e|| (or ||sigma|| without e) stays within
///   settling_band times its initial norm;
/// - peak |u|: max_ij |u_ij| over the whole run; control energy: integral of ||u||^2 dt
///   (trapezoid) over the whole run.
/// Report the sampling period and integrator with them (the struct carries h).
#include <Eigen/Dense>
#include <string>

namespace asmc {

struct MetricsOptions {
  double sampling_period = 0;    // h > 0 (required)
  double sigma_tolerance = -1;   // < 0: 1e-2 ||sigma(0)||
  double window_start = -1;      // < 0: reaching time + window_margin
  double window_margin = 0.1;    // s
  double cutoff_fraction = 0.1;  // f_c = cutoff_fraction / h
  double settling_band = 0.02;   // fraction of the initial error norm
};

struct PerformanceMetrics {
  double sampling_period = 0, cutoff_frequency = 0;
  double window_start = 0, window_end = 0;
  bool reached = false, settled = false;
  double reaching_time = 0, settling_time = 0;  // NaN when not reached / settled
  double total_variation_per_second = 0;
  double high_frequency_rms = 0;
  double switches_per_second = 0;
  double sigma_rms = 0;
  double peak_u = 0, energy = 0;
};

/// Throws InputError on inconsistent sizes, fewer than 3 samples, non-increasing t or h <= 0.
PerformanceMetrics compute_metrics(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                                   const Eigen::MatrixXd& sigma, const MetricsOptions& options,
                                   const Eigen::MatrixXd& error = Eigen::MatrixXd());

/// The metrics as "name value" lines (for reports and the CLI).
std::string to_string(const PerformanceMetrics& m);

}  // namespace asmc
