// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/toml_reader.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <list>
#include <set>
#include <sstream>

#include "asmc/common/errors.hpp"

namespace asmc::app {

struct TomlState {
  toml::table root;
  std::string file;
  std::filesystem::path path;
  std::set<std::string> read;
  std::list<toml::table> overlays;  // tables made by overlaid_by (stable addresses)
};

namespace {

std::string join(const std::string& prefix, const std::string& key) {
  if (key.empty()) return prefix;
  return prefix.empty() ? key : prefix + "." + key;
}

const toml::table* as_table(const void* p) {
  return static_cast<const toml::table*>(p);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

double finite_number(const TomlSection& s, const std::string& key, const toml::node& n) {
  if (!n.is_number()) s.fail(key, "expected a number, got " + type_name(n));
  const double v = n.value<double>().value();
  if (!std::isfinite(v)) s.fail(key, "must be finite (got " + std::to_string(v) + ")");
  return v;
}

/// True when `s` is valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF): TOML
/// text must be, and a --set value that is not would print as an unreadable scenario.
bool is_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80           ? 0
                  : (c >> 5) == 0x6  ? 1
                  : (c >> 4) == 0xE  ? 2
                  : (c >> 3) == 0x1E ? 3
                                     : -1;
    if (n < 0 || i + static_cast<std::size_t>(n) >= s.size()) return false;
    std::uint32_t cp = n == 0 ? c : c & (0x3F >> n);
    for (int k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    static constexpr std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

void apply_override(toml::table& root, const std::string& file, const std::string& assignment) {
  if (!is_utf8(assignment)) throw InputError(file, "--set: the assignment is not valid UTF-8");
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(file, "--set '" + assignment + "': expected key=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  if (path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
    throw InputError(file, "--set '" + assignment + "': empty segment in the key '" + path + "'");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}};  // a bare word is a string
  }
  toml::table* t = &root;
  std::stringstream ss(path);
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) {
    // bare TOML keys only (every documented key is one): a quote, a space or non-ASCII text
    // in a key would be printed into replay.toml as TOML that reads back differently
    const auto bare = [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; };
    if (!std::all_of(part.begin(), part.end(), bare))
      throw InputError(file, "--set '" + assignment + "': '" + part +
                                 "' is not a bare key (letters, digits, _ and -)");
    parts.push_back(part);
  }
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = t->get(parts[i]);
    if (child == nullptr) {
      t->insert(parts[i], toml::table{});
      child = t->get(parts[i]);
    }
    if (!child->is_table())
      throw InputError(file, "--set " + path + ": " + parts[i] + " is not a table");
    t = child->as_table();
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

void collect_leaves(const toml::table& t, const std::string& prefix,
                    std::vector<std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = join(prefix, std::string(k.str()));
    if (v.is_table()) {
      collect_leaves(*v.as_table(), key, out);
    } else if (v.is_array_of_tables()) {
      const auto& arr = *v.as_array();
      for (std::size_t i = 0; i < arr.size(); ++i)
        collect_leaves(*arr[i].as_table(), key + "[" + std::to_string(i) + "]", out);
    } else {
      out.push_back(key);
    }
  }
}

}  // namespace

TomlSection::TomlSection(std::shared_ptr<TomlState> state, std::string prefix, const void* table)
    : state_(std::move(state)), prefix_(std::move(prefix)), table_(table) {}

std::string TomlSection::where(const std::string& key) const {
  return state_->file + ": " + join(prefix_, key);
}
void TomlSection::fail(const std::string& key, const std::string& message) const {
  throw InputError(where(key), message);
}
bool TomlSection::has(const std::string& key) const {
  return as_table(table_)->contains(key);
}
std::vector<std::string> TomlSection::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *as_table(table_)) out.emplace_back(k.str());
  return out;
}
TomlSection TomlSection::overlaid_by(const TomlSection& over) const {
  toml::table& t = state_->overlays.emplace_back(*as_table(table_));
  for (const auto& [k, v] : *as_table(over.table_)) t.insert_or_assign(k, v);
  return TomlSection(state_, over.prefix_, &t);
}
const void* TomlSection::node(const std::string& key) const {
  const toml::node* n = as_table(table_)->get(key);
  if (n != nullptr) state_->read.insert(join(prefix_, key));
  return n;
}

#define ASMC_NODE(key) static_cast<const toml::node*>(node(key))

double TomlSection::number(const std::string& key) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (a number is required)");
  return finite_number(*this, key, *n);
}
double TomlSection::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}
double TomlSection::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0)) fail(key, "must be positive (got " + std::to_string(v) + ")");
  return v;
}
double TomlSection::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}
double TomlSection::nonnegative(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;  // the fallback may be a sentinel such as -1 ("not given")
  const double v = number(key);
  if (!(v >= 0)) fail(key, "must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}
long long TomlSection::integer(const std::string& key, long long fallback) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) return fallback;
  if (!n->is_integer()) fail(key, "expected an integer, got " + type_name(*n));
  return n->value<long long>().value();
}
long long TomlSection::integer_in(const std::string& key, long long fallback, long long lo,
                                  long long hi) const {
  const long long v = integer(key, fallback);
  if (v < lo || v > hi)
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "] (got " + std::to_string(v) + ")");
  return v;
}
long long TomlSection::positive_integer(const std::string& key, long long fallback) const {
  const long long v = integer(key, fallback);
  if (v <= 0) fail(key, "must be a positive integer (got " + std::to_string(v) + ")");
  return v;
}
bool TomlSection::boolean(const std::string& key, bool fallback) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) return fallback;
  if (!n->is_boolean()) fail(key, "expected true or false, got " + type_name(*n));
  return n->value<bool>().value();
}
std::string TomlSection::string(const std::string& key) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (a string is required)");
  if (!n->is_string()) fail(key, "expected a string, got " + type_name(*n));
  return n->value<std::string>().value();
}
std::string TomlSection::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}
std::string TomlSection::choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& fallback) const {
  const std::string v = string(key, fallback);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "'" + v + "' is not one of: " + list);
}
Eigen::VectorXd TomlSection::vector(const std::string& key, int size) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (an array of numbers is required)");
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(key, "expected an array of numbers, got " + type_name(*n));
  if (size >= 0 && static_cast<int>(a->size()) != size)
    fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(a->size()));
  Eigen::VectorXd v(static_cast<Eigen::Index>(a->size()));
  for (std::size_t i = 0; i < a->size(); ++i)
    v(static_cast<Eigen::Index>(i)) =
        finite_number(*this, key + "[" + std::to_string(i) + "]", (*a)[i]);
  return v;
}
Eigen::VectorXd TomlSection::vector(const std::string& key, const Eigen::VectorXd& fallback) const {
  return has(key) ? vector(key, static_cast<int>(fallback.size())) : fallback;
}
Eigen::MatrixXd TomlSection::matrix(const std::string& key, int cols) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (an array of rows is required)");
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty()) fail(key, "expected a non-empty array of rows");
  Eigen::MatrixXd m;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string rk = key + "[" + std::to_string(i) + "]";
    const toml::array* row = (*a)[i].as_array();
    if (row == nullptr) fail(rk, "expected an array of numbers");
    const int c = cols >= 0 ? cols : static_cast<int>(row->size());
    if (static_cast<int>(row->size()) != c)
      fail(rk, "expected " + std::to_string(c) + " numbers, got " + std::to_string(row->size()));
    if (i == 0) m.resize(static_cast<Eigen::Index>(a->size()), c);
    for (int j = 0; j < c; ++j)
      m(static_cast<Eigen::Index>(i), j) =
          finite_number(*this, rk, (*row)[static_cast<std::size_t>(j)]);
  }
  return m;
}
std::vector<std::string> TomlSection::strings(const std::string& key) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (an array of strings is required)");
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(key, "expected an array of strings, got " + type_name(*n));
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "expected strings only");
    out.push_back(e.value<std::string>().value());
  }
  return out;
}
std::vector<std::vector<std::string>> TomlSection::string_rows(const std::string& key) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) fail(key, "missing (an array of rows of strings is required)");
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(key, "expected an array of rows of strings, got " + type_name(*n));
  std::vector<std::vector<std::string>> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string rk = key + "[" + std::to_string(i) + "]";
    const toml::array* row = (*a)[i].as_array();
    if (row == nullptr) fail(rk, "expected an array of strings");
    out.emplace_back();
    for (const auto& e : *row) {
      if (!e.is_string()) fail(rk, "expected strings only");
      out.back().push_back(e.value<std::string>().value());
    }
  }
  return out;
}
std::vector<std::string> TomlSection::distinct_strings(const std::string& key) const {
  const auto v = strings(key);
  if (v.empty()) fail(key, "empty (at least one name is needed)");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].empty()) fail(key, "name " + std::to_string(i + 1) + " is empty");
    for (std::size_t k = 0; k < i; ++k)
      if (v[k] == v[i]) fail(key, "'" + v[i] + "' is listed twice");
  }
  return v;
}
TomlSection TomlSection::section(const std::string& key) const {
  auto s = optional_section(key);
  if (!s) fail(key, "missing (a table [" + join(prefix_, key) + "] is required)");
  return *s;
}
std::optional<TomlSection> TomlSection::optional_section(const std::string& key) const {
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_table()) fail(key, "expected a table, got " + type_name(*n));
  return TomlSection(state_, join(prefix_, key), n->as_table());
}
std::vector<TomlSection> TomlSection::sections(const std::string& key) const {
  std::vector<TomlSection> out;
  const auto* n = ASMC_NODE(key);
  if (n == nullptr) return out;
  if (!n->is_array_of_tables()) fail(key, "expected an array of tables [[" + key + "]]");
  const auto& a = *n->as_array();
  for (std::size_t i = 0; i < a.size(); ++i)
    out.push_back(
        TomlSection(state_, join(prefix_, key) + "[" + std::to_string(i) + "]", a[i].as_table()));
  return out;
}
#undef ASMC_NODE

TomlDocument TomlDocument::load(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides) {
  auto st = std::make_shared<TomlState>();
  st->file = path.string();
  st->path = path;
  if (!std::filesystem::is_regular_file(path)) throw InputError(st->file, "no such file");
  try {
    st->root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(st->file + ":" + std::to_string(e.source().begin.line) + ":" +
                         std::to_string(e.source().begin.column),
                     std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(st->root, st->file, o);
  TomlDocument doc;
  doc.state_ = st;
  return doc;
}

TomlDocument TomlDocument::parse(const std::string& text, const std::string& name,
                                 const std::vector<std::string>& overrides) {
  auto st = std::make_shared<TomlState>();
  st->file = name;
  st->path = name;
  try {
    st->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line) + ":" +
                         std::to_string(e.source().begin.column),
                     std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(st->root, st->file, o);
  TomlDocument doc;
  doc.state_ = st;
  return doc;
}

TomlSection TomlDocument::root() const {
  return TomlSection(state_, "", &state_->root);
}
const std::filesystem::path& TomlDocument::path() const {
  return state_->path;
}

std::string TomlDocument::text() const {
  std::ostringstream os;
  os << toml::toml_formatter(state_->root);
  return os.str() + "\n";
}

namespace {
/// Whether `key` is the table `prefix` or lies inside it.
bool under(const std::string& key, const std::string& prefix) {
  return key.rfind(prefix, 0) == 0 &&
         (key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[');
}
}  // namespace

void TomlDocument::finish() const {
  finish_except({});
}

void TomlDocument::finish_except(const std::vector<std::string>& tables) const {
  std::vector<std::string> leaves;
  collect_leaves(state_->root, "", leaves);
  for (const auto& key : leaves) {
    const bool skipped = std::any_of(tables.begin(), tables.end(),
                                     [&](const std::string& t) { return under(key, t); });
    if (!skipped && state_->read.count(key) == 0)
      throw InputError(state_->file + ": " + key, "unknown key (see docs/scenarios.md)");
  }
}

void TomlDocument::finish_only(const std::string& table) const {
  std::vector<std::string> leaves;
  collect_leaves(state_->root, "", leaves);
  for (const auto& key : leaves)
    if (under(key, table) && state_->read.count(key) == 0)
      throw InputError(state_->file + ": " + key, "unknown key (see docs/scenarios.md)");
}

}  // namespace asmc::app
