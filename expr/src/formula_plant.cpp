// SPDX-License-Identifier: GPL-3.0-or-later
// Compilation of a formula plant (formula_plant.hpp): sizes, names, smoothness, g(x1, t).
#include "asmc/expr/formula_plant.hpp"

#include <algorithm>

#include "asmc/common/errors.hpp"

namespace asmc::expr {
namespace {

const char* const kSmoothReason =
    "in a plant (non-smooth); f and g of the affine plant (2.1) must be smooth: the "
    "switching belongs to the controller ([controller], docs/control.md)";

/// q1..qn, v1..vn, t, then the parameters: the variable order of every program.
std::vector<std::string> symbol_layout(const FormulaPlantSpec& spec) {
  std::vector<std::string> s;
  for (int i = 1; i <= spec.dof; ++i) s.push_back("q" + std::to_string(i));
  for (int i = 1; i <= spec.dof; ++i) s.push_back("v" + std::to_string(i));
  s.push_back("t");
  for (const auto& [name, value] : spec.parameters) {
    (void)Expression::parse("0", {name}, spec.where_parameters);  // a valid, free name
    if (std::find(s.begin(), s.end(), name) != s.end())
      throw InputError(spec.where_parameters, "parameter '" + name +
                                                  "' has the name of a state or of t (q1.." +
                                                  "qn, v1..vn, t are the plant's own symbols)");
    s.push_back(name);
  }
  return s;
}

void check_sizes(const FormulaPlantSpec& spec) {
  const int n = spec.dof;
  if (n < 1 || n > 6) throw InputError(spec.where_dof, "must be in 1..6, got " + std::to_string(n));
  if (static_cast<int>(spec.f.size()) != n)
    throw InputError(spec.where_f, "expected " + std::to_string(n) + " formulas (one per " +
                                       "degree of freedom, dof = " + std::to_string(n) + "), got " +
                                       std::to_string(spec.f.size()));
  if (static_cast<int>(spec.g.size()) != n)
    throw InputError(spec.where_g, "expected " + std::to_string(n) + " rows (g is dof x dof, " +
                                       "dof = " + std::to_string(n) + "), got " +
                                       std::to_string(spec.g.size()));
  for (int i = 0; i < n; ++i)
    if (static_cast<int>(spec.g[i].size()) != n)
      throw InputError(spec.where_g + "[" + std::to_string(i) + "]",
                       "expected " + std::to_string(n) + " formulas (g is dof x dof), got " +
                           std::to_string(spec.g[i].size()));
}

Program compile_one(const FormulaText& f, const std::vector<std::string>& symbols,
                    const std::vector<std::string>* forbidden) {
  const Expression e = Expression::parse(f.text, symbols, f.where, {kSmoothReason});
  if (forbidden)
    for (const auto& v : *forbidden)
      if (e.depends_on(v))
        throw InputError(f.where, "g(x1, t) of (2.1) depends on positions and time only; '" + v +
                                      "' is a velocity");
  return e.compile();
}

}  // namespace

std::shared_ptr<const FormulaPlantProgram> compile_formula_plant(const FormulaPlantSpec& spec) {
  check_sizes(spec);
  const int n = spec.dof;
  const std::vector<std::string> symbols = symbol_layout(spec);
  const std::vector<std::string> velocities(symbols.begin() + n, symbols.begin() + 2 * n);
  auto p = std::make_shared<FormulaPlantProgram>();
  p->dof = n;
  p->arity = static_cast<int>(symbols.size());
  for (const auto& [name, value] : spec.parameters) {
    p->parameter_names.push_back(name);
    p->parameter_values.push_back(value);
  }
  for (const auto& f : spec.f) p->f.push_back(compile_one(f, symbols, nullptr));
  for (const auto& row : spec.g)
    for (const auto& g : row) p->g.push_back(compile_one(g, symbols, &velocities));
  for (const auto* list : {&p->f, &p->g})
    for (const Program& prog : *list) p->max_stack = std::max(p->max_stack, prog.max_stack());
  for (int i = 1; i <= n; ++i) p->coordinate_names.push_back("q" + std::to_string(i));
  return p;
}

}  // namespace asmc::expr
