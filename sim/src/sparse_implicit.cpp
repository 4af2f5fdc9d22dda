// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// ROS2 on SuiteSparse KLU (through Eigen's KLUSupport), see sparse_implicit.hpp.
#include "asmc/sim/sparse_implicit.hpp"

#include <Eigen/KLUSupport>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace asmc {

namespace {
const double kGamma = 1.0 + 1.0 / std::sqrt(2.0);
}  // namespace

struct SparseRosenbrock::Impl {
  SparseOdeSystem system;
  SparseOdeSystem::Sparse J, W;
  std::vector<int> diagonal;  // positions of the diagonal entries in the value array
  Eigen::KLU<SparseOdeSystem::Sparse> klu;
  Eigen::VectorXd f0, f1, k1, k2, stage;
  SparseImplicitCounters counters;
  bool jacobian_valid = false;
  double jacobian_t = 0;
  Eigen::VectorXd jacobian_x;
  double factored_h = 0;  // h of the current factorization (0: none)
};

SparseRosenbrock::SparseRosenbrock(SparseOdeSystem system) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.system = std::move(system);
  auto& p = m.system.pattern;
  if (p.rows() != p.cols() || p.rows() == 0)
    throw std::invalid_argument("sparse implicit: the Jacobian pattern must be square");
  if (!p.isCompressed())
    throw std::invalid_argument("sparse implicit: the Jacobian pattern must be compressed");
  m.diagonal.assign(std::size_t(p.cols()), -1);
  for (int c = 0; c < p.cols(); ++c)
    for (int k = p.outerIndexPtr()[c]; k < p.outerIndexPtr()[c + 1]; ++k)
      if (p.innerIndexPtr()[k] == c) m.diagonal[std::size_t(c)] = k;
  if (std::find(m.diagonal.begin(), m.diagonal.end(), -1) != m.diagonal.end())
    throw std::invalid_argument("sparse implicit: the Jacobian pattern must hold the diagonal");
  m.J = p;
  m.W = p;
  m.klu.analyzePattern(m.W);  // symbolic analysis: once, for the fixed pattern
  ++m.counters.symbolic_analyses;
}

SparseRosenbrock::~SparseRosenbrock() = default;

void SparseRosenbrock::invalidate() {
  impl_->jacobian_valid = false;
  impl_->factored_h = 0;
}

const SparseImplicitCounters& SparseRosenbrock::counters() const {
  return impl_->counters;
}

std::size_t SparseRosenbrock::factorization_bytes() const {
  return std::size_t(impl_->klu.kluCommon().memusage);
}

double SparseRosenbrock::step(double t, const Eigen::VectorXd& x, double h, Eigen::VectorXd& x_new,
                              double abs_tol, double rel_tol) {
  Impl& m = *impl_;
  const bool same_point = m.jacobian_valid && m.jacobian_t == t &&
                          m.jacobian_x.size() == x.size() &&
                          (m.jacobian_x.array() == x.array()).all();
  if (!same_point) {
    m.system.rhs(t, x, m.f0);
    ++m.counters.rhs_calls;
    m.system.jacobian(t, x, m.J);
    ++m.counters.jacobians;
    m.jacobian_valid = true;
    m.jacobian_t = t;
    m.jacobian_x = x;
    m.factored_h = 0;
    if (!m.f0.allFinite()) return std::numeric_limits<double>::infinity();
  }
  if (m.factored_h != h) {
    const double* j = m.J.valuePtr();
    double* w = m.W.valuePtr();
    const double scale = -kGamma * h;
    for (Eigen::Index k = 0; k < m.J.nonZeros(); ++k) w[k] = scale * j[k];
    for (int d : m.diagonal) w[d] += 1.0;
    m.klu.factorize(m.W);  // numeric factorization with the stored symbolic analysis
    ++m.counters.factorizations;
    if (m.klu.info() != Eigen::Success) {
      m.factored_h = 0;
      return std::numeric_limits<double>::infinity();
    }
    m.factored_h = h;
  }
  m.k1 = m.klu.solve(m.f0);
  m.stage = x + h * m.k1;
  m.system.rhs(t + h, m.stage, m.f1);
  ++m.counters.rhs_calls;
  m.f1 -= 2.0 * m.k1;
  m.k2 = m.klu.solve(m.f1);
  x_new = x + (1.5 * h) * m.k1 + (0.5 * h) * m.k2;
  double sum = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double err = 0.5 * h * (m.k1(i) + m.k2(i));
    const double weight = abs_tol + rel_tol * std::max(std::abs(x(i)), std::abs(x_new(i)));
    sum += (err / weight) * (err / weight);
  }
  const double norm = std::sqrt(sum / double(x.size()));
  return std::isfinite(norm) && x_new.allFinite() ? norm : std::numeric_limits<double>::infinity();
}

SparseImplicitResult integrate_sparse_implicit(
    SparseRosenbrock& stepper, Eigen::VectorXd x0, double t0, const SparseImplicitSettings& s,
    const std::function<void(double, const Eigen::VectorXd&)>& observer) {
  if (!(s.t_end > t0)) throw std::invalid_argument("sparse implicit: t_end must exceed t0");
  if (!(s.h0 > 0) || !(s.h_min > 0) || !(s.abs_tol > 0) || !(s.rel_tol >= 0) || s.record_every < 0)
    throw std::invalid_argument("sparse implicit: h0, h_min, abs_tol must be positive");
  SparseImplicitResult r;
  r.x = std::move(x0);
  r.t = t0;
  stepper.invalidate();
  const SparseImplicitCounters start = stepper.counters();
  observer(r.t, r.x);
  long record_index = 1;
  double next_record = s.record_every > 0 ? t0 + s.record_every : s.t_end;
  double h = std::min(s.h0, s.h_max);
  Eigen::VectorXd x_new(r.x.size());
  long steps = 0;
  while (r.t < s.t_end) {
    double target = std::min(next_record, s.t_end);
    double h_try = std::min(h, target - r.t);
    const bool hits_target = h_try >= target - r.t;
    const double err = stepper.step(r.t, r.x, h_try, x_new, s.abs_tol, s.rel_tol);
    if (!(err <= 1.0)) {
      ++steps;  // counted against max_steps too
      ++r.counters.rejected;
      h = h_try * (std::isfinite(err) ? std::max(0.2, 0.9 / std::sqrt(err)) : 0.25);
      if (h < s.h_min || steps > s.max_steps) {
        std::ostringstream msg;
        msg << "sparse implicit: step size " << h << " below h_min " << s.h_min
            << " at t = " << r.t;
        r.failed = true;
        r.message = msg.str();
        break;
      }
      continue;
    }
    ++steps;
    ++r.counters.steps;
    r.t = hits_target ? target : r.t + h_try;
    r.x.swap(x_new);
    const double factor = err > 0 ? std::min(4.0, 0.9 / std::sqrt(err)) : 4.0;
    double h_next = h_try * factor;
    if (hits_target && h_try < h) h_next = std::max(h_next, h);  // a clipped step keeps h
    h = std::min(h_next, s.h_max);
    if (s.record_every == 0 || (hits_target && target == next_record) || r.t >= s.t_end) {
      observer(r.t, r.x);
      if (s.record_every > 0 && target == next_record)
        next_record = t0 + double(++record_index) * s.record_every;
    }
    if (steps > s.max_steps) {
      r.failed = true;
      r.message = "sparse implicit: max_steps reached at t = " + std::to_string(r.t);
      break;
    }
  }
  const SparseImplicitCounters& c = stepper.counters();
  r.counters.rhs_calls = c.rhs_calls - start.rhs_calls;
  r.counters.jacobians = c.jacobians - start.jacobians;
  r.counters.factorizations = c.factorizations - start.factorizations;
  r.counters.symbolic_analyses = c.symbolic_analyses;
  return r;
}

}  // namespace asmc
