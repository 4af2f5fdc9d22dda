// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/quote.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace asmc::app {
namespace {
bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}
}  // namespace

std::string gnuplot_quoted(std::string_view text) {
  // gnuplot 5.4 misreads doubled quotes ('') at the start of a literal or in a run, and a
  // quote inside "'" confuses its macro scanner ('@m' after it is expanded): an apostrophe
  // is the expression sprintf("%c",39), joined to the literals by the `.` operator
  std::string q = "'";
  for (const char c : text) {
    if (c == '\'')
      q += "'.sprintf(\"%c\",39).'";
    else
      q += is_control(c) ? ' ' : c;
  }
  return q + "'";
}

std::string toml_quoted(std::string_view text) {
  std::string q = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        q += "\\\"";
        break;
      case '\\':
        q += "\\\\";
        break;
      case '\n':
        q += "\\n";
        break;
      case '\t':
        q += "\\t";
        break;
      case '\r':
        q += "\\r";
        break;
      default:
        if (is_control(c)) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(c));
          q += buf;
        } else {
          q += c;
        }
    }
  }
  return q + "\"";
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string shell_quoted(std::string_view text) {
  const auto plain = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
  };
  if (!text.empty() && std::all_of(text.begin(), text.end(), plain)) return std::string(text);
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace asmc::app
