// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17: the property evaluation the branch and bound runs per box (check_into, and for an
// undecided box violated_at and margin_at at its midpoint) allocates nothing in steady state:
// the AutoDiff over intervals keeps its gradients in place (IntervalAutoDiffN) and
// MarginProperty reuses per-thread buffers. Counted by malloc_counter.hpp (this executable's
// own interposer).
#include <catch2/catch.hpp>
#include <vector>

#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "malloc_counter.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

/// The double integrator as the CLI builds a linear plant (coefficients cast per scalar).
struct DoubleIntegrator {
  MatN<double> zero = MatN<double>::Zero(1, 1), input = MatN<double>::Ones(1, 1);
  template <class S>
  LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return {zero.cast<S>(), zero.cast<S>(), input.cast<S>()};
  }
};

/// scenarios/verify/double_integrator_gain.toml: (x1, x2, xi, k), sliding existence of the
/// pure law u = -k sign(sigma), or the Lyapunov decrease claim with rho = k / 2 (param 1).
MarginProperty<SmcMargins<DoubleIntegrator>> di_gain(SmcClaim claim) {
  SmcMargins<DoubleIntegrator> f;
  f.n = 1;
  f.claim = claim;
  f.law.c = Eigen::VectorXd::Constant(1, 1.0);
  f.law.x1_target = Eigen::VectorXd::Zero(1);
  f.law.gain_from_bound = false;
  f.law.cancel_known = false;
  if (claim == SmcClaim::LyapunovDecrease) f.law.rate_param = 1;
  IntervalVector d(claim == SmcClaim::LyapunovDecrease ? 5 : 4);
  d.head(4) << Interval(0.5), Interval(-1.0, 1.0), Interval(0.5), Interval(0.5, 3.0);
  if (d.size() == 5) d(4) = Interval(0.1, 0.2);
  std::vector<std::string> params{"k"};
  if (d.size() == 5) params.push_back("rho");
  return {f, "di_gain", smc_variable_names(1, params), d, true};
}

/// A grid of sub-boxes of the domain along x2 and k (certified, refuted and undecided ones).
std::vector<IntervalVector> sub_boxes(const IntervalVector& domain, int parts) {
  std::vector<IntervalVector> boxes;
  for (int i = 0; i < parts; ++i) {
    for (int j = 0; j < parts; ++j) {
      IntervalVector b = domain;
      b(1) = Interval(-1.0 + 2.0 * i / parts, -1.0 + 2.0 * (i + 1) / parts);
      b(3) = Interval(0.5 + 2.5 * j / parts, 0.5 + 2.5 * (j + 1) / parts);
      boxes.push_back(b);
    }
  }
  return boxes;
}

/// This thread's allocations while it lives (or until stop()).
class AllocationCount {
 public:
  AllocationCount() : start_(malloc_counter::allocations) { malloc_counter::counting = true; }
  ~AllocationCount() { malloc_counter::counting = false; }
  long long stop() {
    malloc_counter::counting = false;
    return malloc_counter::allocations - start_;
  }

 private:
  long long start_;
};

struct Tally {
  long long allocations = 0;
  int verdicts[3] = {0, 0, 0};
};

/// What Search::evaluate does per box, for every box.
Tally evaluate_all(const Property& p, const std::vector<IntervalVector>& boxes, EnclosureForm form,
                   BoxCheck& check, Eigen::VectorXd& mid) {
  Tally t;
  AllocationCount count;
  for (const IntervalVector& b : boxes) {
    p.check_into(b, form, check);
    ++t.verdicts[static_cast<int>(check.verdict)];
    if (check.verdict == BoxVerdict::Undecided) {
      midpoint_into(b, mid);
      if (p.violated_at(mid)) (void)p.margin_at(mid);
    }
  }
  t.allocations = count.stop();
  return t;
}

}  // namespace

TEST_CASE("branch and bound: evaluating a box allocates nothing in steady state",
          "[lyapunov][speed]") {
  {
    AllocationCount count;  // the counter sees what the old evaluation made
    const IntervalVector heap_box(4);
    const BoxCheck fresh = di_gain(SmcClaim::SlidingExistence).check(heap_box, EnclosureForm::Best);
    REQUIRE(count.stop() > 0);
  }
  for (auto claim : {SmcClaim::SlidingExistence, SmcClaim::LyapunovDecrease}) {
    const auto prop = di_gain(claim);
    const std::vector<IntervalVector> boxes = sub_boxes(prop.domain(), 16);
    for (auto form : {EnclosureForm::Best, EnclosureForm::MeanValue, EnclosureForm::Natural}) {
      BoxCheck check;
      Eigen::VectorXd mid;
      evaluate_all(prop, boxes, form, check, mid);  // warm-up: buffers take their sizes
      const Tally t = evaluate_all(prop, boxes, form, check, mid);
      INFO("claim " << static_cast<int>(claim) << " form " << to_string(form) << ": "
                    << t.verdicts[0] << " certified, " << t.verdicts[1] << " refuted, "
                    << t.verdicts[2] << " undecided");
      CHECK(t.verdicts[0] + t.verdicts[1] + t.verdicts[2] == 256);
      CHECK(t.verdicts[2] > 0);  // the undecided path (midpoint tried) was taken
      if (claim == SmcClaim::SlidingExistence) CHECK(t.verdicts[0] > 0);
      CHECK(t.allocations == 0);
    }
  }
}

TEST_CASE("branch and bound: check_into equals check, whatever the slot held before",
          "[lyapunov]") {
  const auto prop = di_gain(SmcClaim::SlidingExistence);
  const std::vector<IntervalVector> boxes = sub_boxes(prop.domain(), 8);
  BoxCheck reused;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    // a slot that last held another box's outcome (reversed order)
    prop.check_into(boxes[boxes.size() - 1 - k], EnclosureForm::Best, reused);
    prop.check_into(boxes[k], EnclosureForm::Best, reused);
    const BoxCheck fresh = prop.check(boxes[k], EnclosureForm::Best);
    CHECK(reused.verdict == fresh.verdict);
    CHECK(reused.smear == fresh.smear);
    CHECK(reused.hint.index == fresh.hint.index);
    CHECK(reused.hint.value == fresh.hint.value);
    CHECK(reused.mean_value_helped == fresh.mean_value_helped);
  }
}
