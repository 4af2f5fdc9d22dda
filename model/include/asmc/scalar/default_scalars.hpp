// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The one list of prebuilt scalars (STYLE A.3). A model's src/instantiate_*.cpp expands
/// ASMC_INSTANTIATE_DEFAULT_SCALARS(MACRO) to compile it for each; its .txx declares them
/// `extern template` so users do not recompile. Adding a scalar is one edit here.
///
/// double: simulation. AutoDiff: gradients. Interval (lyapunov's verified evaluation) and
/// exact numbers (CGAL) instantiate the same templates from the headers where needed.
#define ASMC_INSTANTIATE_DEFAULT_SCALARS(MACRO) \
  MACRO(double)                                 \
  MACRO(::asmc::AutoDiff)
