// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/flexible_scenario.hpp"

#include <exception>

namespace asmc::app {

FlexibleTetherParameters read_tether_parameters(const TomlSection& t, FlexibleTetherParameters p) {
  p.segments = static_cast<int>(t.integer_in("segments", p.segments, 1, 1000000));
  p.carrier_mass = t.positive("carrier_mass", p.carrier_mass);
  p.module_mass = t.positive("module_mass", p.module_mass);
  p.tether_mass = t.positive("tether_mass", p.tether_mass);
  p.tether_length = t.positive("tether_length", p.tether_length);
  p.elastic_modulus = t.positive("elastic_modulus", p.elastic_modulus);
  p.cross_section = t.positive("cross_section", p.cross_section);
  p.damping = t.nonnegative("damping", p.damping);
  p.mu = t.positive("mu", p.mu);
  p.orbit_radius = t.positive("orbit_radius", p.orbit_radius);
  p.omega_z = t.number("omega_z", p.omega_z);
  try {
    (void)FlexibleTether(p);
  } catch (const std::exception& e) {  // the model's own validation names the parameter
    t.fail("", e.what());
  }
  return p;
}

std::optional<FlexibleLoopSettings> read_flexible_loop(const TomlSection& root,
                                                       const std::string& plant_type,
                                                       const TssParameters& design) {
  const auto t = root.optional_section("flexible");
  if (!t) return std::nullopt;
  if (plant_type != "tss")
    t->fail("", "the flexible tether replaces the TSS model (4.3): needs [plant] type = \"tss\"");
  FlexibleTetherParameters defaults;
  defaults.carrier_mass = design.mass;
  defaults.tether_length = design.tether_length;
  defaults.mu = design.mu;
  defaults.orbit_radius = design.orbit_radius;
  defaults.omega_z = design.omega_z;
  FlexibleLoopSettings loop;
  loop.tether = read_tether_parameters(*t, defaults);
  loop.design_inertia = design.inertia_s;
  loop.inertia = t->choice("inertia", {"physical", "matched"}, "physical");
  if (loop.inertia == "matched") {
    if (t->has("tether_length"))
      t->fail("tether_length", "is chosen by inertia = \"matched\"; give one of the two");
    loop.tether = with_rod_inertia(loop.tether, design.inertia_s);
  }
  loop.abs_tol = t->positive("abs_tol", loop.abs_tol);
  loop.rel_tol = t->positive("rel_tol", loop.rel_tol);
  return loop;
}

}  // namespace asmc::app

namespace asmc::app {

nlohmann::json flexible_summary(const FlexibleLoopSettings& loop, const Recording& rec) {
  const FlexibleTether m(loop.tether);
  const auto& p = loop.tether;
  nlohmann::json j;
  j["inertia"] = loop.inertia;
  j["segments"] = p.segments;
  j["tether_length"] = p.tether_length;
  j["carrier_mass"] = p.carrier_mass;
  j["module_mass"] = p.module_mass;
  j["tether_mass"] = p.tether_mass;
  j["elastic_modulus"] = p.elastic_modulus;
  j["cross_section"] = p.cross_section;
  j["damping"] = p.damping;
  j["rod_inertia"] = m.rod_inertia();
  j["design_inertia"] = loop.design_inertia;
  j["inertia_ratio"] = m.rod_inertia() / loop.design_inertia;
  j["abs_tol"] = loop.abs_tol;
  j["rel_tol"] = loop.rel_tol;
  if (rec.rows() > 0) {
    j["tension_min"] = rec.column("tension_min").minCoeff();
    j["tension_max"] = rec.column("tension_max").maxCoeff();
    j["slack_samples"] = (rec.column("slack_segments").array() > 0).count();
    j["max_bend"] = rec.column("bend").maxCoeff();
  }
  return j;
}

}  // namespace asmc::app
