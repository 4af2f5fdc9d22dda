// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// Fuzz target: the formula parser (filippov/formula.hpp) as compare and verify use it.
/// The input is one formula over x1, x2, u, k, t; it is parsed, differentiated, compiled and
/// evaluated. A clean refusal is an InputError; anything else (a crash, a sanitizer report,
/// another exception) is a finding (docs/trust.md, "Fuzzing").
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/expr/formula.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> symbols = {"x1", "x2", "u", "k", "t"};
  const std::vector<double> point = {0.25, -1.5, 2.0, 3.0, 0.125};
  try {
    const auto e = asmc::expr::Expression::parse(text, symbols, "fuzz: formula");
    (void)e.compile().eval<double>(point);
    (void)e.diff("x1").compile().eval<double>(point);
    (void)e.is_affine_in("u");
  } catch (const asmc::InputError&) {
    // the clean refusal
  }
  return 0;
}
