// SPDX-License-Identifier: GPL-3.0-or-later
#include <set>

#include "asmc/common/errors.hpp"
#include "asmc/filippov/system.hpp"

namespace asmc::filippov {

using expr::Expression;
using expr::is_jointly_affine;
using expr::Program;

void DiscontinuousSystem::surface_rates(double, const Vec&, Vec& ht) const {
  ht.setZero(surface_count());
}

void DiscontinuousSystem::blended_field(double, const Vec&, const Vec&, Vec&, Mat*) const {
  throw InputError("", "this system has no input form (2.32): Utkin's construction needs f(x, u)");
}

void DiscontinuousSystem::blended_inputs(double, const Vec&, const Vec&, Vec& u) const {
  u.resize(0);
}

std::vector<std::string> DiscontinuousSystem::state_names() const {
  std::vector<std::string> n;
  for (int i = 0; i < dimension(); ++i) n.push_back("x" + std::to_string(i + 1));
  return n;
}

namespace {

/// Every formula of a system is smooth: a discontinuity is a surface with switching inputs
/// or pieces, where the event-driven integrator sees it (a hidden sign() would be stepped
/// over as if smooth).
expr::ParseOptions smooth_only() {
  return {
      "in a discontinuous system's formulas: write the discontinuity as a surface with "
      "[[inputs]] (u = minus/plus) or pieces (docs/filippov.md)"};
}

class FormulaSystem final : public DiscontinuousSystem {
 public:
  explicit FormulaSystem(const FormulaSystemSpec& spec) : spec_(spec) {
    n_ = static_cast<int>(spec.states.size());
    k_ = static_cast<int>(spec.surfaces.size());
    if (n_ == 0) throw InputError(spec.where, "no states declared");
    if (k_ == 0) throw InputError(spec.where, "no surfaces declared");
    if (k_ > 16) throw InputError(spec.where, "at most 16 surfaces");
    // symbol layout: states, t, parameters, inputs
    for (const auto& s : spec.states) names_.push_back(s);
    names_.push_back("t");
    for (const auto& [p, v] : spec.parameters) {
      names_.push_back(p);
      values_.push_back(v);
    }
    p0_ = n_ + 1;
    u0_ = static_cast<int>(names_.size());
    for (const auto& in : spec.inputs) names_.push_back(in.name);
    const std::vector<std::string> no_inputs(names_.begin(), names_.begin() + u0_);
    const expr::ParseOptions smooth = smooth_only();
    for (const auto& h : spec.surfaces) {
      auto e = Expression::parse(h.text, no_inputs, h.where, smooth);
      moving_ = moving_ || e.depends_on("t");
      ht_.push_back(e.diff("t").compile());
      h_.push_back(e.compile());
      std::vector<Program> row;
      for (const auto& s : spec.states) row.push_back(e.diff(s).compile());
      dh_.push_back(std::move(row));
    }
    const bool input_form = !spec.field.empty();
    if (input_form == !spec.pieces.empty())
      throw InputError(spec.where, "give either the field f(x, u) with inputs or the 2^k pieces");
    if (input_form) {
      if (spec.inputs.empty())
        throw InputError(spec.where, "the input form needs switching inputs");
      if (static_cast<int>(spec.field.size()) != n_)
        throw InputError(spec.field.empty() ? spec.where : spec.field[0].where,
                         "needs " + std::to_string(n_) + " components, one per state");
      std::vector<Expression> fe;
      for (const auto& f : spec.field)
        fe.push_back(Expression::parse(f.text, names_, f.where, smooth));
      for (const auto& in : spec.inputs) {
        if (in.surface < 0 || in.surface >= k_)
          throw InputError(in.minus.where, "input '" + in.name + "' switches with surface " +
                                               std::to_string(in.surface) +
                                               ", which does not exist");
        um_.push_back(
            Expression::parse(in.minus.text, no_inputs, in.minus.where, smooth).compile());
        up_.push_back(Expression::parse(in.plus.text, no_inputs, in.plus.where, smooth).compile());
        surf_of_.push_back(in.surface);
      }
      for (const auto& e : fe) {
        f_.push_back(e.compile());
        std::vector<Program> row;
        for (const auto& in : spec.inputs) row.push_back(e.diff(in.name).compile());
        dfdu_.push_back(std::move(row));
      }
      std::vector<std::string> in_names;
      for (const auto& in : spec.inputs) in_names.push_back(in.name);
      affine_ = is_jointly_affine(fe, in_names);
    } else {
      if (spec.pieces.size() != (std::size_t{1} << k_))
        throw InputError(spec.where, "needs 2^k = " + std::to_string(1u << k_) + " pieces, got " +
                                         std::to_string(spec.pieces.size()));
      for (const auto& piece : spec.pieces) {
        if (static_cast<int>(piece.size()) != n_)
          throw InputError(piece.empty() ? spec.where : piece[0].where,
                           "needs " + std::to_string(n_) + " components, one per state");
        std::vector<Program> comps;
        for (const auto& f : piece)
          comps.push_back(Expression::parse(f.text, no_inputs, f.where, smooth).compile());
        pieces_.push_back(std::move(comps));
      }
    }
  }

  int dimension() const override { return n_; }
  int surface_count() const override { return k_; }
  bool has_inputs() const override { return !f_.empty(); }
  bool affine_in_inputs() const override { return affine_; }
  std::vector<std::string> state_names() const override { return spec_.states; }

  void surfaces(double t, const Vec& x, Vec& h) const override {
    load(t, x);
    h.resize(k_);
    for (int j = 0; j < k_; ++j) h(j) = h_[j].eval<double>(span(), stack_);
  }
  void surface_rates(double t, const Vec& x, Vec& ht) const override {
    ht.setZero(k_);
    if (!moving_) return;
    load(t, x);
    for (int j = 0; j < k_; ++j) ht(j) = ht_[j].eval<double>(span(), stack_);
  }
  void surface_gradients(double t, const Vec& x, Mat& G) const override {
    load(t, x);
    G.resize(k_, n_);
    for (int j = 0; j < k_; ++j)
      for (int i = 0; i < n_; ++i) G(j, i) = dh_[j][i].eval<double>(span(), stack_);
  }
  void field(double t, const Vec& x, unsigned pattern, Vec& dx) const override {
    if (!pieces_.empty()) {
      load(t, x);
      dx.resize(n_);
      for (int i = 0; i < n_; ++i) dx(i) = pieces_[pattern][i].eval<double>(span(), stack_);
      return;
    }
    corner_.resize(k_);  // the pattern's corner of the weights, no allocation per call
    for (int j = 0; j < k_; ++j) corner_(j) = (pattern >> j) & 1u ? 1.0 : 0.0;
    blended_field(t, x, corner_, dx, nullptr);
  }
  void blended_field(double t, const Vec& x, const Vec& lambda, Vec& dx, Mat* dfdl) const override {
    if (f_.empty()) DiscontinuousSystem::blended_field(t, x, lambda, dx, dfdl);
    load(t, x);
    const int m = static_cast<int>(f_.empty() ? 0 : dfdu_[0].size());
    du_.resize(m);
    for (int i = 0; i < m; ++i) {
      const double lo = um_[i].eval<double>(span(), stack_),
                   hi = up_[i].eval<double>(span(), stack_);
      const double l = lambda(surf_of_[i]);
      vars_[u0_ + i] = (1.0 - l) * lo + l * hi;
      du_(i) = hi - lo;
    }
    dx.resize(n_);
    for (int r = 0; r < n_; ++r) dx(r) = f_[r].eval<double>(span(), stack_);
    if (dfdl) {
      dfdl->setZero(n_, k_);
      for (int r = 0; r < n_; ++r)
        for (int i = 0; i < m; ++i)
          if (!dfdu_[r][i].is_zero())
            (*dfdl)(r, surf_of_[i]) += dfdu_[r][i].eval<double>(span(), stack_) * du_(i);
    }
  }

  void blended_inputs(double t, const Vec& x, const Vec& lambda, Vec& u) const override {
    load(t, x);
    const int m = static_cast<int>(um_.size());
    u.resize(m);
    for (int i = 0; i < m; ++i) {
      const double l = lambda(surf_of_[i]);
      u(i) =
          (1.0 - l) * um_[i].eval<double>(span(), stack_) + l * up_[i].eval<double>(span(), stack_);
    }
  }

 private:
  void load(double t, const Vec& x) const {
    vars_.resize(names_.size());
    for (int i = 0; i < n_; ++i) vars_[i] = x(i);
    vars_[n_] = t;
    for (std::size_t i = 0; i < values_.size(); ++i) vars_[p0_ + i] = values_[i];
  }
  std::span<const double> span() const { return {vars_.data(), vars_.size()}; }

  FormulaSystemSpec spec_;
  int n_ = 0, k_ = 0, p0_ = 0, u0_ = 0;
  std::vector<std::string> names_;
  std::vector<double> values_;
  std::vector<Program> h_, ht_, f_, um_, up_;
  std::vector<std::vector<Program>> dh_, dfdu_, pieces_;
  std::vector<int> surf_of_;
  bool affine_ = false, moving_ = false;
  // evaluation workspace (the system is used by one integrator at a time)
  mutable std::vector<double> vars_, stack_;
  mutable Vec du_, corner_;
};

}  // namespace

std::unique_ptr<DiscontinuousSystem> make_formula_system(const FormulaSystemSpec& spec) {
  return std::make_unique<FormulaSystem>(spec);
}

AffinityReport affinity_of(const FormulaSystemSpec& spec) {
  AffinityReport r;
  std::vector<std::string> names = spec.states;
  names.push_back("t");
  for (const auto& p : spec.parameters) names.push_back(p.first);
  for (const auto& in : spec.inputs) names.push_back(in.name);
  std::vector<Expression> fe;
  for (std::size_t i = 0; i < spec.field.size(); ++i) {
    fe.push_back(Expression::parse(spec.field[i].text, names, spec.field[i].where));
    for (const auto& in : spec.inputs)
      if (!fe.back().is_affine_in(in.name))
        r.nonaffine.push_back("f[" + std::to_string(i) + "] in " + in.name);
  }
  std::vector<std::string> in_names;
  for (const auto& in : spec.inputs) in_names.push_back(in.name);
  r.jointly_affine = is_jointly_affine(fe, in_names);
  return r;
}

}  // namespace asmc::filippov
