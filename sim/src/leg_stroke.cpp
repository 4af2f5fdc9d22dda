// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/leg_stroke.hpp"

#include <array>
#include <cmath>
#include <sstream>

namespace asmc {

LegStrokeTrace trace_leg_stroke(const Hexapod& hexapod, const LegStroke& stroke,
                                const Recording& rec) {
  static const std::array<const char*, 6> names{"X", "Y", "Z", "phi1", "phi2", "phi3"};
  std::array<std::size_t, 6> col{};
  for (std::size_t k = 0; k < 6; ++k) col[k] = rec.index(names[k]);
  const std::size_t t_col = rec.index("t");
  LegStrokeTrace tr;
  tr.stroke = stroke;
  tr.min_length = INFINITY;
  tr.max_length = -INFINITY;
  VecN<double> q(6);
  for (std::size_t r = 0; r < rec.rows(); ++r) {
    for (std::size_t k = 0; k < 6; ++k) q(static_cast<Eigen::Index>(k)) = rec.at(r, col[k]);
    const auto l = hexapod.leg_lengths(q);
    tr.min_length = std::min(tr.min_length, l.minCoeff());
    tr.max_length = std::max(tr.max_length, l.maxCoeff());
    double worst = 0;
    int leg = 0;
    for (int i = 0; i < 6; ++i)
      if (stroke.excess(l(i)) > worst) worst = stroke.excess(l(i)), leg = i + 1;
    ++tr.samples;
    if (leg == 0) continue;
    const double t = rec.at(r, t_col);
    if (tr.out_samples++ == 0) tr.first_time = t, tr.first_leg = leg;
    if (worst > tr.worst_excess) tr.worst_excess = worst, tr.worst_leg = leg, tr.worst_time = t;
  }
  return tr;
}

std::string leg_stroke_warning(const LegStrokeTrace& tr) {
  if (!tr.out_of_stroke()) return "";
  std::ostringstream os;
  os << "leg " << tr.first_leg << " leaves its stroke [" << tr.stroke.min_length << ", "
     << tr.stroke.max_length << "] m at t = " << tr.first_time << " s; worst excess "
     << tr.worst_excess * 1e3 << " mm (leg " << tr.worst_leg << ", t = " << tr.worst_time << " s); "
     << tr.out_samples << " of " << tr.samples << " samples out of stroke";
  return os.str();
}

}  // namespace asmc
