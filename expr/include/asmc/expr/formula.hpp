// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Formulas over named symbols (states, inputs, parameters, time), parsed and differentiated
/// symbolically (GiNaC, behind the firewall of src/formula.cpp) and compiled to a small
/// postfix `Program` that evaluates in any Scalar: double, AutoDiff, intervals.
///
///   auto e = Expression::parse("-k*x1 - mu*sign(x2 - vb)", {"x1", "x2", "k", "mu", "vb"},
///                              "belt.toml: system.f[1]");
///   Program p = e.compile();                      // symbols in the order given above
///   double v = p.eval<double>(std::vector<double>{0.1, 0.2, 1, 0.5, 0.3});
///   Program dp = e.diff("x1").compile();          // symbolic derivative
///
/// Grammar: expr := term (('+'|'-') term)*; term := unary (('*'|'/') unary)*;
/// unary := ('-'|'+') unary | power; power := primary ('^' unary)?;
/// primary := number | constant | symbol | function '(' expr ')' | '(' expr ')'.
/// Functions: sin cos exp sqrt abs sign (min and max are not in the grammar). Constants:
/// `pi` and `e`, exact symbolic GiNaC constants (Pi and exp(1): sin(pi) is 0, cos(pi/3) is
/// 1/2); a program evaluates them in the scalar's own arithmetic (`ScalarConstants`: the
/// nearest double, an enclosure for intervals), so interval programs stay sound.
/// `pi` and `e` cannot be symbol names. Decimal numbers are read exactly (0.1 is 1/10),
/// so intervals see the rational the user wrote. Exponents must be integers or halves of
/// integers (x^(3/2) = sqrt(x)^3) once parsed; anything else is refused with its position.
///
/// Errors: InputError(where, "column C: ...") for syntax errors, unknown symbols (the
/// message lists the known ones) and unsupported exponents; columns count from 1.
///
/// Smooth formulas (plants, `ParseOptions::smooth_reason`): sign and abs are refused at
/// parse time with their column and the reason.
///
/// Scalars: `eval` calls sin, cos, exp, sqrt, abs unqualified (with std:: versions in
/// scope) and asmc::sign. A scalar whose sign overload lives in namespace asmc must be
/// declared before this header is included (AutoDiff's is, through autodiff.hpp; include
/// interval.hpp first for intervals).
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/constants.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc::expr {

/// One postfix instruction. `Const` pushes num/den (exact for rationals whose numerator
/// and denominator are exact doubles), `Pi` pushes ScalarConstants<Scalar>::pi() (e is
/// compiled as exp(1): the scalar's own exp), `Load` pushes vars[index], `PowInt` raises
/// to `index`.
struct Instruction {
  enum class Op {
    Const,
    Pi,
    Load,
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    PowInt,
    Sin,
    Cos,
    Exp,
    Sqrt,
    Abs,
    Sign
  };
  Op op = Op::Const;
  int index = 0;
  double num = 0.0, den = 1.0;
};

/// A compiled formula: a postfix program over `arity()` variables.
class Program {
 public:
  Program() = default;
  Program(std::vector<Instruction> code, int arity, int max_stack)
      : code_(std::move(code)), arity_(arity), max_stack_(max_stack) {}

  int arity() const { return arity_; }
  /// The stack depth eval needs (the size of a caller's workspace).
  int max_stack() const { return max_stack_; }
  const std::vector<Instruction>& code() const { return code_; }
  /// True when the program is the constant 0 (e.g. a derivative that vanishes).
  bool is_zero() const {
    return code_.size() == 1 && code_[0].op == Instruction::Op::Const && code_[0].num == 0.0;
  }

  /// Evaluates with `stack` as workspace; stack.size() >= max_stack() (no allocation).
  template <class Scalar>
  Scalar eval(std::span<const Scalar> vars, std::span<Scalar> stack) const;
  /// Evaluates with `stack` as workspace (resized once; no allocation afterwards).
  template <class Scalar>
  Scalar eval(std::span<const Scalar> vars, std::vector<Scalar>& stack) const {
    if (stack.size() < static_cast<std::size_t>(max_stack_)) stack.resize(max_stack_);
    return eval<Scalar>(vars, std::span<Scalar>(stack.data(), stack.size()));
  }
  template <class Scalar>
  Scalar eval(std::span<const Scalar> vars) const {
    std::vector<Scalar> stack;
    return eval<Scalar>(vars, stack);
  }
  template <class Scalar>
  Scalar eval(const std::vector<Scalar>& vars) const {
    return eval<Scalar>(std::span<const Scalar>(vars.data(), vars.size()));
  }

 private:
  std::vector<Instruction> code_;
  int arity_ = 0;
  int max_stack_ = 0;
};

/// What a parse accepts beyond the grammar's defaults.
struct ParseOptions {
  /// Non-empty: the formula must be smooth; sign() and abs() are refused with the message
  /// "<name>() is not allowed <smooth_reason>" (e.g. "in a plant (non-smooth); ...").
  std::string smooth_reason;
};

/// A symbolic expression (GiNaC inside). Cheap to copy (shared, immutable).
class Expression {
 public:
  /// Parses `text` over `symbols` (their order is the variable order of compile()).
  /// `where` names file and key for messages. Throws InputError.
  static Expression parse(const std::string& text, const std::vector<std::string>& symbols,
                          const std::string& where, const ParseOptions& options = {});
  /// d/d symbol, `order` times (symbolic).
  Expression diff(const std::string& symbol, int order = 1) const;
  /// Replaces `symbol` by the exact value `num/den`.
  Expression substitute(const std::string& symbol, double value) const;
  /// The same function in the sign/abs normal form (docs/verification.md, "Formula claims:
  /// the sign/abs normal form"): for each symbol x the expression is written as
  /// sum_j c_j(sign(x)) |x|^j using x = |x| sign(x) (exact for every real x, 0 included),
  /// sign(x)^2 = 1 inside terms with |x| (exact: |x| = 0 where sign(x)^2 = 0) and
  /// sign(x)^3 = sign(x), so that sigma (-k sign(sigma) + xi) + rho |sigma| becomes
  /// |sigma| (rho - k + sign(sigma) xi), whose interval enclosure is <= 0 where k > rho + |xi|.
  /// A symbol that also appears inside sin, exp, ... is left as it is.
  Expression sign_abs_normal_form() const;
  /// True when the expression simplifies to 0 (GiNaC's rational normalization decides);
  /// InputError naming the formula's key when it is too large for that (decide_zero).
  bool is_zero() const;
  /// Whether the expression simplifies to 0, or nullopt when it is beyond the bounds of
  /// symbolic normalization (about 1000 nodes or degree 200: docs/trust.md, "Bounded work").
  std::optional<bool> decide_zero() const;
  /// True when shown affine in `symbol`: structurally a + b symbol with a, b free of it, or
  /// its second derivative in `symbol` simplifies to 0 within decide_zero's bounds. False:
  /// not affine, or not shown within the bounds (callers then take the general, non-affine
  /// construction, which is valid for affine expressions too).
  bool is_affine_in(const std::string& symbol) const;
  /// True when the expression does not depend on `symbol`.
  bool depends_on(const std::string& symbol) const;
  std::string str() const;
  const std::vector<std::string>& symbols() const;
  /// Postfix program over symbols() (in that order). Throws InputError for an unsupported
  /// construct (a power with a non-half-integer exponent after differentiation, say).
  Program compile() const;

  struct Impl;

 private:
  explicit Expression(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// True when every formula of `exprs` is shown to have a zero second derivative with respect
/// to each pair of the symbols `inputs` (jointly affine: f = a(x) + B(x) u); false when one
/// is not, or is beyond decide_zero's bounds.
bool is_jointly_affine(const std::vector<Expression>& exprs,
                       const std::vector<std::string>& inputs);

// ---- definitions ------------------------------------------------------------------------

template <class Scalar>
Scalar Program::eval(std::span<const Scalar> vars, std::span<Scalar> stack) const {
  using std::abs;
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  using Op = Instruction::Op;
  std::size_t top = 0;  // number of live entries
  for (const Instruction& in : code_) {
    switch (in.op) {
      case Op::Const:
        stack[top++] = in.den == 1.0 ? Scalar(in.num) : Scalar(in.num) / Scalar(in.den);
        break;
      case Op::Pi:
        stack[top++] = ScalarConstants<Scalar>::pi();
        break;
      case Op::Load:
        stack[top++] = vars[in.index];
        break;
      case Op::Add:
        --top;
        stack[top - 1] = stack[top - 1] + stack[top];
        break;
      case Op::Sub:
        --top;
        stack[top - 1] = stack[top - 1] - stack[top];
        break;
      case Op::Mul:
        --top;
        stack[top - 1] = stack[top - 1] * stack[top];
        break;
      case Op::Div:
        --top;
        stack[top - 1] = stack[top - 1] / stack[top];
        break;
      case Op::Neg:
        stack[top - 1] = -stack[top - 1];
        break;
      case Op::PowInt: {
        const Scalar base = stack[top - 1];
        int k = in.index < 0 ? -in.index : in.index;
        Scalar r = Scalar(1);
        Scalar b = base;
        while (k > 0) {  // exponentiation by squaring: exact for exact scalars
          if (k & 1) r = r * b;
          k >>= 1;
          if (k > 0) b = b * b;
        }
        stack[top - 1] = in.index < 0 ? Scalar(1) / r : r;
        break;
      }
      case Op::Sin:
        stack[top - 1] = sin(stack[top - 1]);
        break;
      case Op::Cos:
        stack[top - 1] = cos(stack[top - 1]);
        break;
      case Op::Exp:
        stack[top - 1] = exp(stack[top - 1]);
        break;
      case Op::Sqrt:
        stack[top - 1] = sqrt(stack[top - 1]);
        break;
      case Op::Abs:
        stack[top - 1] = abs(stack[top - 1]);
        break;
      case Op::Sign:
        stack[top - 1] = sign(stack[top - 1]);
        break;
    }
  }
  return stack[0];
}

}  // namespace asmc::expr
