// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The one number format of asmc's output files (CSV, TOML, .dat, .off; docs/scenarios.md
/// "Number format"): the shortest decimal text that reads back as the same double
/// (std::to_chars), e.g. 0.3 rather than %.17g's 0.29999999999999999, and never fewer digits
/// than the value needs (%.12g would change it). Python's float(), MATLAB's str2double and
/// numpy read every cell back bit for bit. nan and inf print as "nan", "inf", "-inf".
///
///   out << asmc::shortest(x) << "," << asmc::shortest(y);
///   std::string s = asmc::shortest_text(0.1);   // "0.1"
#include <charconv>
#include <ostream>
#include <string>

namespace asmc {

/// Appends the shortest round-trip text of v to s.
inline void append_shortest(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

/// The shortest round-trip text of v.
inline std::string shortest_text(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

/// As a TOML float: "x.0" where the shortest text has no '.', exponent, nan or inf.
inline std::string toml_float_text(double v) {
  std::string s = shortest_text(v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

/// `out << shortest(v)`: writes the shortest round-trip text of v.
struct Shortest {
  double value;
};
inline Shortest shortest(double v) {
  return {v};
}
inline std::ostream& operator<<(std::ostream& out, Shortest s) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, s.value);
  return out.write(buf, r.ptr - buf);
}

}  // namespace asmc
