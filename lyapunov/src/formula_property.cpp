// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/lyapunov/formula_property.hpp"

#include "asmc/common/errors.hpp"

namespace asmc::lyapunov {

MarginProperty<FormulaMargins> make_formula_property(const std::string& name,
                                                     const std::vector<std::string>& variables,
                                                     const IntervalVector& box,
                                                     const std::vector<FormulaClaim>& claims,
                                                     bool strict, const std::string& where_prefix) {
  if (claims.empty()) throw InputError(where_prefix, "no claims given");
  if (static_cast<std::size_t>(box.size()) != variables.size())
    throw InputError(where_prefix, "the box has " + std::to_string(box.size()) + " sides for " +
                                       std::to_string(variables.size()) + " variables");
  auto compiled = std::make_shared<std::vector<FormulaMargins::Compiled>>();
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const std::string at = where_prefix + "[" + std::to_string(i) + "]";
    FormulaMargins::Compiled c;
    c.margin = expr::Expression::parse(claims[i].margin, variables, at + ".margin").compile();
    if (!claims[i].where.empty()) {
      c.where = expr::Expression::parse(claims[i].where, variables, at + ".where").compile();
      c.has_where = true;
    }
    compiled->push_back(std::move(c));
  }
  return MarginProperty<FormulaMargins>(FormulaMargins{compiled}, name, variables, box, strict);
}

}  // namespace asmc::lyapunov
