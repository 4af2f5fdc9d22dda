// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The TSS model is compiled once for each prebuilt scalar (model/src/instantiate_tss.cpp);
/// other scalars (intervals, GiNaC::ex) instantiate it from tss.hxx.
#include "asmc/model/tss.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/default_scalars.hpp"

#ifndef ASMC_TSS_NO_EXTERN_TEMPLATE
namespace asmc {
#define ASMC_TSS_EXTERN(SCALAR) extern template class TssTpl<SCALAR>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_TSS_EXTERN)
#undef ASMC_TSS_EXTERN
}  // namespace asmc
#endif
