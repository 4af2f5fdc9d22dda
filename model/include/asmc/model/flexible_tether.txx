// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The tether models are compiled once per prebuilt scalar (model/src/flexible_tether.cpp).
#include "asmc/model/flexible_tether.hpp"
#include "asmc/scalar/default_scalars.hpp"

#ifndef ASMC_TETHER_NO_EXTERN_TEMPLATE
namespace asmc {
#define ASMC_TETHER_EXTERN(SCALAR)                 \
  extern template class FlexibleTetherTpl<SCALAR>; \
  extern template class RigidTetherTpl<SCALAR>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_TETHER_EXTERN)
#undef ASMC_TETHER_EXTERN
}  // namespace asmc
#endif
