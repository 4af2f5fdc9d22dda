// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// NumPy's .npy format, version 1.0, for a C-order 2-D float64 array (what `numpy.load`
/// reads directly; the format: numpy.lib.format): the magic "\x93NUMPY", the version bytes
/// 1 0, the header length (uint16, little-endian), then the header, a Python dict literal
/// {'descr': '<f8', 'fortran_order': False, 'shape': (rows, cols)} padded with spaces and
/// ended by '\n' so that the data starts at a multiple of 64 bytes; then rows x cols
/// little-endian doubles, row by row.
///
///   std::ofstream f("a.npy", std::ios::binary);
///   f << asmc::npy_header(rows, 7);
///   asmc::write_npy_values(f, values);   // rows * 7 doubles, any number of calls
#include <bit>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>

namespace asmc {

/// The magic, version, header length and header of a (rows, cols) float64 C-order array.
inline std::string npy_header(std::size_t rows, std::size_t cols) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(rows) +
                     ", " + std::to_string(cols) + ")}";
  constexpr std::size_t kPreamble = 10;  // magic (6), version (2), header length (2)
  const std::size_t total = (kPreamble + dict.size() + 1 + 63) / 64 * 64;
  const std::size_t length = total - kPreamble;
  if (length > 0xffff) throw std::length_error("npy header longer than 65535 bytes");
  dict.resize(length - 1, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(length & 0xff);
  out += static_cast<char>(length >> 8);
  return out + dict;
}

/// Writes `values` as little-endian doubles (the '<f8' of npy_header).
inline void write_npy_values(std::ostream& out, std::span<const double> values) {
  static_assert(sizeof(double) == 8);
  if constexpr (std::endian::native == std::endian::little) {
    out.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(values.size_bytes()));
  } else {
    for (double v : values) {
      const auto bits = std::bit_cast<std::uint64_t>(v);
      char b[8];
      for (int k = 0; k < 8; ++k) b[k] = static_cast<char>((bits >> (8 * k)) & 0xff);
      out.write(b, 8);
    }
  }
}

}  // namespace asmc
