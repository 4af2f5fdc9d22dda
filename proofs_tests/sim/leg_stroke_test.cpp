// SPDX-License-Identifier: GPL-3.0-or-later
// Leg strokes (docs/hexapod.md, "Leg strokes"): poses of a recording whose leg lengths (4.6)
// leave [leg_length_min, leg_length_max] are flagged; expected lengths derived by hand from
// the SPEC 10 micrometre table, not from HexapodTpl::leg_lengths.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "asmc/common/errors.hpp"
#include "asmc/sim/leg_stroke.hpp"

namespace {

using asmc::LegStroke;

/// A recording of the columns trace_leg_stroke reads: t, X, Y, Z, phi1, phi2, phi3.
asmc::Recording poses(const std::vector<std::pair<double, double>>& t_and_z) {
  asmc::Recording rec({"t", "X", "Y", "Z", "phi1", "phi2", "phi3"});
  for (const auto& [t, z] : t_and_z) {
    Eigen::VectorXd row(7);
    row << t, 0, 0, z, 0, 0, 0;
    rec.append(row);
  }
  return rec;
}

// SPEC 10, leg 1 (and 2): A = (227600, 653800, -525000) um, B = (472800, 512200, -121400) um,
// so at a pure lift to height z the leg is sqrt(0.2452^2 + 0.1416^2 + z^2) m; legs 3-6 have
// horizontal offsets (0, 0.2830) m and (0.2451, -0.1415) m: shorter.
double leg1(double z) {
  return std::sqrt(0.2452 * 0.2452 + 0.1416 * 0.1416 + z * z);
}

}  // namespace

TEST_CASE("(4.6) leg stroke: a lifted pose outside the stroke is flagged, home is not",
          "[eq4.6][hexapod][stroke]") {
  const asmc::Hexapod h{asmc::HexapodParameters{}};
  const LegStroke stroke{0.48, 0.50};
  // home: leg 1 = 0.49302 m (inside); lifted 1 cm: leg 1 = 0.50124 m, 1.24 mm too long
  const auto rec = poses({{0.0, 0.4036}, {0.5, 0.4136}, {1.0, 0.4136}, {1.5, 0.4036}});
  const asmc::LegStrokeTrace tr = asmc::trace_leg_stroke(h, stroke, rec);
  CHECK(tr.samples == 4);
  CHECK(tr.out_samples == 2);
  CHECK(tr.first_time == 0.5);
  CHECK(tr.first_leg == 1);  // legs 1 and 2 are the longest (equal); the first is named
  CHECK(tr.worst_leg == 1);
  CHECK(tr.worst_excess == Approx(leg1(0.4136) - 0.50).epsilon(1e-9));
  CHECK(tr.worst_excess == Approx(1.2373e-3).margin(1e-6));
  CHECK(tr.max_length == Approx(leg1(0.4136)).epsilon(1e-12));
  CHECK_FALSE(asmc::leg_stroke_warning(tr).empty());

  const auto home = asmc::trace_leg_stroke(h, stroke, poses({{0.0, 0.4036}, {1.0, 0.4100}}));
  CHECK_FALSE(home.out_of_stroke());
  CHECK(home.first_leg == 0);
  CHECK(home.worst_excess == 0.0);
  CHECK(asmc::leg_stroke_warning(home).empty());
}

TEST_CASE("(4.6) leg stroke: a lowered pose is flagged against the minimum length",
          "[eq4.6][hexapod][stroke]") {
  const asmc::Hexapod h{asmc::HexapodParameters{}};
  // lowered 5 cm to z = 0.3536 m: legs 3 and 6 (horizontal offset (0, 0.2830) m) are the
  // shortest, sqrt(0.2830^2 + 0.3536^2) = 0.452904 m (legs 1, 2: 0.452997 m; 4, 5: 0.452912 m)
  const LegStroke stroke{0.46, 0.52};
  const auto tr = asmc::trace_leg_stroke(h, stroke, poses({{0.0, 0.4036}, {0.25, 0.3536}}));
  REQUIRE(tr.out_of_stroke());
  const double leg3 = std::sqrt(0.2830 * 0.2830 + 0.3536 * 0.3536);
  CHECK(tr.out_samples == 1);
  CHECK(tr.first_time == 0.25);
  CHECK(tr.worst_leg == 3);
  CHECK(tr.worst_excess == Approx(0.46 - leg3).epsilon(1e-9));
  CHECK(tr.min_length == Approx(leg3).epsilon(1e-12));
}

TEST_CASE("leg stroke: the default is +-14.1 mm about the SPEC 10 home legs", "[hexapod][stroke]") {
  const LegStroke d = asmc::default_leg_stroke(asmc::HexapodGeometry::telescope());
  // home legs 0.4929320 m (3, 6) .. 0.4930178 m (1, 2), from the micrometre table
  CHECK(d.min_length == Approx(0.4929320 - 0.0141).epsilon(1e-7));
  CHECK(d.max_length == Approx(leg1(0.4036) + 0.0141).epsilon(1e-9));
  CHECK(d.excess(0.49) == 0.0);
  CHECK(d.excess(d.max_length + 1e-3) == Approx(1e-3));
  CHECK(d.excess(d.min_length - 2e-3) == Approx(2e-3));
}

TEST_CASE("leg stroke: bad strokes are refused naming the key", "[hexapod][stroke]") {
  auto message = [](const LegStroke& s) {
    try {
      s.validate("f.toml: plant");
    } catch (const asmc::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message({0.48, 0.50}).empty());
  CHECK(message({0.50, 0.50}).find("leg_length_min") != std::string::npos);
  CHECK(message({0.51, 0.50}).find("leg_length_min") != std::string::npos);
  CHECK(message({-0.1, 0.50}).find("leg_length_min") != std::string::npos);
  CHECK(message({0.48, -0.5}).find("leg_length_max") != std::string::npos);
  CHECK(message({0.48, NAN}).find("leg_length_max") != std::string::npos);
  asmc::HexapodParameters p;
  p.leg_stroke = LegStroke{0.5, 0.4};
  CHECK_THROWS_WITH(p.validate("f.toml: plant"), Catch::Contains("plant.leg_length_min"));
}
