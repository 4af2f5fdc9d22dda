// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/singularity_setup.hpp"

#include <cmath>

#include "asmc/app/scenario.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/singularity/epsilon_policy.hpp"

namespace asmc::app {

SingularitySetup read_singularity_setup(const TomlSection& root, const std::string& plant_type,
                                        const std::string& controller_type) {
  SingularitySetup out;
  const auto s = root.optional_section("singularity");
  if (!s) return out;
  if (plant_type != "hexapod")
    root.fail("singularity", "the singularity monitor needs plant.type = \"hexapod\"");
  const HexapodParameters p = read_hexapod_parameters(root.section("plant"));
  SingularityMonitorSpec spec{
      Hexapod(p), s->positive("length", p.geometry.characteristic_length()), {}, {}};
  if (s->has("thresholds")) {
    const Eigen::VectorXd th = s->vector("thresholds");
    for (Eigen::Index i = 0; i < th.size(); ++i) {
      if (!(std::isfinite(th(i)) && th(i) > 0))
        s->fail("thresholds", "every threshold must be a positive number");
      spec.thresholds.push_back(th(i));
    }
  }
  if (const auto e = s->optional_section("epsilon")) {
    if (controller_type != "regularized_smc")
      e->fail("", "an epsilon policy needs controller.type = \"regularized_smc\"");
    singularity::EpsilonLaw law;
    law.threshold = e->positive("threshold", law.threshold);
    law.eps_min = e->nonnegative("eps_min", law.eps_min);
    law.eps_max = e->nonnegative("eps_max", law.eps_max);
    if (law.eps_max < law.eps_min) e->fail("eps_max", "must be >= eps_min");
    out.epsilon = singularity::sigma_min_epsilon(spec.hexapod, spec.length, law);
  }
  out.monitor.emplace(std::move(spec));
  return out;
}

}  // namespace asmc::app
