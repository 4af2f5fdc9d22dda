// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/claims.hpp"

namespace asmc::app {
namespace {

/// A claim's TOML table as analysis::Parameters: the table's getters, so messages name the
/// file and the key, and finish() knows which keys were read.
class TomlParameters : public analysis::Parameters {
 public:
  explicit TomlParameters(const TomlSection& t) : t_(t) {}
  bool has(const std::string& key) const override { return t_.has(key); }
  std::string string(const std::string& key) const override { return t_.string(key); }
  double number(const std::string& key) const override { return t_.number(key); }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const override {
    t_.fail(key, message);
  }

 private:
  const TomlSection& t_;
};

analysis::NamedRuns named(const std::map<std::string, RunData>& runs) {
  analysis::NamedRuns out;
  for (const auto& [name, run] : runs) out.emplace(name, &run);
  return out;
}

}  // namespace

MeasureValue evaluate_measure(const std::string& name, const TomlSection& claim,
                              const std::map<std::string, RunData>& runs) {
  return analysis::evaluate_measure(name, TomlParameters(claim), named(runs));
}

RunCheck check_claim_precondition(const TomlSection& claim,
                                  const std::map<std::string, RunData>& runs) {
  return analysis::check_claim_precondition(TomlParameters(claim), named(runs));
}

}  // namespace asmc::app
