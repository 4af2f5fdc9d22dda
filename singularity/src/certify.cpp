// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/certify.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <deque>

#include "asmc/common/errors.hpp"
#include "asmc/scalar/interval.hpp"
#include "asmc/singularity/singular_value_bound.hpp"

namespace asmc::singularity {
namespace {

struct Box {
  VecN<double> lo, hi;
};

double det_at(const Hexapod& h, const VecN<double>& q, double L) {
  return leg_line_matrix<double>(h, q, LineForm::UnitConsistent, L).determinant();
}

/// The coordinate to bisect: the largest w_k ||C dW/dq_k(c)||_inf, the first-order share of
/// coordinate k in || I - C W(box) || (w_k: box width, C = W(c)^-1, dW/dq_k by central
/// differences). Every coordinate is weighed by its own effect on W, so neither metres nor
/// radians nor the choice of L decide. Falls back to the widest box side (metres and radians)
/// where W(c) is not invertible.
int split_coordinate(const Hexapod& h, const Box& b, double L) {
  const VecN<double> c = 0.5 * (b.lo + b.hi);
  const Eigen::FullPivLU<Mat6<double>> lu(
      leg_line_matrix<double>(h, c, LineForm::UnitConsistent, L));
  int best = 0;
  double best_score = -1;
  for (int k = 0; k < 6; ++k) {
    const double w = b.hi(k) - b.lo(k);
    double score = w;
    if (lu.isInvertible() && w > 0) {
      const double d = 1e-6;
      VecN<double> up = c, down = c;
      up(k) += d;
      down(k) -= d;
      const Mat6<double> dW = (leg_line_matrix<double>(h, up, LineForm::UnitConsistent, L) -
                               leg_line_matrix<double>(h, down, LineForm::UnitConsistent, L)) /
                              (2 * d);
      score = w * lu.solve(dW).cwiseAbs().rowwise().sum().maxCoeff();
    }
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  return best;
}

/// Sound test: true when every line matrix over the box is nonsingular.
bool certainly_regular(const HexapodTpl<Interval>& hi, const Hexapod& h, const Box& b, double L) {
  VecN<Interval> q(6);
  for (int k = 0; k < 6; ++k) q(k) = Interval(b.lo(k), b.hi(k));
  Mat6<Interval> W;
  try {
    W = leg_line_matrix<Interval>(hi, q, LineForm::UnitConsistent, Interval(L));
  } catch (const std::exception&) {
    return false;  // e.g. an empty interval from a degenerate leg: undecided
  }
  const VecN<double> mid = 0.5 * (b.lo + b.hi);
  const Mat6<double> Wm = leg_line_matrix<double>(h, mid, LineForm::UnitConsistent, L);
  Eigen::FullPivLU<Mat6<double>> lu(Wm);
  if (!lu.isInvertible()) return false;
  const Mat6<Interval> C = lu.inverse().cast<Interval>();
  const Mat6<Interval> R = Mat6<Interval>::Identity() - C * W;
  for (int i = 0; i < 6; ++i) {
    Interval row(0.0);
    for (int j = 0; j < 6; ++j) row += Interval(boost::numeric::norm(R(i, j)));
    if (!(row.upper() < 1.0)) return false;
  }
  return true;
}

/// The mean-value test: sigma_min of W over the box bounded below by the mean-value form
/// W(c) + sum_k dW/dq_k(box) (q_k - c_k) intersected with the natural enclosure
/// (enclose_line_matrix_sigma_min, PoseEnclosure::Best): a positive lower bound proves
/// det W != 0 on the box.
bool mean_value_regular(const Hexapod& h, const Box& b, double L) {
  IntervalVector pose(6);
  for (int k = 0; k < 6; ++k) pose(k) = Interval(b.lo(k), b.hi(k));
  return enclose_line_matrix_sigma_min(h, pose, L, PoseEnclosure::Best).lower() > 0.0;
}

void check_spec(const CertifySpec& s, const std::string& where) {
  if (s.lower.size() != 6 || s.upper.size() != 6 || !s.lower.allFinite() || !s.upper.allFinite())
    throw InputError(where + ".lower", "six finite numbers expected for lower and upper");
  for (int k = 0; k < 6; ++k)
    if (!(s.lower(k) <= s.upper(k)))
      throw InputError(where + ".upper", "needs lower <= upper in every coordinate");
  if (s.max_boxes < 1) throw InputError(where + ".max_boxes", "must be positive");
  if (!(s.min_width > 0)) throw InputError(where + ".min_width", "must be positive");
}

/// det E of the orientation coordinates over the box, as an interval: may it vanish?
bool coordinates_possibly_singular(const Hexapod& h, const CertifySpec& s) {
  Eigen::Matrix<Interval, 3, 1> phi;
  for (int k = 0; k < 3; ++k) phi(k) = Interval(s.lower(3 + k), s.upper(3 + k));
  const Interval d = hexapod_rate_map_determinant<Interval>(h.orientation(), phi);
  return d.lower() <= 0.0 && d.upper() >= 0.0;
}

/// det changes sign between the root's centre and c (or vanishes at c): the singular pose on
/// the segment between them, located by TOMS 748, ends the search.
void record_singular_pose(const Hexapod& h, const VecN<double>& centre, const VecN<double>& c,
                          double det0, double dc, double L, CertifyResult& r) {
  auto f = [&](double t) { return det_at(h, VecN<double>(centre + t * (c - centre)), L); };
  boost::uintmax_t iters = 200;
  const auto root_t =
      dc == 0.0 ? std::pair<double, double>(1.0, 1.0)
                : boost::math::tools::toms748_solve(
                      f, 0.0, 1.0, det0, dc, boost::math::tools::eps_tolerance<double>(52), iters);
  const double t = 0.5 * (root_t.first + root_t.second);
  r.singular_pose = VecN<double>(centre + t * (c - centre));
  r.singular_det = f(t);
  r.outcome = "singular";
  r.undecided_fraction = 1 - r.certified_fraction;
}

}  // namespace

CertifyResult certify_box(const Hexapod& h, double geometry_length, const CertifySpec& s,
                          const std::string& where) {
  check_spec(s, where);
  check_interval_rounding();
  CertifyResult r;
  r.length = s.length > 0 ? s.length : geometry_length;
  const double L = r.length;
  const HexapodTpl<Interval> hi = h.cast<Interval>();
  r.coordinates_possibly_singular = coordinates_possibly_singular(h, s);
  const Box root{s.lower, s.upper};
  auto volume = [&](const Box& b) {
    double v = 1;
    for (int k = 0; k < 6; ++k) {
      const double w0 = root.hi(k) - root.lo(k);
      if (w0 > 0) v *= (b.hi(k) - b.lo(k)) / w0;
    }
    return v;
  };
  const VecN<double> centre = 0.5 * (root.lo + root.hi);
  const double det0 = det_at(h, centre, L);
  if (det0 == 0.0) {
    r.outcome = "singular";
    r.singular_pose = centre;
    r.singular_det = 0.0;
    r.undecided_fraction = 1;
    return r;
  }
  std::deque<Box> queue{root};
  long long undecided_boxes = 0;
  while (!queue.empty()) {
    if (r.boxes >= s.max_boxes) break;
    Box b = queue.front();
    queue.pop_front();
    ++r.boxes;
    const VecN<double> c = 0.5 * (b.lo + b.hi);
    const double dc = det_at(h, c, L);
    if ((dc < 0) != (det0 < 0) || dc == 0.0) {
      record_singular_pose(h, centre, c, det0, dc, L, r);
      return r;
    }
    if (certainly_regular(hi, h, b, L) || mean_value_regular(h, b, L)) {
      ++r.certified_boxes;
      r.certified_fraction += volume(b);
      continue;
    }
    if ((b.hi - b.lo).maxCoeff() < s.min_width) {
      r.undecided_fraction += volume(b);
      ++undecided_boxes;
      continue;
    }
    const int k_split = split_coordinate(h, b, L);
    Box left = b, right = b;
    const double m = 0.5 * (b.lo(k_split) + b.hi(k_split));
    left.hi(k_split) = m;
    right.lo(k_split) = m;
    queue.push_back(left);
    queue.push_back(right);
  }
  for (const auto& b : queue) r.undecided_fraction += volume(b);
  r.outcome = queue.empty() && undecided_boxes == 0 ? "certified" : "undecided";
  return r;
}

}  // namespace asmc::singularity
