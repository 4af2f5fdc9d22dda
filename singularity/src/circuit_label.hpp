// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The seed's label of one circuit (appendix C.2), written once for the numeric
/// (grassmann.cpp, tolerances) and the exact (grassmann_cgal.cpp, CGAL predicates)
/// classifications (STYLE A.6/A.7: the label logic takes a predicates object).
///
/// Requirements on `Predicates` (the lines of the circuit are indexed 0..size()-1):
///   std::size_t size()                        number of lines of the circuit (2..6)
///   bool meet(i, j)                           lines i and j coplanar (meet, possibly at infinity)
///   bool parallel(i, j)                       lines i and j parallel
///   bool directions_coplanar(i, j, k)         det of the three directions vanishes
///   Number type; std::array<Number, 3> pencil_form()
///                                             five lines: the quadratic form c.c_bar on their
///                                             2-D pencil of complexes, entries (q11, q12, q22)
///   Number complex_form()                     six lines: c.c_bar of their one complex
///   int sign(const Number&)                   -1, 0 or 1 (numeric: 0 within the tolerance)
#include <array>
#include <cstddef>
#include <string>

#include "asmc/common/errors.hpp"

namespace asmc::singularity::detail {

/// Four lines of a circuit (rank 3): 3a regulus, 3b two pencils, 3c concurrent, 3d coplanar.
template <class Predicates>
std::string label_four(const Predicates& p) {
  int meeting = 0, pairs = 0;
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j, ++pairs) meeting += p.meet(i, j);
  if (meeting == 0) return "3a";
  if (meeting < pairs) return "3b";
  // pairwise meeting and no three in a pencil: one common point (possibly at infinity: all
  // parallel) or one common plane (then the directions are coplanar, not all parallel)
  const bool all_parallel = p.parallel(0, 1) && p.parallel(0, 2) && p.parallel(0, 3);
  return p.directions_coplanar(0, 1, 2) && !all_parallel ? "3d" : "3c";
}

/// Five lines (rank 4): the number of real roots of the binary form (q11, q12, q22).
template <class Predicates>
std::string label_five(const Predicates& p) {
  const auto q = p.pencil_form();
  if (p.sign(q[0]) == 0 && p.sign(q[1]) == 0 && p.sign(q[2]) == 0) return "4d";
  const int disc = p.sign(q[1] * q[1] - q[0] * q[2]);
  return disc > 0 ? "4b" : (disc < 0 ? "4a" : "4c");
}

/// The seed's label of a circuit of p.size() lines.
template <class Predicates>
std::string label_with(const Predicates& p) {
  switch (p.size()) {
    case 2:
      return "1";
    case 3:
      return "2";
    case 4:
      return label_four(p);
    case 5:
      return label_five(p);
    case 6:
      return p.sign(p.complex_form()) == 0 ? "5b" : "5a";
    default:
      throw InputError("grassmann", "a circuit has 2 to 6 lines");
  }
}

}  // namespace asmc::singularity::detail
