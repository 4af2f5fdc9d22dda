// SPDX-License-Identifier: GPL-3.0-or-later
// The executor with typed results (exec/include/asmc/exec/typed_map.hpp): map_parallel and
// map_distributed put every result at its index whatever the thread count, doubles bit for
// bit through the codec, compute only the empty entries (resume), rethrow a worker's error,
// and refuse a codec that encodes a result as null (null marks "not done").
#include <atomic>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "asmc/exec/typed_map.hpp"

namespace exec = asmc::exec;

namespace {

struct Sample {
  std::size_t index = 0;
  double value = 0;  // awkward doubles: a subnormal, -0, infinities, NaN, 0.1 multiples
  std::vector<double> path;
  std::string label;
};

double awkward(std::size_t i) {
  switch (i % 6) {
    case 0:
      return std::numeric_limits<double>::denorm_min() * static_cast<double>(i + 1);
    case 1:
      return -0.0;
    case 2:
      return std::numeric_limits<double>::infinity();
    case 3:
      return std::numeric_limits<double>::quiet_NaN();
    default:
      return 0.1 * static_cast<double>(i);
  }
}

Sample sample(std::size_t i) {
  return {i,
          awkward(i),
          {1.0 / 3.0 * static_cast<double>(i), std::nextafter(1.0, 2.0)},
          "case \"" + std::to_string(i) + "\"\n"};
}

bool same(const Sample& a, const Sample& b) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  if (a.index != b.index || bits(a.value) != bits(b.value) || a.label != b.label ||
      a.path.size() != b.path.size())
    return false;
  for (std::size_t k = 0; k < a.path.size(); ++k)
    if (bits(a.path[k]) != bits(b.path[k])) return false;
  return true;
}

/// Not a codec a run would use: it marks one index's result as null.
struct Poisoned {
  int value = 0;
};

}  // namespace

template <>
struct asmc::exec::CheckpointCodec<Sample> {
  static nlohmann::json encode(const Sample& s) {
    nlohmann::json path = nlohmann::json::array();
    for (double x : s.path) path.push_back(exec::exact_number(x));
    return {{"index", s.index},
            {"value", exec::exact_number(s.value)},
            {"path", path},
            {"label", s.label}};
  }
  static Sample decode(const nlohmann::json& j) {
    Sample s{j.at("index").get<std::size_t>(),
             exec::exact_number(j.at("value")),
             {},
             j.at("label").get<std::string>()};
    for (const auto& x : j.at("path")) s.path.push_back(exec::exact_number(x));
    return s;
  }
};
template <>
struct asmc::exec::CheckpointCodec<Poisoned> {
  static nlohmann::json encode(const Poisoned& p) {
    return p.value == 3 ? nlohmann::json() : nlohmann::json(p.value);
  }
  static Poisoned decode(const nlohmann::json& j) { return {j.get<int>()}; }
};

TEST_CASE("executor: map_parallel puts every typed result at its index, bit for bit", "[exec]") {
  const std::size_t n = 40;
  for (const int threads : {1, 2, 5}) {
    std::vector<std::optional<Sample>> results;
    std::atomic<std::size_t> calls{0};
    std::size_t last = 0;
    REQUIRE(exec::map_parallel<Sample>(
        n,
        [&](std::size_t i) {
          ++calls;
          return sample(i);
        },
        threads, results, [&](std::size_t k) { last = k; }));
    REQUIRE(results.size() == n);
    CHECK(calls == n);
    CHECK(last == n);
    for (std::size_t i = 0; i < n; ++i) {
      REQUIRE(results[i].has_value());
      CHECK(same(*results[i], sample(i)));
    }
  }
}

TEST_CASE("executor: map_parallel resumes, computing only the empty entries", "[exec]") {
  const std::size_t n = 12;
  std::vector<std::optional<Sample>> results(n);
  Sample kept = sample(100);  // what a checkpoint held for index 4: kept, not recomputed
  results[4] = kept;
  results[9] = sample(9);
  std::atomic<std::size_t> calls{0};
  REQUIRE(exec::map_parallel<Sample>(
      n,
      [&](std::size_t i) {
        ++calls;
        return sample(i);
      },
      2, results));
  CHECK(calls == n - 2);
  CHECK(same(*results[4], kept));
  for (std::size_t i = 0; i < n; ++i)
    if (i != 4) CHECK(same(*results[i], sample(i)));
}

TEST_CASE("executor: map_distributed on one rank is map_parallel", "[exec]") {
  std::vector<std::optional<Sample>> a, b;
  REQUIRE(exec::map_distributed<Sample>(17, sample, 2, a));
  REQUIRE(exec::map_parallel<Sample>(17, sample, 1, b));
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(same(*a[i], *b[i]));
}

TEST_CASE("executor: map_parallel rethrows a worker's error and refuses a null encoding",
          "[exec]") {
  std::vector<std::optional<Sample>> results;
  const auto failing = [](std::size_t i) -> Sample {
    if (i == 7) throw std::runtime_error("unit 7 failed");
    return sample(i);
  };
  CHECK_THROWS_WITH(exec::map_parallel<Sample>(20, failing, 2, results), "unit 7 failed");
  std::vector<std::optional<Poisoned>> poisoned;
  CHECK_THROWS_AS(exec::map_parallel<Poisoned>(
                      6, [](std::size_t i) { return Poisoned{static_cast<int>(i)}; }, 1, poisoned),
                  std::logic_error);
}
