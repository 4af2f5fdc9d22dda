// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A discontinuous system (2.27)/(2.32) with k surfaces h_j(x), in double: the interface the
/// constructions, the event-driven integrator and sim/'s `ideal` mode work on.
///
/// Sign patterns: bit j of `pattern` set means the side h_j > 0 (Sigma_2 of (2.28) for that
/// surface), clear means h_j < 0 (Sigma_1). A system gives
///  - the field f_s(x) of each pattern s (piecewise form (2.27)), and, optionally,
///  - the input form (2.32): f(x, u) where each switching input u_i belongs to one surface
///    j(i) and takes u_i^-(x) (h_j < 0) or u_i^+(x) (h_j > 0). `blended_field` evaluates
///    f(x, u(lambda)) with u_i = (1 - lambda_j) u_i^- + lambda_j u_i^+ (2.36); then f_s is
///    blended_field at the corner lambda = bits of s.
/// Surfaces may depend on time (tracking surfaces h(t, x)): the sliding constructions use
/// dh/dt = h_t + grad_x h . f = 0, with h_t from `surface_rates` (0 by default).
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "asmc/expr/formula.hpp"

namespace asmc::filippov {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

class DiscontinuousSystem {
 public:
  virtual ~DiscontinuousSystem() = default;
  /// n, the state dimension.
  virtual int dimension() const = 0;
  /// k, the number of surfaces (k <= 16).
  virtual int surface_count() const = 0;
  /// h(t, x) in R^k.
  virtual void surfaces(double t, const Vec& x, Vec& h) const = 0;
  /// Rows are grad_x h_j(t, x) (k x n); exact (symbolic or AutoDiff), never finite differences.
  virtual void surface_gradients(double t, const Vec& x, Mat& G) const = 0;
  /// The partial derivative h_t(t, x) (k) of moving surfaces; the default is 0 (fixed ones).
  virtual void surface_rates(double t, const Vec& x, Vec& ht) const;
  /// f_s(t, x) of the sign pattern s.
  virtual void field(double t, const Vec& x, unsigned pattern, Vec& dx) const = 0;
  /// True when the system has the input form (2.32), so Utkin's construction applies.
  virtual bool has_inputs() const { return false; }
  /// f(t, x, u(lambda)); `dfdl` (n x k), if not null, receives d f / d lambda.
  virtual void blended_field(double t, const Vec& x, const Vec& lambda, Vec& dx, Mat* dfdl) const;
  /// The switching inputs u(lambda), u_i = (1 - lambda_j(i)) u_i^- + lambda_j(i) u_i^+ (2.36), in
  /// input order; empty for a system without input form.
  virtual void blended_inputs(double t, const Vec& x, const Vec& lambda, Vec& u) const;
  /// True when f is affine in the inputs jointly (Filippov and Utkin then coincide).
  virtual bool affine_in_inputs() const { return false; }
  /// Names of the state components (CSV headers).
  virtual std::vector<std::string> state_names() const;
};

/// One formula and where it came from ("file: key") for messages.
struct FormulaText {
  std::string text;
  std::string where;
};

/// A switching input u_i of the input form (2.32): name, the surface j it switches with,
/// its values u^- (h_j < 0) and u^+ (h_j > 0) as formulas in states and parameters.
struct SwitchingInput {
  std::string name;
  int surface = 0;
  FormulaText minus, plus;
};

/// A formula-defined system. Formulas see the states, the parameters and `t`; fields of
/// the input form also see the inputs. Give either `field` (input form, n formulas) or
/// `pieces` (2^k fields, indexed by sign pattern, n formulas each).
struct FormulaSystemSpec {
  std::string where;  // the file, for messages about the whole system
  std::vector<std::string> states;
  std::vector<std::pair<std::string, double>> parameters;
  std::vector<FormulaText> surfaces;
  std::vector<SwitchingInput> inputs;
  std::vector<FormulaText> field;
  std::vector<std::vector<FormulaText>> pieces;
};

/// Parses, checks and compiles a spec (gradients by symbolic differentiation).
/// Throws InputError naming the formula's file and key (and column).
std::unique_ptr<DiscontinuousSystem> make_formula_system(const FormulaSystemSpec& spec);

/// The affinity report of a formula system: for every field component and input, whether
/// the second derivative in that input vanishes identically (GiNaC), and jointly.
struct AffinityReport {
  bool jointly_affine = true;
  std::vector<std::string> nonaffine;  // "f[i] in u"
};
AffinityReport affinity_of(const FormulaSystemSpec& spec);

}  // namespace asmc::filippov
