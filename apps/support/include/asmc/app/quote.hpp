// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// One quoting function per output language (docs/trust.md). Every user string (a scenario's
/// `name`, a property name, a path) that lands in a gnuplot script, a TOML file or a CSV file
/// goes through these (and a path shown in a command line, shell_quoted); JSON is written by
/// nlohmann::json, which escapes by itself.
#include <string>
#include <string_view>

namespace asmc::app {

/// A gnuplot string expression of single-quoted literals: control characters (newline,
/// tab, ...) shown as spaces, each `'` written sprintf("%c",39) and joined by `.`
/// ('it'.sprintf("%c",39).'s'), never doubled nor inside "'" (gnuplot 5.4 misreads both).
/// gnuplot does no backquote, macro or backslash substitution inside single quotes (it does
/// run backquotes inside double quotes, so no other text is ever double-quoted): the text
/// is shown as it is and runs nothing.
std::string gnuplot_quoted(std::string_view text);

/// A TOML basic string literal ("..."): `"` and `\` escaped, control characters as \n, \t,
/// \uXXXX; other UTF-8 kept as it is.
std::string toml_quoted(std::string_view text);

/// A CSV field (RFC 4180): the text itself, or double-quoted with `"` doubled when it holds
/// a comma, a quote, a newline or a carriage return.
std::string csv_field(std::string_view text);

/// A POSIX shell word for a command line shown to the user (report.json's replay command):
/// the text itself when it holds only letters, digits and `_@%+=:,./-`, otherwise
/// single-quoted with each `'` written '\'' ; the shell reads it back as the text and
/// expands nothing of it.
std::string shell_quoted(std::string_view text);

}  // namespace asmc::app
