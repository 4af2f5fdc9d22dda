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
    // sign/abs identities applied before the enclosure (Expression::sign_abs_normal_form)
    c.margin = expr::Expression::parse(claims[i].margin, variables, at + ".margin")
                   .sign_abs_normal_form()
                   .compile();
    if (!claims[i].where.empty()) {
      c.where = expr::Expression::parse(claims[i].where, variables, at + ".where").compile();
      c.has_where = true;
    }
    compiled->push_back(std::move(c));
  }
  return MarginProperty<FormulaMargins>(FormulaMargins{compiled}, name, variables, box, strict);
}

namespace {
Enclosures enclosures_of(const expr::Expression& e, const std::vector<std::string>& variables,
                         const IntervalVector& box) {
  auto compiled = std::make_shared<std::vector<FormulaMargins::Compiled>>(1);
  (*compiled)[0].margin = e.compile();
  const MarginProperty<FormulaMargins> p(FormulaMargins{compiled}, "enclose", variables, box, true);
  return {p.enclose(box, EnclosureForm::Natural)[0], p.enclose(box, EnclosureForm::MeanValue)[0],
          p.enclose(box, EnclosureForm::Best)[0]};
}
}  // namespace

FormulaEnclosures enclose_formula(const std::string& text,
                                  const std::vector<std::string>& variables,
                                  const IntervalVector& box, const std::string& where) {
  if (static_cast<std::size_t>(box.size()) != variables.size())
    throw InputError(where, "the box has " + std::to_string(box.size()) + " sides for " +
                                std::to_string(variables.size()) + " variables");
  const expr::Expression written = expr::Expression::parse(text, variables, where);
  const expr::Expression normal = written.sign_abs_normal_form();
  return {written.str(), normal.str(), enclosures_of(written, variables, box),
          enclosures_of(normal, variables, box)};
}

}  // namespace asmc::lyapunov
