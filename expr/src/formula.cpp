// SPDX-License-Identifier: GPL-3.0-or-later
// Formula layer: a small recursive-descent parser that builds GiNaC expressions and knows
// the column of every token (GiNaC's own parser reports none), symbolic derivatives, and
// compilation of GiNaC trees to postfix programs.
#include "asmc/expr/formula.hpp"

#include <ginac/ginac.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "asmc/common/errors.hpp"

namespace asmc::expr {

// sign(x): derivative 0 off the surface (the set-valued part is the constructions' job).
DECLARE_FUNCTION_1P(asmc_sign)
static GiNaC::ex sign_eval(const GiNaC::ex& x) {
  if (GiNaC::is_exactly_a<GiNaC::numeric>(x)) {
    const auto& n = GiNaC::ex_to<GiNaC::numeric>(x);
    if (n.is_real())
      return n.is_zero() ? GiNaC::ex(0) : (n.is_positive() ? GiNaC::ex(1) : GiNaC::ex(-1));
  }
  return asmc_sign(x).hold();
}
static GiNaC::ex sign_deriv(const GiNaC::ex&, unsigned) {
  return 0;
}
static GiNaC::ex sign_evalf(const GiNaC::ex& x) {
  return sign_eval(x);
}
REGISTER_FUNCTION(asmc_sign,
                  eval_func(sign_eval).evalf_func(sign_evalf).derivative_func(sign_deriv))

struct Expression::Impl {
  GiNaC::ex e;
  std::vector<std::string> names;
  std::vector<GiNaC::realsymbol> syms;
  std::string where;
};

namespace {

const std::vector<std::string> kFunctions = {"sin", "cos", "exp", "sqrt", "abs", "sign"};
const std::vector<std::string> kConstants = {"pi", "e"};

class Parser {
 public:
  Parser(const std::string& text, const Expression::Impl& ctx, const ParseOptions& options)
      : s_(text), ctx_(ctx), options_(options) {}

  GiNaC::ex parse() {
    skip();
    if (p_ >= s_.size()) fail(p_, "empty formula");
    GiNaC::ex e = expr();
    skip();
    if (p_ < s_.size()) fail(p_, std::string("unexpected '") + s_[p_] + "'");
    return e;
  }

 private:
  [[noreturn]] void fail(std::size_t pos, const std::string& what) const {
    const std::string shown = s_.size() <= 200 ? s_ : s_.substr(0, 200) + "...";
    throw InputError(ctx_.where,
                     "column " + std::to_string(pos + 1) + ": " + what + " in \"" + shown + "\"");
  }
  void skip() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  bool accept(char c) {
    skip();
    if (p_ < s_.size() && s_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  GiNaC::ex expr() {
    GiNaC::ex e = term();
    for (;;) {
      if (accept('+'))
        e = e + term();
      else if (accept('-'))
        e = e - term();
      else
        return e;
    }
  }
  GiNaC::ex term() {
    GiNaC::ex e = unary();
    for (;;) {
      if (accept('*')) {
        e = e * unary();
      } else if (accept('/')) {
        skip();
        const std::size_t at = p_;
        GiNaC::ex d = unary();
        if (d.is_zero()) fail(at, "division by zero");
        e = e / d;
      } else {
        return e;
      }
    }
  }
  /// Every nesting (parentheses, function calls, signs, exponents) passes here: bounded, so
  /// deep input is an InputError naming the key, not a stack overflow.
  GiNaC::ex unary() {
    struct Nest {
      explicit Nest(int& d) : depth(++d) {}
      ~Nest() { --depth; }
      int& depth;
    } nest(depth_);
    if (depth_ > kMaxNesting)
      fail(p_, "nested deeper than " + std::to_string(kMaxNesting) + " levels");
    if (accept('-')) return -unary();
    if (accept('+')) return unary();
    return power();
  }
  GiNaC::ex power() {
    GiNaC::ex b = primary();
    skip();
    const std::size_t at = p_;
    if (accept('^')) {
      GiNaC::ex ex = unary();
      if (!GiNaC::is_a<GiNaC::numeric>(ex) || !(ex * 2).info(GiNaC::info_flags::integer))
        fail(at, "exponent must be an integer or half an integer (got " + to_string(ex) + ")" +
                     (b.is_equal(GiNaC::exp(GiNaC::ex(1))) ? "; write e^x as exp(x)" : ""));
      const GiNaC::numeric k = GiNaC::ex_to<GiNaC::numeric>(ex);
      if (GiNaC::abs(k) > kMaxExponent)
        fail(at, "exponent beyond +-" + std::to_string(kMaxExponent) + " (got " +
                     abbreviated(to_string(ex)) + ")");
      if (b.is_zero() && k.is_negative()) fail(at, "0 to a negative power");
      if (b.is_zero() && k.is_zero()) fail(at, "0 to the power 0 is undefined");
      if (GiNaC::is_a<GiNaC::numeric>(b) && GiNaC::ex_to<GiNaC::numeric>(b).is_rational()) {
        // a number to a power is evaluated exactly: bound the size of the result
        const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(b);
        const long bits = std::max(n.numer().int_length(), n.denom().int_length());
        if (static_cast<double>(bits) * GiNaC::abs(k).to_double() > kMaxExactBits)
          fail(at, "number to a power larger than 2^" + std::to_string(kMaxExactBits));
      }
      return GiNaC::pow(b, ex);
    }
    return b;
  }
  static std::string abbreviated(const std::string& text) {
    if (text.size() <= 24) return text;
    return text.substr(0, 12) + "... (" + std::to_string(text.size()) + " digits)";
  }
  static std::string to_string(const GiNaC::ex& e) {
    std::ostringstream o;
    o << e;
    return o.str();
  }
  GiNaC::ex number() {
    // digits [. digits] [e|E [+-] digits], read exactly as a rational
    const std::size_t start = p_;
    std::string digits;
    long exp10 = 0;
    while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) digits += s_[p_++];
    if (p_ < s_.size() && s_[p_] == '.') {
      ++p_;
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) {
        digits += s_[p_++];
        --exp10;
      }
    }
    if (digits.empty()) fail(start, "malformed number");
    if (p_ < s_.size() && (s_[p_] == 'e' || s_[p_] == 'E')) {
      std::size_t q = p_ + 1;
      bool neg = false;
      if (q < s_.size() && (s_[q] == '+' || s_[q] == '-')) neg = s_[q++] == '-';
      std::string ed;
      while (q < s_.size() && std::isdigit(static_cast<unsigned char>(s_[q]))) ed += s_[q++];
      if (ed.empty()) fail(p_, "malformed exponent of a number");
      if (ed.size() > 4) fail(p_, "number exponent out of range");
      exp10 += neg ? -std::stol(ed) : std::stol(ed);
      p_ = q;
    }
    GiNaC::numeric v(digits.c_str());
    return v * GiNaC::pow(GiNaC::numeric(10), GiNaC::numeric(exp10));
  }
  GiNaC::ex primary() {
    skip();
    if (p_ >= s_.size()) fail(p_, "unexpected end of formula");
    const char c = s_[p_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (c == '(') {
      ++p_;
      GiNaC::ex e = expr();
      skip();
      if (!accept(')')) fail(p_, "expected ')'");
      return e;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = p_;
      std::string name;
      while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_'))
        name += s_[p_++];
      skip();
      if (p_ < s_.size() && s_[p_] == '(') {
        function_allowed(name, start);
        ++p_;
        GiNaC::ex a = expr();
        skip();
        if (!accept(')')) fail(p_, "expected ')' closing " + name + "(");
        if (name == "sin") return GiNaC::sin(a);
        if (name == "cos") return GiNaC::cos(a);
        if (name == "exp") return GiNaC::exp(a);
        if (name == "sqrt") return GiNaC::sqrt(a);
        if (name == "abs") return GiNaC::abs(a);
        return asmc_sign(a);
      }
      if (name == "pi") return GiNaC::Pi;
      if (name == "e") return GiNaC::exp(GiNaC::ex(1));
      for (std::size_t i = 0; i < ctx_.names.size(); ++i)
        if (ctx_.names[i] == name) return ctx_.syms[i];
      std::string known;
      for (const auto& n : ctx_.names) known += (known.empty() ? "" : ", ") + n;
      fail(start, "unknown symbol '" + name + "' (known: " + known + ")");
    }
    fail(p_, std::string("unexpected '") + c + "'");
  }

  /// Refuses a function outside the grammar (min and max by name) or, for smooth formulas,
  /// a non-smooth one, at its column.
  void function_allowed(const std::string& name, std::size_t at) const {
    if (name == "min" || name == "max")
      fail(at, name + "() is not in the formula grammar (functions: sin cos exp sqrt abs sign)" +
                   (options_.smooth_reason.empty()
                        ? std::string("; min(a, b) = (a + b - abs(a - b))/2")
                        : "; it is non-smooth, and non-smooth functions are not allowed " +
                              options_.smooth_reason));
    if (std::find(kFunctions.begin(), kFunctions.end(), name) == kFunctions.end())
      fail(at, "unknown function '" + name + "' (known: sin cos exp sqrt abs sign)");
    if (!options_.smooth_reason.empty() && (name == "sign" || name == "abs"))
      fail(at, name + "() is not allowed " + options_.smooth_reason);
  }

  static constexpr int kMaxNesting = 200;  // docs/expr.md, "Formulas"
  static constexpr int kMaxExponent = 1000;
  static constexpr long kMaxExactBits = 1L << 20;
  const std::string& s_;
  const Expression::Impl& ctx_;
  const ParseOptions& options_;
  std::size_t p_ = 0;
  int depth_ = 0;
};

/// A text for `e` that does not depend on GiNaC's internal order of the operands of a sum
/// or product (that order follows hash values and type_info addresses, which change with the
/// address layout of the process): sums and products list their operands' keys sorted.
std::string canonical_key(const GiNaC::ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e) ||
      GiNaC::is_a<GiNaC::function>(e)) {
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < e.nops(); ++i) keys.push_back(canonical_key(e.op(i)));
    if (!GiNaC::is_a<GiNaC::power>(e) && !GiNaC::is_a<GiNaC::function>(e))
      std::sort(keys.begin(), keys.end());
    std::string head = GiNaC::is_a<GiNaC::add>(e)     ? "+"
                       : GiNaC::is_a<GiNaC::mul>(e)   ? "*"
                       : GiNaC::is_a<GiNaC::power>(e) ? "^"
                                                      : GiNaC::ex_to<GiNaC::function>(e).get_name();
    std::string k = head + "(";
    for (const auto& x : keys) k += x + ",";
    return k + ")";
  }
  std::ostringstream o;
  o << e;
  return o.str();
}

/// The operands of a sum or product in canonical order (by canonical_key): the compiled
/// program, and so every rounding, is the same in every run.
std::vector<std::pair<std::string, GiNaC::ex>> canonical_operands(const GiNaC::ex& e) {
  std::vector<std::pair<std::string, GiNaC::ex>> terms;
  for (std::size_t i = 0; i < e.nops(); ++i) terms.emplace_back(canonical_key(e.op(i)), e.op(i));
  std::stable_sort(terms.begin(), terms.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return terms;
}

struct Compiler {
  const Expression::Impl& ctx;
  std::vector<Instruction> code;
  int depth = 0, max_depth = 0;

  void push(Instruction in) {
    using Op = Instruction::Op;
    code.push_back(in);
    if (in.op == Op::Const || in.op == Op::Pi || in.op == Op::Load) {
      max_depth = std::max(max_depth, ++depth);
    } else if (in.op == Op::Add || in.op == Op::Sub || in.op == Op::Mul || in.op == Op::Div) {
      --depth;
    }
  }
  [[noreturn]] void fail(const GiNaC::ex& e, const std::string& what) const {
    std::ostringstream o;
    o << e;
    throw InputError(ctx.where, what + ": " + o.str());
  }
  void constant(const GiNaC::numeric& n) {
    if (!n.is_real())
      throw InputError(
          ctx.where, "a complex constant: " + [&] {
            std::ostringstream o;
            o << n;
            return o.str();
          }());
    if (!n.is_rational()) {
      push({Instruction::Op::Const, 0, n.to_double(), 1.0});
      return;
    }
    // a double must hold it: normal range only (CLN refuses to round to a subnormal)
    static const GiNaC::numeric largest =  // the largest double, (2^53 - 1) 2^971, exactly
        GiNaC::ex_to<GiNaC::numeric>((GiNaC::pow(2, 53) - 1) * GiNaC::pow(2, 971));
    static const GiNaC::numeric tiny = GiNaC::ex_to<GiNaC::numeric>(GiNaC::pow(2, -1022));
    if (GiNaC::abs(n) > largest)
      throw InputError(ctx.where, "a constant beyond the range of a double (about 1.8e308)");
    if (!n.is_zero() && GiNaC::abs(n) < tiny)
      throw InputError(ctx.where, "a nonzero constant below the smallest normal double (2^-1022)");
    // exact when numerator and denominator are exact doubles (intervals then enclose the
    // rational); parts beyond the double range are rounded as a whole
    if (GiNaC::abs(n.numer()) <= largest && n.denom() <= largest) {
      const double num = n.numer().to_double(), den = n.denom().to_double();
      if (GiNaC::numeric(num) == n.numer() && GiNaC::numeric(den) == n.denom()) {
        push({Instruction::Op::Const, 0, num, den});
        return;
      }
    }
    push({Instruction::Op::Const, 0, n.to_double(), 1.0});
  }
  void emit(const GiNaC::ex& e) {
    using Op = Instruction::Op;
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      constant(GiNaC::ex_to<GiNaC::numeric>(e));
    } else if (e.is_equal(GiNaC::Pi)) {
      push({Op::Pi});
    } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
      for (std::size_t i = 0; i < ctx.syms.size(); ++i)
        if (e.is_equal(ctx.syms[i])) {
          push({Op::Load, static_cast<int>(i)});
          return;
        }
      fail(e, "internal: symbol without a slot");
    } else if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
      const Op op = GiNaC::is_a<GiNaC::add>(e) ? Op::Add : Op::Mul;
      const auto terms = canonical_operands(e);
      emit(terms[0].second);
      for (std::size_t i = 1; i < terms.size(); ++i) {
        emit(terms[i].second);
        push({op});
      }
    } else if (GiNaC::is_a<GiNaC::power>(e)) {
      const GiNaC::ex b = e.op(0), x = e.op(1);
      if (!GiNaC::is_a<GiNaC::numeric>(x)) fail(e, "unsupported symbolic exponent");
      const GiNaC::numeric k = GiNaC::ex_to<GiNaC::numeric>(x);
      if (k.is_integer()) {
        emit(b);
        push({Op::PowInt, static_cast<int>(k.to_int())});
      } else if ((k * 2).is_integer()) {
        emit(b);
        push({Op::Sqrt});
        push({Op::PowInt, static_cast<int>((k * 2).to_int())});
      } else {
        fail(e, "exponent must be an integer or half an integer");
      }
    } else if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      if (e.nops() != 1) fail(e, "unsupported function");
      emit(e.op(0));
      if (name == "sin")
        push({Op::Sin});
      else if (name == "cos")
        push({Op::Cos});
      else if (name == "exp")
        push({Op::Exp});
      else if (name == "abs")
        push({Op::Abs});
      else if (name == "asmc_sign")
        push({Op::Sign});
      else
        fail(e, "unsupported function '" + name + "'");
    } else {
      fail(e, "unsupported expression");
    }
  }
};

/// GiNaC is not thread-safe: its expressions share nodes (the numbers 0, 1, ... among
/// them) whose reference counts are not atomic. Every GiNaC operation of this file, and the
/// destruction of an Impl, holds this lock, so formulas may be parsed and dropped on any
/// thread (check and sweep load each case's scenario on a worker). Evaluating a compiled
/// Program touches no GiNaC object and takes no lock.
std::recursive_mutex& ginac_mutex() {
  static std::recursive_mutex m;
  return m;
}
using GinacLock = std::lock_guard<std::recursive_mutex>;

/// An Impl whose GiNaC members are destroyed under the lock.
template <class... Args>
std::shared_ptr<Expression::Impl> new_impl(Args&&... args) {
  return std::shared_ptr<Expression::Impl>(new Expression::Impl(std::forward<Args>(args)...),
                                           [](Expression::Impl* p) {
                                             GinacLock lock(ginac_mutex());
                                             delete p;
                                           });
}

}  // namespace

Expression Expression::parse(const std::string& text, const std::vector<std::string>& symbols,
                             const std::string& where, const ParseOptions& options) {
  GinacLock lock(ginac_mutex());
  auto impl = new_impl();
  impl->names = symbols;
  impl->where = where;
  for (const auto& n : symbols) {
    if (n.empty() || !(std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_'))
      throw InputError(where, "invalid symbol name '" + n + "'");
    if (std::find(kFunctions.begin(), kFunctions.end(), n) != kFunctions.end())
      throw InputError(where, "symbol name '" + n + "' is a function name");
    if (std::find(kConstants.begin(), kConstants.end(), n) != kConstants.end())
      throw InputError(where, "symbol name '" + n + "' is a constant (pi, e)");
    if (std::count(symbols.begin(), symbols.end(), n) > 1)
      throw InputError(where, "symbol '" + n + "' declared twice");
    impl->syms.emplace_back(n);
  }
  Parser p(text, *impl, options);
  impl->e = p.parse();
  return Expression(impl);
}

static const GiNaC::realsymbol& symbol_of(const Expression::Impl& impl, const std::string& name) {
  for (std::size_t i = 0; i < impl.names.size(); ++i)
    if (impl.names[i] == name) return impl.syms[i];
  throw InputError(impl.where, "unknown symbol '" + name + "'");
}

Expression Expression::diff(const std::string& symbol, int order) const {
  GinacLock lock(ginac_mutex());
  auto impl = new_impl(*impl_);
  impl->e = impl_->e.diff(symbol_of(*impl_, symbol), order);
  return Expression(impl);
}

Expression Expression::substitute(const std::string& symbol, double value) const {
  GinacLock lock(ginac_mutex());
  auto impl = new_impl(*impl_);
  impl->e = impl_->e.subs(symbol_of(*impl_, symbol) == GiNaC::numeric(value));
  return Expression(impl);
}

namespace {
/// For a term of an expanded sum: S^k -> S^(k mod 2) where the term holds A (|x| = 0 kills
/// it at x = 0, elsewhere S^2 = 1), else S^(2m+1) -> S and S^(2m) -> S^2 (sign(0) = 0).
GiNaC::ex reduce_sign_powers(const GiNaC::ex& term, const GiNaC::symbol& A,
                             const GiNaC::symbol& S) {
  const int k = term.degree(S);
  if (k < 2) return term;
  const int keep = term.degree(A) >= 1 ? k % 2 : (k % 2 == 1 ? 1 : 2);
  return (term / GiNaC::pow(S, k)) * GiNaC::pow(S, keep);
}

/// The normal form in one symbol x: sign(x) -> S, abs(x) -> A, x -> A S (x = |x| Sign(x) for
/// every real x), powers of S reduced per term, collected in A; then S, A back. Only when the
/// expression is a polynomial in x once sign(x) and abs(x) are set aside (x inside sin, exp,
/// ... stays as it is: no rewrite).
GiNaC::ex sign_abs_normal_form_in(const GiNaC::ex& e, const GiNaC::realsymbol& x) {
  const GiNaC::ex sx = asmc_sign(x), ax = GiNaC::abs(x);
  if (!e.has(sx) && !e.has(ax)) return e;
  const GiNaC::symbol A("asmc_abs_placeholder"), S("asmc_sign_placeholder");
  GiNaC::ex f = e.subs(GiNaC::lst{sx, ax}, GiNaC::lst{S, A});
  if (!f.is_polynomial(x)) return e;
  f = GiNaC::expand(f.subs(x == A * S));
  GiNaC::ex sum = 0;
  if (GiNaC::is_a<GiNaC::add>(f))
    for (const auto& term : f) sum += reduce_sign_powers(term, A, S);
  else
    sum = reduce_sign_powers(f, A, S);
  return GiNaC::collect(sum, A).subs(GiNaC::lst{S, A}, GiNaC::lst{sx, ax});
}
}  // namespace

Expression Expression::sign_abs_normal_form() const {
  GinacLock lock(ginac_mutex());
  auto impl = new_impl(*impl_);
  for (const auto& x : impl_->syms) impl->e = sign_abs_normal_form_in(impl->e, x);
  return Expression(impl);
}

namespace {
/// Bounds of the expressions that GiNaC's rational normalization is asked to decide zero for
/// (docs/trust.md, "Bounded work and memory"): nested quotients make normal() exponential (a
/// 132-character formula took 85 s, one more level over 2 minutes). Nodes of the expression
/// tree, and the degree bound of rational_degree.
constexpr std::size_t kNormalNodes = 1000;
constexpr long kNormalDegree = 200;

std::size_t node_count(const GiNaC::ex& e, std::size_t limit) {
  std::size_t n = 0;
  for (auto it = e.preorder_begin(); it != e.preorder_end() && n <= limit; ++it) ++n;
  return n;
}

/// An upper bound of the degrees of numerator and denominator that normal() builds for e,
/// other subexpressions (sin, abs, ...) counted as one symbol, saturated at `cap`.
long rational_degree(const GiNaC::ex& e, long cap) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return 0;
  const bool sum = GiNaC::is_exactly_a<GiNaC::add>(e);
  if (sum || GiNaC::is_exactly_a<GiNaC::mul>(e)) {
    long d = 0;
    for (const auto& op : e) d = std::min(d + rational_degree(op, cap), cap);
    return d;
  }
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && e.op(1).info(GiNaC::info_flags::integer)) {
    const long n = std::abs(GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_long());
    const long d = rational_degree(e.op(0), cap);
    return d == 0 ? 0 : (n >= cap / d ? cap : n * d);
  }
  long inner = 0;  // an atom for normal(), whose arguments it normalizes too
  for (const auto& op : e) inner = std::max(inner, rational_degree(op, cap));
  return std::max(inner, 1L);
}

/// The degree of e as a polynomial in s whose coefficients are free of s, saturated at 2;
/// -1 when s is inside a function, a denominator or an exponent. 0 or 1: e = a + b s.
int degree_in(const GiNaC::ex& e, const GiNaC::ex& s) {
  if (!e.has(s)) return 0;
  if (e.is_equal(s)) return 1;
  const bool sum = GiNaC::is_exactly_a<GiNaC::add>(e);
  if (sum || GiNaC::is_exactly_a<GiNaC::mul>(e)) {
    int d = 0;
    for (const auto& op : e) {
      const int k = degree_in(op, s);
      if (k < 0) return -1;
      d = std::min(sum ? std::max(d, k) : d + k, 2);
    }
    return d;
  }
  // GiNaC has already folded exponents 0 and 1: s in the base of a power n >= 2
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && e.op(1).info(GiNaC::info_flags::nonnegint))
    return degree_in(e.op(0), s) < 0 ? -1 : 2;
  return -1;
}

/// Whether e simplifies to 0 (structurally, else by normal() within the bounds); nullopt
/// when it is beyond them.
std::optional<bool> zero_within_bounds(const GiNaC::ex& e) {
  if (e.is_zero()) return true;
  if (node_count(e, kNormalNodes) > kNormalNodes ||
      rational_degree(e, kNormalDegree + 1) > kNormalDegree)
    return std::nullopt;
  return GiNaC::normal(e).is_zero();
}
}  // namespace

std::optional<bool> Expression::decide_zero() const {
  GinacLock lock(ginac_mutex());
  return zero_within_bounds(impl_->e);
}

bool Expression::is_zero() const {
  if (const auto zero = decide_zero()) return *zero;
  throw InputError(impl_->where, "too large to simplify symbolically (over " +
                                     std::to_string(kNormalNodes) + " terms or degree " +
                                     std::to_string(kNormalDegree) +
                                     " after differentiation): write it in a simpler form");
}

bool Expression::is_affine_in(const std::string& symbol) const {
  GinacLock lock(ginac_mutex());
  const GiNaC::realsymbol& s = symbol_of(*impl_, symbol);
  const int degree = degree_in(impl_->e, s);
  if (degree == 0 || degree == 1) return true;  // a + b s, a and b free of s
  return zero_within_bounds(impl_->e.diff(s, 2)).value_or(false);
}

bool Expression::depends_on(const std::string& symbol) const {
  GinacLock lock(ginac_mutex());
  return impl_->e.has(symbol_of(*impl_, symbol));
}

std::string Expression::str() const {
  GinacLock lock(ginac_mutex());
  std::ostringstream o;
  o << impl_->e;
  std::string text = o.str();  // the registered function's name back to the grammar's
  for (auto at = text.find("asmc_sign("); at != std::string::npos; at = text.find("asmc_sign("))
    text.erase(at, 5);
  return text;
}

const std::vector<std::string>& Expression::symbols() const {
  return impl_->names;
}

Program Expression::compile() const {
  GinacLock lock(ginac_mutex());
  Compiler c{*impl_, {}, 0, 0};
  c.emit(impl_->e);
  return Program(std::move(c.code), static_cast<int>(impl_->names.size()),
                 std::max(1, c.max_depth));
}

bool is_jointly_affine(const std::vector<Expression>& exprs,
                       const std::vector<std::string>& inputs) {
  for (const auto& e : exprs)
    for (const auto& a : inputs)
      for (const auto& b : inputs)
        if (!e.diff(a).diff(b).decide_zero().value_or(false)) return false;
  return true;
}

}  // namespace asmc::expr
