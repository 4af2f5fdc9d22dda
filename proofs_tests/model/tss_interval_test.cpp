// SPDX-License-Identifier: GPL-3.0-or-later
/// The same TSS template evaluated over boxes with asmc::Interval (SPEC 6): the enclosure of
/// f and g over a box of states must contain f and g at every point of the box.
#include "asmc/model/tss.hpp"
#include "asmc/scalar/interval.hpp"
#include "asmc_test/rc.hpp"

TEST_CASE("(4.3) TSS interval evaluation encloses the double model", "[eq4.3][tss][model]") {
  const asmc::Tss tss;
  const asmc::TssTpl<asmc::Interval> tss_i = tss.cast<asmc::Interval>();
  rc::prop("f(point) in F(box) and g(point) in G(box)", [&] {
    const Eigen::VectorXd lo = *asmc_test::vector_in(4, -3.0, 3.0);
    const Eigen::VectorXd width = *asmc_test::vector_in(4, 0.0, 0.1);
    const Eigen::VectorXd t = *asmc_test::vector_in(4, 0.0, 1.0);
    asmc::VecN<asmc::Interval> x1(2), x2(2);
    asmc::VecN<double> p1(2), p2(2);
    for (int i = 0; i < 2; ++i) {
      x1(i) = asmc::make_interval(lo(i), lo(i) + width(i));
      x2(i) = asmc::make_interval(lo(i + 2), lo(i + 2) + width(i + 2));
      p1(i) = lo(i) + t(i) * width(i);
      p2(i) = lo(i + 2) + t(i + 2) * width(i + 2);
    }
    const asmc::VecN<asmc::Interval> F = tss_i.drift(x1, x2, asmc::Interval(0.0));
    const asmc::MatN<asmc::Interval> G = tss_i.input_matrix(x1, asmc::Interval(0.0));
    const asmc::VecN<double> f = tss.drift(p1, p2, 0.0);
    const asmc::MatN<double> g = tss.input_matrix(p1, 0.0);
    for (int i = 0; i < 2; ++i) {
      RC_ASSERT(boost::numeric::in(f(i), F(i)));
      for (int j = 0; j < 2; ++j) RC_ASSERT(boost::numeric::in(g(i, j), G(i, j)));
    }
    // The enclosure of a point box is tight (a few ulps of the terms), so the interval
    // instantiation computes the same model, not merely a huge box.
    asmc::VecN<asmc::Interval> q1(2), q2(2);
    for (int i = 0; i < 2; ++i) {
      q1(i) = asmc::Interval(p1(i));
      q2(i) = asmc::Interval(p2(i));
    }
    const asmc::VecN<asmc::Interval> Fp = tss_i.drift(q1, q2, asmc::Interval(0.0));
    for (int i = 0; i < 2; ++i) {
      RC_ASSERT(boost::numeric::in(f(i), Fp(i)));
      RC_ASSERT(boost::numeric::width(Fp(i)) <= 1e-9 * (1.0 + std::abs(f(i))));
    }
  });
}
