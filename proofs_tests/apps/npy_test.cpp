// SPDX-License-Identifier: GPL-3.0-or-later
// The .npy writer (model/include/asmc/common/npy.hpp) and the map.npy of `asmc singularity
// map` (docs/singularity.md), read back by NumPy itself (python3 with numpy, as a user does).
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "asmc/common/npy.hpp"
#include "asmc_test/cli.hpp"

namespace fs = std::filesystem;

namespace {

/// A python3 that imports numpy: $ASMC_PYTHON, else python3 on PATH, else the system's (a
/// pyenv python3 first on PATH may lack numpy).
std::string numpy_python() {
  std::vector<std::string> candidates{"python3", "/usr/bin/python3"};
  if (const char* env = std::getenv("ASMC_PYTHON")) candidates.insert(candidates.begin(), env);
  for (const auto& py : candidates)
    if (asmc_test::run_program({py, "-c", "import numpy"}).exit_code == 0) return py;
  FAIL("no python3 with numpy (set ASMC_PYTHON)");
  return "";
}

/// `python3 script arg` (an argument vector, no shell) with the script's text in a file of `dir`;
/// stdout and stderr.
asmc_test::CliResult run_python(const fs::path& dir, const std::string& script,
                                const std::string& arg) {
  const fs::path file = dir / "check.py";
  std::ofstream(file) << script;
  return asmc_test::run_program({numpy_python(), file.string(), arg});
}

void write_array(const fs::path& file, const std::vector<double>& values, std::size_t cols) {
  std::ofstream f(file, std::ios::binary);
  f << asmc::npy_header(values.size() / cols, cols);
  asmc::write_npy_values(f, values);
}

}  // namespace

TEST_CASE("npy writer: the version 1.0 header of a (rows, 7) float64 array, byte for byte",
          "[apps][npy]") {
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 7)}";
  const std::string h = asmc::npy_header(3, 7);
  REQUIRE(h.size() == 128);  // 10 + 58 + 1 rounded up to a multiple of 64
  CHECK(h.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
  CHECK(static_cast<unsigned char>(h[8]) == 118);  // header length 128 - 10, little-endian
  CHECK(h[9] == 0);
  CHECK(h.substr(10, dict.size()) == dict);
  CHECK(h.substr(10 + dict.size(), 128 - 11 - dict.size()) ==
        std::string(128 - 11 - dict.size(), ' '));
  CHECK(h.back() == '\n');
  // every header is padded to a multiple of 64 bytes and ends in '\n'
  for (std::size_t rows : {0UL, 1UL, 3243601UL, 123456789012345UL}) {
    const std::string g = asmc::npy_header(rows, 7);
    INFO(rows);
    CHECK(g.size() % 64 == 0);
    CHECK(static_cast<std::size_t>(static_cast<unsigned char>(g[8]) +
                                   256 * static_cast<unsigned char>(g[9])) == g.size() - 10);
    CHECK(g.find("'shape': (" + std::to_string(rows) + ", 7)}") != std::string::npos);
    CHECK(g.back() == '\n');
  }
}

TEST_CASE("npy writer: numpy.load reads back the shape and every double bit for bit",
          "[apps][npy]") {
  const auto dir = asmc_test::scratch_dir("npy-writer");
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values{
      0.1, -0.0,  1e-300, 5e-324, inf, -inf, std::numbers::pi, 6, 5, -2.5, 1e300, 0.30000004,
      42,  -1e-7, 2.0e-8, 1.0e16, 3,   -1,   0.999999999,      7, 0};
  write_array(dir / "a.npy", values, 7);
  const auto r = run_python(dir,
                            "import sys, numpy\n"
                            "a = numpy.load(sys.argv[1])\n"
                            "print(a.dtype, a.shape, a.flags['C_CONTIGUOUS'])\n"
                            "print(' '.join(str(int(x)) for x in a.view(numpy.uint64).ravel()))\n",
                            (dir / "a.npy").string());
  REQUIRE(r.exit_code == 0);
  std::ostringstream expected;
  expected << "float64 (3, 7) True\n";
  for (std::size_t k = 0; k < values.size(); ++k)
    expected << (k ? " " : "") << std::bit_cast<std::uint64_t>(values[k]);
  expected << "\n";
  CHECK(r.output == expected.str());
}

TEST_CASE("asmc singularity map: map.npy holds map.csv's rows, as numpy reads both",
          "[apps][singularity][npy]") {
  const auto dir = asmc_test::scratch_dir("map-npy");
  const auto out = dir / "map";
  const auto m = asmc_test::run_asmc(
      "singularity map " +
      asmc_test::source("scenarios/singularity/semi_regular_yaw.toml").string() +
      " --threads 2 --set 'singularity.map.points=[31,61]' --out " + out.string());
  REQUIRE(m.exit_code == 0);
  // bit patterns compared (-0.0 and 0.0 differ): numpy's text parser against the .npy
  const auto r = run_python(dir,
                            "import sys, numpy\n"
                            "a = numpy.load(sys.argv[1] + '/map.npy')\n"
                            "b = numpy.loadtxt(sys.argv[1] + '/map.csv', delimiter=',', "
                            "skiprows=1, ndmin=2)\n"
                            "print(a.shape, b.shape, "
                            "numpy.array_equal(a.view(numpy.uint64), b.view(numpy.uint64)))\n",
                            out.string());
  REQUIRE(r.exit_code == 0);
  CHECK(r.output == "(1891, 7) (1891, 7) True\n");
}
