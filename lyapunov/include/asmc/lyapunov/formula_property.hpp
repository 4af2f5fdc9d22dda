// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A user's own problem given by formulas (SPEC 1, property 6 of issue 6), the way dReal is
/// used for Lyapunov checks: variables with a box, claims `margin < 0` (or `<= 0`), each
/// optionally restricted to where a formula is positive. Formulas are parsed by the
/// expr module's GiNaC layer (asmc/expr/formula.hpp: exact decimals, symbolic) and evaluated
/// in double, Interval and AutoDiff-over-Interval from the same compiled program.
#include <memory>
#include <string>
#include <vector>

#include "asmc/lyapunov/property.hpp"
// interval.hpp before formula.hpp: the formula evaluator finds sign() of intervals.
#include "asmc/expr/formula.hpp"

namespace asmc::lyapunov {

struct FormulaClaim {
  std::string margin;  ///< the claim is margin < 0 (strict) or margin <= 0
  std::string where;   ///< applies where this is > 0; empty: everywhere
};

/// The margin functor of a formula problem (compiled programs, shared).
struct FormulaMargins {
  struct Compiled {
    expr::Program margin, where;
    bool has_where = false;
  };
  std::shared_ptr<const std::vector<Compiled>> claims;

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    std::vector<S> vars(v.data(), v.data() + v.size());
    for (const auto& c : *claims) {
      const Tri applies = c.has_where ? is_positive(c.where.eval<S>(vars)) : Tri::True;
      out.add(c.margin.eval<S>(vars), applies, Role::Both);
    }
  }
};

/// Parses the claims over `variables` (InputError naming `where_prefix`.claims[i]).
MarginProperty<FormulaMargins> make_formula_property(const std::string& name,
                                                     const std::vector<std::string>& variables,
                                                     const IntervalVector& box,
                                                     const std::vector<FormulaClaim>& claims,
                                                     bool strict, const std::string& where_prefix);

/// The enclosures of one formula over a box in the three forms of the search.
struct Enclosures {
  Interval natural, mean_value, best;
};
/// `asmc verify --enclose` (docs/verification.md, "Enclosures of a formula"): the formula as
/// written and in its sign/abs normal form (the form the verifier encloses), over `box`.
struct FormulaEnclosures {
  std::string written, normal_form;  ///< GiNaC's print of each
  Enclosures of_written, of_normal_form;
};
FormulaEnclosures enclose_formula(const std::string& text,
                                  const std::vector<std::string>& variables,
                                  const IntervalVector& box, const std::string& where);

}  // namespace asmc::lyapunov
