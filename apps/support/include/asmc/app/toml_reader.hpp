// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Validated reading of TOML scenario files (toml++ behind this firewall). Every getter
/// names the file and the dotted key in its InputError; `finish()` refuses keys nobody
/// read, so a typo is an error, not a silent default. NaN and infinities are refused.
///
///   auto doc = TomlDocument::load("scenarios/tss_smc.toml", {"sim.h=1e-4"});
///   auto sim = doc.root().section("sim");
///   double h = sim.positive("h", 1e-3);
///   ...
///   doc.finish();   // unknown keys -> InputError
#include <Eigen/Dense>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace asmc::app {

class TomlDocument;

/// A view of one table of a document, addressed by its dotted prefix.
class TomlSection {
 public:
  bool has(const std::string& key) const;
  /// Keys present in this table (sorted).
  std::vector<std::string> keys() const;

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  double nonnegative(const std::string& key, double fallback) const;
  long long integer(const std::string& key, long long fallback) const;
  long long positive_integer(const std::string& key, long long fallback) const;
  /// An integer in [lo, hi]: anything else is refused naming the key and the range (never
  /// cut to a narrower type).
  long long integer_in(const std::string& key, long long fallback, long long lo,
                       long long hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback) const;
  /// A number array; `size` >= 0 enforces the length.
  Eigen::VectorXd vector(const std::string& key, int size = -1) const;
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback) const;
  /// An array of number arrays, all of length `cols` (>= 0 enforces).
  Eigen::MatrixXd matrix(const std::string& key, int cols = -1) const;
  std::vector<std::string> strings(const std::string& key) const;
  /// An array of string arrays (a matrix of formulas, by rows); rows may differ in length.
  std::vector<std::vector<std::string>> string_rows(const std::string& key) const;
  /// A non-empty array of distinct, non-empty strings (names of states, variables).
  std::vector<std::string> distinct_strings(const std::string& key) const;

  TomlSection section(const std::string& key) const;
  std::optional<TomlSection> optional_section(const std::string& key) const;
  /// Array of tables `[[key]]`.
  std::vector<TomlSection> sections(const std::string& key) const;

  /// This table with every key of `over` replacing or adding to its own, read as `over`:
  /// messages name over's keys, and a key of `over` that nobody reads fails finish().
  TomlSection overlaid_by(const TomlSection& over) const;

  /// "file: prefix.key", for messages.
  std::string where(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  friend class TomlDocument;
  TomlSection(std::shared_ptr<struct TomlState> state, std::string prefix, const void* table);
  const void* node(const std::string& key) const;  // marks key as read
  std::shared_ptr<struct TomlState> state_;
  std::string prefix_;
  const void* table_;
};

class TomlDocument {
 public:
  /// Parses `path` and applies `overrides` ("a.b.c=value", value in TOML syntax, or a bare
  /// word taken as a string). Parse errors name the file, line and column.
  static TomlDocument load(const std::filesystem::path& path,
                           const std::vector<std::string>& overrides = {});
  /// Parses TOML text (tests); `name` stands for the file in messages.
  static TomlDocument parse(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides = {});
  TomlSection root() const;
  /// Every key of the document must have been read; otherwise InputError naming it.
  void finish() const;
  /// finish() but for the keys inside `tables` (tables other commands own: a simulate
  /// scenario's [verify] and [check]).
  void finish_except(const std::vector<std::string>& tables) const;
  /// finish() for the keys inside `table` alone (the rest was checked by another reader).
  void finish_only(const std::string& table) const;
  const std::filesystem::path& path() const;
  /// The document as TOML text, overrides applied (a replayable scenario file).
  std::string text() const;

 private:
  std::shared_ptr<struct TomlState> state_;
};

}  // namespace asmc::app
