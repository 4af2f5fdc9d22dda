// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A plant given by formulas: the affine plant (2.1)
///   x1' = x2,   x2' = f(x1, x2, t) + g(x1, t) u (+ xi),
/// with n = dof positions q1..qn (x1), velocities v1..vn (x2), time t and named parameters.
/// f is n formulas, g is n x n formulas by rows. Formulas are parsed once (GiNaC, expr's
/// firewall in src/formula.cpp) and compiled to `Program`s that `FormulaPlantTpl<Scalar>`
/// evaluates in any scalar: double (simulation), Interval (verification), AutoDiff
/// (Jacobians): one source, like every model (SPEC 2, "Generic scalar").
///
///   FormulaPlantSpec spec;
///   spec.dof = 1;
///   spec.parameters = {{"m", 1.0}, {"l", 0.5}, {"grav", 9.81}};
///   spec.f = {{"-(grav/l)*sin(q1)", "pend.toml: plant.f[0]"}};
///   spec.g = {{{"1/(m*l^2)", "pend.toml: plant.g[0][0]"}}};
///   const FormulaPlant plant(compile_formula_plant(spec));
///   VecN<double> f = plant.drift(q, v, 0.0);
///   FormulaPlantTpl<Interval> box = plant.cast<Interval>();
///
/// Refused (InputError naming the formula's file and key): dof outside 1..6, f without n
/// entries, g not n x n, unknown symbols, sign() or abs() (non-smooth: the switching
/// belongs to the controller), min() / max() (not in the grammar), velocities in g (g
/// depends on x1 and t only in (2.1)), parameters named like a state, t, pi or e.
///
/// Evaluation allocates nothing for double and Interval while the formulas need at most
/// kInlineSlots variables and stack entries (2 dof + 1 + parameters; depth of the formula):
/// the workspace lives on the C++ stack. Larger formulas fall back to a heap workspace.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "asmc/expr/formula.hpp"
#include "asmc/model/affine_plant.hpp"

namespace asmc::expr {

/// One formula and where it came from ("file: key"), for messages.
struct FormulaText {
  std::string text;
  std::string where;
};

/// The text of a formula plant. `where_*` name the keys of whole arrays for size messages.
struct FormulaPlantSpec {
  int dof = 1;
  /// Parameter names and values, in this order after q, v and t in the programs.
  std::vector<std::pair<std::string, double>> parameters;
  std::vector<FormulaText> f;               ///< dof drift components
  std::vector<std::vector<FormulaText>> g;  ///< dof rows of dof input-matrix entries
  std::string where_dof, where_parameters, where_f, where_g;
};

/// The compiled plant: programs over (q1..qn, v1..vn, t, parameters). Immutable; shared by
/// every FormulaPlantTpl instantiation cast from one another.
struct FormulaPlantProgram {
  int dof = 0;
  int arity = 0;      ///< 2 dof + 1 + parameter count
  int max_stack = 0;  ///< the deepest program's stack
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_values;
  std::vector<Program> f;                     ///< dof programs
  std::vector<Program> g;                     ///< dof * dof programs, row-major
  std::vector<std::string> coordinate_names;  ///< q1..qn
};

/// Parses and compiles `spec`. Throws InputError naming the key (and column) at fault.
std::shared_ptr<const FormulaPlantProgram> compile_formula_plant(const FormulaPlantSpec& spec);

/// Variables or stack entries held on the C++ stack during one evaluation.
inline constexpr std::size_t kInlineSlots = 40;

/// A workspace of `n` scalars: inline when n <= kInlineSlots, else on the heap.
template <class Scalar>
class SlotBuffer {
 public:
  explicit SlotBuffer(std::size_t n) {
    if (n > kInlineSlots) heap_.resize(n);
    view_ = n > kInlineSlots ? std::span<Scalar>(heap_) : std::span<Scalar>(inline_.data(), n);
  }
  std::span<Scalar> span() { return view_; }
  Scalar& operator[](std::size_t i) { return view_[i]; }

 private:
  std::array<Scalar, kInlineSlots> inline_{};
  std::vector<Scalar> heap_;
  std::span<Scalar> view_;
};

/// The formula plant in `Scalar`; satisfies SecondOrderAffinePlant. Parameters are held in
/// `Scalar` (an interval parameter is an uncertain one: `with_parameters`).
template <class Scalar_>
class FormulaPlantTpl {
 public:
  using Scalar = Scalar_;
  explicit FormulaPlantTpl(std::shared_ptr<const FormulaPlantProgram> program)
      : program_(std::move(program)) {
    for (double p : program_->parameter_values) parameters_.push_back(Scalar(p));
  }
  FormulaPlantTpl(std::shared_ptr<const FormulaPlantProgram> program,
                  std::vector<Scalar> parameters)
      : program_(std::move(program)), parameters_(std::move(parameters)) {}

  int dof() const { return program_->dof; }
  /// f(x1, x2, t) of (2.1).
  VecN<Scalar> drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar& t) const {
    const int n = dof();
    SlotBuffer<Scalar> vars(static_cast<std::size_t>(program_->arity));
    SlotBuffer<Scalar> stack(static_cast<std::size_t>(program_->max_stack));
    load(vars, x1, &x2, t);
    VecN<Scalar> out(n);
    for (int i = 0; i < n; ++i)
      out(i) = program_->f[i].template eval<Scalar>(view(vars), stack.span());
    return out;
  }
  /// g(x1, t) of (2.1) (the programs see zero velocities: g does not depend on them).
  MatN<Scalar> input_matrix(const VecN<Scalar>& x1, const Scalar& t) const {
    const int n = dof();
    SlotBuffer<Scalar> vars(static_cast<std::size_t>(program_->arity));
    SlotBuffer<Scalar> stack(static_cast<std::size_t>(program_->max_stack));
    load(vars, x1, nullptr, t);
    MatN<Scalar> out(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        out(i, j) = program_->g[i * n + j].template eval<Scalar>(view(vars), stack.span());
    return out;
  }

  const FormulaPlantProgram& program() const { return *program_; }
  const std::shared_ptr<const FormulaPlantProgram>& program_ptr() const { return program_; }
  const std::vector<Scalar>& parameters() const { return parameters_; }
  /// The same formulas with other parameter values (one per parameter, spec order).
  FormulaPlantTpl with_parameters(std::vector<Scalar> values) const {
    return FormulaPlantTpl(program_, std::move(values));
  }
  template <class S>
  FormulaPlantTpl<S> cast() const {
    std::vector<S> p;
    for (const Scalar& v : parameters_) p.push_back(S(v));
    return FormulaPlantTpl<S>(program_, std::move(p));
  }

 private:
  static std::span<const Scalar> view(SlotBuffer<Scalar>& b) {
    const std::span<Scalar> s = b.span();
    return {s.data(), s.size()};
  }
  void load(SlotBuffer<Scalar>& vars, const VecN<Scalar>& x1, const VecN<Scalar>* x2,
            const Scalar& t) const {
    const int n = dof();
    for (int i = 0; i < n; ++i) {
      vars[static_cast<std::size_t>(i)] = x1(i);
      vars[static_cast<std::size_t>(n + i)] = x2 ? (*x2)(i) : Scalar(0);
    }
    vars[static_cast<std::size_t>(2 * n)] = t;
    for (std::size_t k = 0; k < parameters_.size(); ++k)
      vars[static_cast<std::size_t>(2 * n + 1) + k] = parameters_[k];
  }

  std::shared_ptr<const FormulaPlantProgram> program_;
  std::vector<Scalar> parameters_;
};
using FormulaPlant = FormulaPlantTpl<double>;

}  // namespace asmc::expr
