// SPDX-License-Identifier: GPL-3.0-or-later
// exec/checkpoint.hpp: a typed state goes to the checkpoint file and back through its codec,
// doubles bit for bit; a missing file, other inputs and a wrong unit count are refused,
// naming the file and the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "asmc/exec/checkpoint.hpp"
#include "asmc/exec/executor.hpp"

namespace {

/// A state a library user might keep: a counter and the doubles found so far.
struct SearchState {
  long done = 0;
  std::vector<double> best;
};

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "asmc-checkpoint-test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace

template <>
struct asmc::exec::CheckpointCodec<SearchState> {
  static nlohmann::json encode(const SearchState& s) {
    nlohmann::json best = nlohmann::json::array();
    for (const double v : s.best) best.push_back(exact_number(v));
    return {{"done", s.done}, {"best", best}};
  }
  static SearchState decode(const nlohmann::json& j) {
    SearchState s;
    s.done = j.at("done").get<long>();
    for (const auto& v : j.at("best")) s.best.push_back(exact_number(v));
    return s;
  }
};

TEST_CASE("checkpoint: a typed state reads back bit for bit under its fingerprint", "[exec]") {
  const auto file = scratch("typed.json");
  const SearchState state{
      7, {0.1, -0.0, 1e-310, std::numeric_limits<double>::infinity(), std::nextafter(1.0, 2.0)}};
  const std::string fp = asmc::exec::fingerprint({"inputs"});
  asmc::exec::write_checkpoint(file, fp, state);
  const SearchState back = asmc::exec::read_checkpoint<SearchState>(file, fp);
  CHECK(back.done == 7);
  REQUIRE(back.best.size() == state.best.size());
  for (std::size_t i = 0; i < state.best.size(); ++i) {
    CHECK(std::signbit(back.best[i]) == std::signbit(state.best[i]));
    CHECK(back.best[i] == state.best[i]);
  }
}

TEST_CASE("checkpoint: missing, of other inputs or of the wrong size is refused naming the key",
          "[exec]") {
  const auto file = scratch("units.json");
  const asmc::exec::Units units{nlohmann::json(1.5), nullptr, nlohmann::json("x")};
  asmc::exec::write_checkpoint(file, "fp-a", units);
  CHECK(asmc::exec::read_checkpoint_units(file, "fp-a", 3) == units);
  auto where = [&](auto&& read) {
    try {
      read();
    } catch (const asmc::exec::CheckpointError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  CHECK(where([&] { asmc::exec::read_checkpoint_units(file, "fp-b", 3); }) ==
        file.string() + ": fingerprint");
  CHECK(where([&] { asmc::exec::read_checkpoint_units(file, "fp-a", 4); }) ==
        file.string() + ": state");
  CHECK(where([&] { asmc::exec::read_checkpoint<SearchState>(scratch("absent.json"), "fp-a"); }) ==
        scratch("absent.json").string());
  std::ofstream(scratch("broken.json")) << "{\"fingerprint\": ";
  CHECK(where([&] { asmc::exec::read_checkpoint<nlohmann::json>(scratch("broken.json"), "x"); }) ==
        scratch("broken.json").string());
}
