// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Leg strokes along a recorded hexapod run (docs/hexapod.md, "Leg strokes"): the poses of
/// the recording whose leg lengths (4.6) leave the actuators' stroke.
#include <string>

#include "asmc/model/hexapod.hpp"
#include "asmc/sim/recorder.hpp"

namespace asmc {

struct LegStrokeTrace {
  LegStroke stroke;
  long samples = 0;                       ///< recorded samples checked
  long out_samples = 0;                   ///< samples with at least one leg out of stroke
  double first_time = -1;                 ///< time of the first sample out of stroke (-1: none)
  int first_leg = 0;                      ///< leg (1..6) most out of stroke at first_time (0: none)
  double worst_excess = 0;                ///< largest LegStroke::excess over samples and legs [m]
  int worst_leg = 0;                      ///< its leg (1..6; 0: none)
  double worst_time = -1;                 ///< its time (-1: none)
  double min_length = 0, max_length = 0;  ///< extremes of every leg length over the run [m]

  bool out_of_stroke() const { return out_samples > 0; }
};

/// Checks every recorded pose: `rec` holds the column "t" and the hexapod coordinates
/// "X", "Y", "Z", "phi1", "phi2", "phi3" (make_hexapod_plant's names); throws
/// std::out_of_range when one is missing.
LegStrokeTrace trace_leg_stroke(const Hexapod& hexapod, const LegStroke& stroke,
                                const Recording& rec);

/// The one-line warning of a run out of stroke ("" when every pose is inside it): first time,
/// leg, worst excess in mm and the count of samples.
std::string leg_stroke_warning(const LegStrokeTrace& trace);

}  // namespace asmc
