// SPDX-License-Identifier: GPL-3.0-or-later
// asmc: one binary, subcommands registered by apps/cmd_*.cpp (SPEC 7).
#include <iostream>
#include <map>

#include "asmc/app/command.hpp"
#include "asmc/common/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"asmc: adaptive sliding-mode control, simulated and verified"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "asmc 0.1.0");
  std::map<std::string, asmc::app::Action> actions;
  for (const auto& spec : asmc::app::registered_commands()) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    actions[spec.name] = spec.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto* sub : app.get_subcommands()) return actions.at(sub->get_name())();
  } catch (const asmc::InputError& e) {
    std::cerr << "asmc: error: " << e.what() << "\n";
    return 2;
  } catch (const asmc::NumericalFailure& e) {
    std::cerr << "asmc: numerical failure: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "asmc: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
