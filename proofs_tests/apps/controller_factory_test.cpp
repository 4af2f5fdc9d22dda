// SPDX-License-Identifier: GPL-3.0-or-later
// make_controller: every example table of scenarios/controllers/ loads and runs; bad keys are
// refused with the file and the key in the message.
#include <catch2/catch.hpp>
#include <filesystem>
#include <set>

#include "asmc/app/controller_factory.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/model/plant.hpp"

namespace {

asmc::PlantAdapter<asmc::LinearAffinePlant> plant2() {
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2),
                        B = 0.1 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd g(2, 2);
  g << 1.0, 0.2, 0.0, 2.0;
  return {asmc::LinearAffinePlant(K, B, g), {"a", "b"}};
}

std::string refusal(const std::string& text, const std::string& name) {
  const auto plant = plant2();
  try {
    auto doc = asmc::app::TomlDocument::parse(text, name);
    auto c = asmc::app::make_controller(doc.root().section("controller"), plant, 1.0);
    doc.finish();
  } catch (const asmc::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("controller factory: every example in scenarios/controllers builds and evaluates",
          "[apps][controller_factory]") {
  const auto plant = plant2();
  int files = 0;
  std::set<std::string> types;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(ASMC_SOURCE_DIR) / "scenarios/controllers")) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    INFO(entry.path().string());
    auto doc = asmc::app::TomlDocument::load(entry.path());
    const auto table = doc.root().section("controller");
    const std::string type = table.string("type");
    types.insert(type);
    auto ctrl = asmc::app::make_controller(table, plant, 1.0);
    REQUIRE_NOTHROW(doc.finish());
    CHECK(ctrl->name() == (type == "none" ? std::string("open_loop") : type));
    CHECK(ctrl->dof() == 2);
    asmc::Measurement m{0.0, Eigen::Vector4d(0.3, -0.2, 0.1, 0.05)};
    Eigen::VectorXd z = ctrl->initial_state(), u, dz;
    CHECK(static_cast<std::size_t>(z.size()) == ctrl->state_names().size());
    ctrl->evaluate(m, z, u, dz);
    CHECK(u.size() == 2);
    CHECK(u.allFinite());
    CHECK(dz.size() == z.size());
    CHECK(static_cast<std::size_t>(ctrl->signals(m, z).size()) == ctrl->signal_names().size());
    ctrl->sample(m, 1e-3, z, u);
    CHECK(u.allFinite());
  }
  CHECK(types.size() == asmc::app::controller_types().size());  // one example per type at least
  CHECK(files >= 9);
}

TEST_CASE("controller factory: bad input names the file and the key",
          "[apps][controller_factory]") {
  const std::string bad_value =
      refusal("[controller]\ntype = \"smc\"\nrho = -1.0\n", "bad_rho.toml");
  CHECK_THAT(bad_value, Catch::Contains("bad_rho.toml") && Catch::Contains("controller.rho"));
  const std::string unknown = refusal("[controller]\ntype = \"smc\"\nrhoo = 1.0\n", "typo.toml");
  CHECK_THAT(unknown, Catch::Contains("typo.toml") && Catch::Contains("controller.rhoo"));
  const std::string size =
      refusal("[controller]\ntype = \"pid\"\nkp = [1.0, 2.0, 3.0]\n", "size.toml");
  CHECK_THAT(size, Catch::Contains("size.toml") && Catch::Contains("controller.kp"));
  const std::string type = refusal("[controller]\ntype = \"smcc\"\n", "type.toml");
  CHECK_THAT(type, Catch::Contains("type.toml") && Catch::Contains("controller.type"));
  const std::string range = refusal(
      "[controller]\ntype = \"smc_equivalent_adaptive\"\nk0 = 20.0\nk_max = 10.0\n", "k0.toml");
  CHECK_THAT(range, Catch::Contains("k0.toml") && Catch::Contains("controller.k0"));
  const std::string varrho =
      refusal("[controller]\ntype = \"smc_equivalent_adaptive\"\nvarrho = 1.5\n", "v.toml");
  CHECK_THAT(varrho, Catch::Contains("v.toml") && Catch::Contains("controller.varrho"));
  const std::string gamma =
      refusal("[controller]\ntype = \"adaptive_smc_observer\"\ngamma = 0.5\n", "g.toml");
  CHECK_THAT(gamma, Catch::Contains("g.toml") && Catch::Contains("controller.gamma"));
}
