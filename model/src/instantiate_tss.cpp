// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// Explicit instantiation of the TSS model for the prebuilt scalars (STYLE A.2).
#define ASMC_TSS_NO_EXTERN_TEMPLATE
#include "asmc/model/tss.hpp"

namespace asmc {
#define ASMC_TSS_INSTANTIATE(SCALAR) template class TssTpl<SCALAR>;
ASMC_INSTANTIATE_DEFAULT_SCALARS(ASMC_TSS_INSTANTIATE)
#undef ASMC_TSS_INSTANTIATE
}  // namespace asmc
