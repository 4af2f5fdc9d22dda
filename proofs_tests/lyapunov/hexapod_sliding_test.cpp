// SPDX-License-Identifier: GPL-3.0-or-later
// Property 1 of issue 6 on the telescope hexapod of section 4.2 / 5.2: sliding existence
// sigma_i sigma_i' < 0 for the conventional SMC (2.4)-(2.6) and the regularized SMC
// (2.23)-(2.26), certified with the interval bound on sigma_min(G) of (4.9) from
// singularity/ (lyapunov/sigma_min_sliding.hpp), checked against sampled closed loops.
#include <Eigen/SVD>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <random>

#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/sigma_min_sliding.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

using Factory = HexapodPlant;
using Prop = MarginProperty<SigmaMinSlidingMargins<Factory>>;

const Eigen::VectorXd kHome = (Eigen::VectorXd(6) << 0, 0, 0.4036, 0, 0, 0).finished();

/// The box: x1 = centre +- half, x2 in [-v, v], xi in [-xi_plus, xi_plus], then params.
IntervalVector domain(const Eigen::VectorXd& centre, const Eigen::VectorXd& half, double v,
                      double xi_plus, std::vector<Interval> params) {
  IntervalVector d(18 + params.size());
  for (int i = 0; i < 6; ++i) {
    d(i) = Interval(centre(i) - half(i), centre(i) + half(i));
    d(6 + i) = Interval(-v, v);
    d(12 + i) = Interval(-xi_plus, xi_plus);
  }
  for (std::size_t j = 0; j < params.size(); ++j) d(18 + j) = params[j];
  return d;
}

/// Study 5.2.1's law on the box d; the state scale is the widths of d's x1 and x2.
SigmaMinSlidingMargins<Factory> margins(SmcLaw law, const IntervalVector& d) {
  // Tait-Bryan angles: E regular here
  SigmaMinSlidingMargins<Factory> f(Factory{Hexapod(HexapodParameters{})});
  f.scale.resize(12);
  for (int i = 0; i < 12; ++i) f.scale(i) = boost::numeric::width(d(i));
  f.n = 6;
  f.law = law;
  f.smc.c = Eigen::VectorXd::Constant(6, 2.0);
  f.smc.x1_target = kHome;
  if (law == SmcLaw::Regularized) {
    f.smc.gain_from_bound = false;
    f.smc.gain_param = 0;
    f.eps_param = 1;
  } else {
    f.smc.gain_from_bound = true;  // k = L + rho
    f.smc.gain_param = 0;
    f.smc.bound_param = 1;
  }
  return f;
}

/// A counterexample x = (x1, x2, xi, ...) of study 5.2.1's surface (c = 2, x1* = home).
struct CounterexamplePoint {
  VecN<double> x1, x2, xi, c, sigma;
  explicit CounterexamplePoint(const Eigen::VectorXd& x)
      : x1(x.head(6)),
        x2(x.segment(6, 6)),
        xi(x.segment(12, 6)),
        c(VecN<double>::Constant(6, 2.0)),
        sigma(compute_sigma<double>(x1, x2, c, VecN<double>(kHome))) {}
  /// max_i sigma_i sigma_i': >= 0 where sliding existence (2.4) fails
  double worst(const VecN<double>& sigma_dot) const {
    double w = -1e300;
    for (int i = 0; i < 6; ++i) w = std::max(w, sigma(i) * sigma_dot(i));
    return w;
  }
};

Prop conventional(const IntervalVector& d) {
  auto f = margins(SmcLaw::Conventional, d);
  return Prop(f, "(2.4)-(2.6) hexapod", std::vector<std::string>(d.size(), "v"), d, true);
}
Prop regularized(const IntervalVector& d) {
  auto f = margins(SmcLaw::Regularized, d);
  return Prop(f, "(2.23) hexapod", std::vector<std::string>(d.size(), "v"), d, true);
}

Eigen::VectorXd sample(const IntervalVector& d, std::mt19937_64& gen) {
  Eigen::VectorXd x(d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i)
    x(i) = std::uniform_real_distribution<double>(d(i).lower(), d(i).upper())(gen);
  return x;
}

/// The closed loop x'' = f + G u + xi with u held over each period h (zero-order hold, the
/// sampled mode of chapter 5), integrated by odeint's RK4 with 10 substeps; returns sigma
/// at t = 0, h, 2h, ..., steps h.
std::vector<Eigen::VectorXd> sampled_sigma(const Hexapod& hex, const Eigen::VectorXd& x0,
                                           const Eigen::VectorXd& xi, double k, double h,
                                           int steps) {
  namespace odeint = boost::numeric::odeint;
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(6, 2.0);
  Eigen::VectorXd x = x0;
  std::vector<Eigen::VectorXd> out;
  odeint::runge_kutta4<Eigen::VectorXd, double, Eigen::VectorXd, double,
                       odeint::vector_space_algebra>
      rk;
  for (int s = 0; s <= steps; ++s) {
    const VecN<double> x1 = x.head(6), x2 = x.tail(6);
    out.push_back(compute_sigma<double>(x1, x2, VecN<double>(c), VecN<double>(kHome)));
    if (s == steps) break;
    ConventionalSmcLaw p;
    p.c = c;
    p.x1_target = kHome;  // VecN<double> from the dynamic vectors
    p.gain_mode = SmcGainMode::Fixed;
    p.k = k;
    const VecN<double> u =
        compute_conventional_smc(p, x1, x2, hex.drift(x1, x2, 0.0), hex.input_matrix(x1, 0.0));
    auto rhs = [&](const Eigen::VectorXd& y, Eigen::VectorXd& dy, double) {
      const Eigen::VectorXd q = y.head(6), dq = y.tail(6);
      dy.resize(12);
      dy << dq, hex.drift(q, dq, 0.0) + hex.input_matrix(q, 0.0) * u + xi;
    };
    for (int j = 0; j < 10; ++j) rk.do_step(rhs, x, 0.0, h / 10);
  }
  return out;
}

}  // namespace

TEST_CASE(
    "(2.4)-(2.6) hexapod sliding existence: certified on a singular-free pose box, "
    "consistent with sampled closed loops inside it",
    "[eq2.4][eq2.6][eq4.9][hexapod][lyapunov]") {
  const Eigen::VectorXd half =
      (Eigen::VectorXd(6) << 5e-3, 5e-3, 5e-3, 0.01, 0.01, 0.02).finished();
  const IntervalVector d = domain(kHome, half, 0.05, 0.1, {Interval(0.2), Interval(0.1)});
  const Prop prop = conventional(d);
  BnbSettings s;
  s.max_boxes = 4000;
  const auto r = verify(prop, s);
  INFO("boxes " << r.boxes << " certified " << r.certified_fraction);
  REQUIRE(r.verdict == Verdict::Certified);
  CHECK(!r.counterexample);
  // sampled closed loops from random states in the box: the claim in double at the start,
  // and every |sigma_i| that starts clear of the sampling's chattering band (k + xi+) h
  // shrinks over each of 20 periods of h = 1e-4 s
  const Hexapod hex{HexapodParameters{}};
  std::mt19937_64 gen(2026);
  int shrinking = 0, checked = 0;
  for (int n = 0; n < 40; ++n) {
    const Eigen::VectorXd x = sample(d, gen);
    CHECK(prop.margin_at(x) < 0.0);
    const double h = 1e-4, band = 2 * (0.3 + 0.1) * h * 20;
    const auto sig = sampled_sigma(hex, x.head(12), x.segment(12, 6), 0.3, h, 20);
    for (int i = 0; i < 6; ++i) {
      if (std::abs(sig[0](i)) < band) continue;
      ++checked;
      bool ok = true;
      for (std::size_t t = 1; t < sig.size(); ++t)
        ok = ok && std::abs(sig[t](i)) < std::abs(sig[t - 1](i));
      shrinking += ok;
    }
  }
  CHECK(checked > 100);
  CHECK(shrinking == checked);
}

TEST_CASE(
    "(2.4) hexapod sliding existence: a box crossing a mechanism singular pose is not "
    "certified",
    "[eq2.4][eq4.9][hexapod][lyapunov]") {
  const Hexapod hex{HexapodParameters{}};
  const double L = HexapodParameters{}.geometry.characteristic_length();
  Eigen::VectorXd start = kHome, dir = Eigen::VectorXd::Zero(6);
  start(3) = 0.55;
  dir(3) = 1.0;
  const double t = singularity::distance_to_singularity(hex, start, dir, L, 0.3);
  REQUIRE(t > 0.0);
  const Eigen::VectorXd singular = start + t * dir;
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(6, 1e-3);
  const IntervalVector d = domain(singular, half, 0.01, 0.1, {Interval(0.2), Interval(0.1)});
  auto f = margins(SmcLaw::Conventional, d);
  f.smc.x1_target = singular;
  const Prop prop(f, "(2.4) near singular", std::vector<std::string>(d.size(), "v"), d, true);
  BnbSettings s;
  s.max_boxes = 1500;
  const auto r = verify(prop, s);
  INFO("boxes " << r.boxes << " certified " << r.certified_fraction);
  CHECK(r.verdict == Verdict::Undecided);
  CHECK(r.certified_fraction < 1.0);
  CHECK(r.undecided_fraction > 0.0);
  // the law is still sliding wherever it is defined: nothing is refuted
  CHECK(!r.counterexample);
  CHECK(r.refuted_fraction == 0.0);
}

TEST_CASE(
    "(2.23)-(2.26) regularized SMC on the hexapod: refuted for a large eps with a "
    "counterexample of the closed loop",
    "[eq2.23][eq2.25][eq2.26][eq4.9][hexapod][lyapunov]") {
  const Eigen::VectorXd half =
      (Eigen::VectorXd(6) << 5e-3, 5e-3, 5e-3, 0.01, 0.01, 0.02).finished();
  BnbSettings s;
  s.max_boxes = 6000;
  const IntervalVector d = domain(kHome, half, 0.05, 0.1, {Interval(1.0), Interval(0.05)});
  const Prop prop = regularized(d);
  s.stop_at_counterexample = true;
  const auto r = verify(prop, s);
  INFO("large eps: boxes " << r.boxes);
  REQUIRE(r.verdict == Verdict::Refuted);
  REQUIRE(r.counterexample);
  CHECK(r.counterexample->rechecked);
  // by hand at the counterexample: sigma' = C x2 + f + G u + xi with u of (2.23)
  const CounterexamplePoint pt(r.counterexample->point);
  const Hexapod hex{HexapodParameters{}};
  const VecN<double> known = pt.c.cwiseProduct(pt.x2) + hex.drift(pt.x1, pt.x2, 0.0);
  const Eigen::MatrixXd G = hex.input_matrix(pt.x1, 0.0);
  const VecN<double> s_ = compute_sign(pt.sigma);
  const Eigen::MatrixXd A = G * G.transpose() + 0.05 * 0.05 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd u = -G.transpose() * A.ldlt().solve(Eigen::VectorXd(1.0 * s_ + known));
  CHECK(pt.worst(known + G * u + pt.xi) >= 0.0);
}

TEST_CASE(
    "(2.23)-(2.26) regularized SMC on the hexapod, eps = 1e-4: the property holds on the "
    "+-5 mm box and is certified once only poses are split",
    "[eq2.23][eq2.25][eq2.26][eq4.9][hexapod][lyapunov]") {
  const Eigen::VectorXd half =
      (Eigen::VectorXd(6) << 5e-3, 5e-3, 5e-3, 0.01, 0.01, 0.02).finished();
  const IntervalVector d = domain(kHome, half, 0.05, 0.1, {Interval(1.0), Interval(1e-4)});
  const Prop prop = regularized(d);
  // the claim in double, densely sampled (corners included): s_i sigma_i' of the closed
  // loop stays near -k + xi+ = -0.9 (m(eps) ~ 7e-4 with sigma_min(G) ~ 0.0038)
  std::mt19937_64 gen(7);
  double worst = -1e300;
  for (int n = 0; n < 4000; ++n) {
    Eigen::VectorXd x = sample(d, gen);
    if (n % 4 == 0)
      for (int i = 0; i < 18; ++i) x(i) = gen() & 1 ? d(i).upper() : d(i).lower();
    worst = std::max(worst, prop.margin_at(x));
  }
  CHECK(worst < -0.85);
  // the certificate needs sigma_min(G) >= ~4e-4 per box, which a pose box of +-1/4 of the
  // domain gives: the search must split poses only (splitting the velocities as well, as it
  // once did, left it undecided with 0% certified after 20000 boxes)
  BnbSettings s;
  s.max_boxes = 4000;
  const auto r = verify(prop, s);
  INFO("boxes " << r.boxes);
  REQUIRE(r.verdict == Verdict::Certified);
  CHECK(r.boxes < 4000);
  for (const auto& leaf : r.leaves)
    for (int i = 6; i < 12; ++i) CHECK(leaf.box(i).lower() == d(i).lower());
  // the split rule on its own: with only the natural enclosure of the interval matrix G
  // (CastPlant, no pose-box enclosure) the certificate needs pose boxes of about +-1/4 of the
  // domain; splitting poses only, that is ~2000 boxes (it was 0% certified after 20000 when
  // the velocities were split as well)
  SigmaMinSlidingMargins<CastPlant<Hexapod>> nat(CastPlant<Hexapod>{Hexapod(HexapodParameters{})});
  const auto& f = prop.functor();
  nat.n = f.n;
  nat.law = f.law;
  nat.smc = f.smc;
  nat.eps_param = f.eps_param;
  nat.scale = f.scale;
  const MarginProperty<SigmaMinSlidingMargins<CastPlant<Hexapod>>> natural_prop(
      nat, "(2.23) hexapod, natural G", std::vector<std::string>(d.size(), "v"), d, true);
  const auto rn = verify(natural_prop, s);
  INFO("natural enclosure: boxes " << rn.boxes);
  CHECK(rn.verdict == Verdict::Certified);
  CHECK(rn.boxes > 100);
  for (const auto& leaf : rn.leaves)
    for (int i = 6; i < 12; ++i) CHECK(leaf.box(i).lower() == d(i).lower());
}

namespace {

/// The conventional law of study 5.2.1 (c = 2, k = L + rho) with the platform's true mass in
/// `mass` and its inertia scaled by `inertia` (each a range), the law at the nominal values.
Prop mismatched(const IntervalVector& base, Interval mass, Interval inertia, double rho) {
  const HexapodParameters p;
  IntervalVector d(base.size() + 6);
  d.head(18) = base.head(18);
  d(18) = Interval(rho);
  d(19) = Interval(0.1);
  d(20) = mass;
  for (int i = 0; i < 3; ++i) d(21 + i) = inertia * Interval(p.inertia(i));
  auto f = margins(SmcLaw::Conventional, d);
  f.plant.mass_param = 2;
  f.plant.inertia_param = 3;
  f.param_scale = Eigen::VectorXd::Zero(6);
  for (int j = 2; j < 6; ++j) f.param_scale(j) = boost::numeric::width(d(18 + j));
  return Prop(f, "(2.4) hexapod, mass/inertia mismatch", std::vector<std::string>(d.size(), "v"), d,
              true);
}

}  // namespace

TEST_CASE(
    "(2.4)-(2.6) hexapod with a mass/inertia mismatch: +-1% certified with study 5.2.1's "
    "gains, +-10% refuted (the gravity feed-forward is off by 10%), certified with rho = 1.5",
    "[eq2.4][eq2.6][eq4.9][hexapod][mismatch][lyapunov]") {
  const Eigen::VectorXd half =
      (Eigen::VectorXd(6) << 5e-3, 5e-3, 5e-3, 0.01, 0.01, 0.02).finished();
  const IntervalVector base = domain(kHome, half, 0.05, 0.1, {});
  BnbSettings s;
  s.max_boxes = 6000;
  {
    const auto r = verify(mismatched(base, Interval(247.5, 252.5), Interval(0.99, 1.01), 0.2), s);
    INFO("+-1%: boxes " << r.boxes);
    CHECK(r.verdict == Verdict::Certified);
  }
  {
    s.stop_at_counterexample = true;
    const Prop prop = mismatched(base, Interval(225.0, 275.0), Interval(0.9, 1.1), 0.2);
    const auto r = verify(prop, s);
    INFO("+-10%: boxes " << r.boxes);
    REQUIRE(r.verdict == Verdict::Refuted);
    REQUIRE(r.counterexample);
    CHECK(r.counterexample->rechecked);
    // by hand: u from the nominal model, sigma' of the true one
    const Eigen::VectorXd x = r.counterexample->point;
    const CounterexamplePoint pt(x);
    HexapodParameters tp;
    tp.mass = x(20);
    tp.inertia = x.segment(21, 3);
    const Hexapod truth(tp), nominal{HexapodParameters{}};
    ConventionalSmcLaw p;
    p.c = pt.c;
    p.x1_target = kHome;
    p.gain_mode = SmcGainMode::Fixed;
    p.k = 0.3;
    const VecN<double> u = compute_conventional_smc(
        p, pt.x1, pt.x2, nominal.drift(pt.x1, pt.x2, 0.0), nominal.input_matrix(pt.x1, 0.0));
    CHECK(pt.worst(pt.c.cwiseProduct(pt.x2) + truth.drift(pt.x1, pt.x2, 0.0) +
                   truth.input_matrix(pt.x1, 0.0) * u + pt.xi) >= 0.0);
    s.stop_at_counterexample = false;
  }
  {
    s.max_boxes = 20000;
    const auto r = verify(mismatched(base, Interval(225.0, 275.0), Interval(0.9, 1.1), 1.5), s);
    INFO("+-10%, rho = 1.5: boxes " << r.boxes << " certified " << r.certified_fraction);
    CHECK(r.verdict == Verdict::Certified);
  }
}

TEST_CASE(
    "(2.3)-(2.5) hexapod Lyapunov decrease V' <= -rate sqrt(2V) with the sigma_min "
    "certificate: rate = rho / 2 certified, rate = 2 (rho + L) refuted",
    "[eq2.3][eq2.5][eq4.9][hexapod][lyapunov]") {
  const Eigen::VectorXd half =
      (Eigen::VectorXd(6) << 5e-3, 5e-3, 5e-3, 0.01, 0.01, 0.02).finished();
  const auto prop = [&](double rate) {
    const IntervalVector d =
        domain(kHome, half, 0.05, 0.1, {Interval(0.2), Interval(0.1), Interval(rate)});
    auto f = margins(SmcLaw::Conventional, d);
    f.claim = SmcClaim::LyapunovDecrease;
    f.smc.rate_param = 2;
    return Prop(f, "(2.3)-(2.5) hexapod", std::vector<std::string>(d.size(), "v"), d, false);
  };
  BnbSettings s;
  s.max_boxes = 6000;
  const auto ok = verify(prop(0.1), s);
  INFO("rate 0.1: boxes " << ok.boxes);
  CHECK(ok.verdict == Verdict::Certified);
  s.stop_at_counterexample = true;
  const auto bad = verify(prop(0.6), s);
  INFO("rate 0.6: boxes " << bad.boxes);
  REQUIRE(bad.verdict == Verdict::Refuted);
  REQUIRE(bad.counterexample);
  // V' + rate ||sigma|| > 0 there: with sigma' = -k s + xi, V' = -k ||sigma||_1 + sigma.xi
  const Eigen::VectorXd x = bad.counterexample->point;
  const VecN<double> c = VecN<double>::Constant(6, 2.0);
  const VecN<double> sigma =
      compute_sigma<double>(x.head(6), x.segment(6, 6), c, VecN<double>(kHome));
  const double vdot = -0.3 * sigma.lpNorm<1>() + sigma.dot(x.segment(12, 6));
  CHECK(vdot + 0.6 * sigma.norm() > 0.0);
}
