// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The circuit enumeration shared by the numeric (grassmann.cpp) and exact
/// (grassmann_cgal.cpp) classifications: every minimal dependent subset of n <= 6 lines.
#include <string>
#include <vector>

#include "asmc/singularity/grassmann.hpp"

namespace asmc::singularity::detail {

/// The elements of `all` selected by the bits of `mask`.
template <class T>
std::vector<T> subset_of(const std::vector<T>& all, int mask) {
  std::vector<T> s;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (mask & (1 << i)) s.push_back(all[i]);
  return s;
}

/// Appends to r.circuits every subset of `rows` (size n <= 6) of rank k - 1 (k elements)
/// whose every k - 1 subset has rank k - 1 too; `rank_of(rows subset)` decides ranks,
/// `label_of(mask)` names the circuit (the seed's label).
template <class Row, class RankOf, class LabelOf>
void append_circuits(const std::vector<Row>& rows, RankOf rank_of, LabelOf label_of,
                     GrassmannResult& r) {
  const int n = static_cast<int>(rows.size());
  for (int mask = 1; mask < (1 << n); ++mask) {
    const int k = __builtin_popcount(static_cast<unsigned>(mask));
    if (k < 2 || rank_of(subset_of(rows, mask)) != k - 1) continue;
    bool minimal = true;
    for (int i = 0; i < n && minimal; ++i)
      if ((mask & (1 << i)) && rank_of(subset_of(rows, mask & ~(1 << i))) != k - 1) minimal = false;
    if (!minimal) continue;
    Circuit c;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) c.lines.push_back(i);
    c.rank = k - 1;
    c.label = label_of(mask);
    c.condition = describe_label(c.label);
    r.circuits.push_back(std::move(c));
  }
}

}  // namespace asmc::singularity::detail
