// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Prebuilt instantiations of HexapodTpl (STYLE A.2), compiled in model/src/hexapod.cpp.
#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/default_scalars.hpp"

namespace asmc {
#define ASMC_HEXAPOD_EXTERN(S) extern template class HexapodTpl<S>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_HEXAPOD_EXTERN)
#undef ASMC_HEXAPOD_EXTERN
}  // namespace asmc
