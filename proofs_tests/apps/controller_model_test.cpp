// SPDX-License-Identifier: GPL-3.0-or-later
// [controller.model]: the controller designs against [plant] with some keys replaced (a
// parameter mismatch), while the simulated plant keeps [plant]'s values (docs/scenarios.md).
#include <catch2/catch.hpp>
#include <fstream>

#include "asmc/app/scenario.hpp"
#include "asmc/common/errors.hpp"
#include "asmc_test/cli.hpp"

namespace {

namespace fs = std::filesystem;

/// A scalar linear plant x2' = g u under the fixed-gain SMC (2.4); `model` is appended.
fs::path linear_scenario(const std::string& name, const std::string& model) {
  const auto file = asmc_test::scratch_dir("controller-model-" + name) / "scenario.toml";
  std::ofstream(file) << "[plant]\ntype = \"linear\"\ndof = 1\ng = [[1.0]]\n"
                      << "[initial]\nx1 = [1.0]\n"
                      << "[controller]\ntype = \"smc\"\nc = 1.0\ngain = \"fixed\"\nk = 0.5\n"
                      << model << "[sim]\nt_end = 0.01\nh = 0.001\n";
  return file;
}

double first_u(const fs::path& file) {
  const auto r = asmc::app::simulate_scenario(asmc::app::load_scenario(file));
  return r.recording.at(0, r.recording.index("u1"));
}

}  // namespace

TEST_CASE("scenario [controller.model]: the law inverts the model's g, the plant keeps its own",
          "[eq2.4][apps][scenario]") {
  // (2.4): u = g_model^-1 (-c x2 - k Sign(sigma)) with nothing else known, so doubling the
  // model's g halves u; the plant's own g = 1 still moves x
  const double u_known = first_u(linear_scenario("known", ""));
  const double u_model = first_u(linear_scenario("double", "[controller.model]\ng = [[2.0]]\n"));
  CHECK(u_known == Approx(-0.5).epsilon(1e-12));
  CHECK(u_model == Approx(u_known / 2).epsilon(1e-12));
  // a model equal to the plant changes nothing, bit for bit
  const auto same = asmc::app::simulate_scenario(
      asmc::app::load_scenario(linear_scenario("same", "[controller.model]\ng = [[1.0]]\n")));
  const auto none =
      asmc::app::simulate_scenario(asmc::app::load_scenario(linear_scenario("none", "")));
  CHECK(same.x_final == none.x_final);
}

TEST_CASE("scenario [controller.model]: a key no plant reads, or a type, is refused by name",
          "[apps][scenario]") {
  const auto typo = linear_scenario("typo", "[controller.model]\ngg = [[2.0]]\n");
  CHECK_THROWS_WITH(asmc::app::load_scenario(typo),
                    Catch::Contains("controller.model.gg") && Catch::Contains("unknown key"));
  const auto type = linear_scenario("type", "[controller.model]\ntype = \"tss\"\n");
  CHECK_THROWS_WITH(asmc::app::load_scenario(type), Catch::Contains("controller.model.type"));
}

TEST_CASE(
    "scenario [controller.model]: a hexapod controller that believes the platform 5 % "
    "lighter loses the target height",
    "[eq2.4][apps][scenario][hexapod]") {
  // docs/scenarios.md's example: the gravity feed-forward is 5 % short, more than the
  // margin k = 0.3 can hold (docs/verification.md: sliding needs a mass error below 1.96 %)
  const auto run = [](const std::string& model) {
    const auto file = asmc_test::scratch_dir("controller-model-hexapod") / "hexapod.toml";
    std::ofstream(file) << "[plant]\ntype = \"hexapod\"\n[initial]\nx1 = [0.0, 0.0, 0.4036, "
                        << "0.0, 0.0, 0.0]\n[controller]\ntype = \"smc\"\nx1_target = [0.0, "
                        << "0.0, 0.4036, 0.0, 0.0, 0.0]\nc = 2.0\ngain = \"bound\"\nrho = 0.2\n"
                        << model << "[sim]\nt_end = 0.5\nh = 1e-3\n";
    const auto r = asmc::app::simulate_scenario(asmc::app::load_scenario(file));
    return r.x_final(2) - 0.4036;  // height error [m]
  };
  const double known = run(""), lighter = run("[controller.model]\nmass = 237.5\n");
  CHECK(std::abs(known) < 1e-4);
  CHECK(lighter < -0.01);  // it sags: less than the platform's weight is fed forward
}
