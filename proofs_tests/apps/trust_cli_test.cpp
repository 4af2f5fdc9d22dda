// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 18 (docs/trust.md): nothing runs from input strings, bad numbers are refused rather
// than cut, reruns give the same bytes, and no result is lost or left stale. The binary is
// started with an argument vector (asmc_test::run_argv), so the hostile strings below reach
// asmc exactly as written.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc_test/spawn.hpp"

using asmc_test::run_argv;
using asmc_test::scratch_dir;
namespace fs = std::filesystem;

namespace {

std::string src(const std::string& rel) {
  return asmc_test::source(rel).string();
}

/// A name that would run `touch MARKER` through a shell, gnuplot's system(), a backquote or
/// a TOML injection, with a newline and non-ASCII text.
std::string hostile(const fs::path& marker) {
  const std::string m = marker.string();
  return "it's \"q\" $(touch " + m + ") `touch " + m + "` ; x' system \"touch " + m +
         "\" '\n[plant]\nmass = 1 # ünï 中文";
}

nlohmann::json json_of(const fs::path& p) {
  return nlohmann::json::parse(asmc_test::read_file(p));
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("trust: a hostile scenario name and --out path run nothing (simulate)",
          "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-sim");
  const auto marker = base / "MARKER";
  const auto out = base / "o'ut $(touch MARKER) `x`; \"q\" ünï";
  const std::string name = hostile(marker);
  const auto r = run_argv({"simulate", src("scenarios/tss/open_loop.toml"), "--out", out.string(),
                           "--set", "sim.t_end=0.05", "--set", "name=" + name},
                          {}, base);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(marker));
  CHECK(fs::exists(out / "trajectory.png"));
  const auto j = json_of(out / "summary.json");
  CHECK(j["scenario"] == name);
  CHECK_FALSE(j.contains("figure_warnings"));
}

TEST_CASE("trust: a hostile name survives verify's replay.toml and runs nothing",
          "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-verify");
  const auto marker = base / "MARKER";
  const std::string name = hostile(marker);
  const auto out = base / "v";
  const auto r = run_argv({"verify", src("scenarios/verify/tss_pure_law_refuted.toml"), "--out",
                           out.string(), "--set", "name=" + name},
                          {}, base);
  INFO(r.output);
  REQUIRE(r.exit_code == 1);  // refuted
  REQUIRE(fs::exists(out / "replay.toml"));
  // the replay is one scenario (no injected [plant] table) named after the problem
  const auto replay = base / "replay";
  const auto s =
      run_argv({"simulate", (out / "replay.toml").string(), "--out", replay.string()}, {}, base);
  INFO(s.output);
  REQUIRE(s.exit_code == 0);
  CHECK(json_of(replay / "summary.json")["scenario"] == name + "-replay");
  CHECK_FALSE(fs::exists(marker));
}

TEST_CASE("trust: hostile sweep names, labels and keys reach the figure and CSV quoted",
          "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-sweep");
  const auto marker = base / "MARKER";
  const auto suite = base / "sweep.toml";
  std::ofstream(suite) << "name = \"n' system \\\"touch " << marker.string()
                       << "\\\" '\"\nscenario = \"" << src("scenarios/chapter5/tss_5_1_1_smc.toml")
                       << "\"\nset = [\"sim.t_end=0.2\"]\nmetrics = [\"peak_u\"]\n"
                       << "[[parameter]]\nkey = \"sim.h\"\nlow = 1e-3\nhigh = 2e-3\nsteps = 2\n"
                       << "[[series]]\nlabel = \"a,b \\\"c\\\" ' `touch " << marker.string()
                       << "`\"\n";
  const auto out = base / "o";
  const auto r = run_argv({"sweep", suite.string(), "--out", out.string()}, {}, base);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(marker));
  CHECK(fs::exists(out / "sweep.png"));
  const std::string csv = asmc_test::read_file(out / "metrics.csv");
  CHECK(csv.find("\n\"a,b \"\"c\"\" ' `touch ") != std::string::npos);  // RFC 4180 quoting
  CHECK_FALSE(json_of(out / "report.json").contains("figure_warnings"));
}

TEST_CASE("trust: integers out of range are refused, never cut to int", "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-int");
  struct Bad {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::string tss = src("scenarios/chapter5/tss_5_1_1_smc.toml");
  const auto linear = base / "linear.toml";  // dof 2^32 + 1 ran as dof 1, exit 0
  std::ofstream(linear) << "[plant]\ntype = \"linear\"\ndof = 4294967297\n[initial]\nx1 = [1.0]\n"
                        << "[controller]\ntype = \"none\"\n[sim]\nt_end = 0.1\nh = 1e-3\n";
  const auto twisting = base / "twisting.toml";  // surface 2^32 ran as surface 0
  {
    std::string t = asmc_test::read_file(asmc_test::source("scenarios/compare/twisting.toml"));
    t.replace(t.find("surface = 1"), 11, "surface = 4294967297");
    std::ofstream(twisting) << t;
  }
  const std::vector<Bad> cases{
      {{"simulate", linear.string()}, "plant.dof: must be an integer in [1, 6] (got 4294967297)"},
      {{"compare", twisting.string()}, "inputs[1].surface: must be an integer in [0, 1]"},
      {{"simulate", tss, "--set", "sim.record_every=4294967297"},
       "sim.record_every: must be an integer in [1, 1000000000]"},
      {{"simulate", tss, "--set", "sim.substeps=4294967297"},
       "sim.substeps: must be an integer in [1, 1000000]"},
      {{"simulate", tss, "--set", "sim..h=0.05"}, "empty segment in the key 'sim..h'"},
      {{"simulate", tss, "--set", "sim.h.=0.05"}, "empty segment in the key 'sim.h.'"},
      {{"simulate", tss, "--set", ".sim.h=0.05"}, "empty segment"},
      {{"simulate", tss, "--set", "sim.h=1e-9", "--set", "sim.t_end=1"}, "more than 5e8 steps"},
      {{"simulate", tss, "--set", "sim.h=1e-7", "--set", "sim.t_end=10"},
       "sim.record_every: more than 1e7 recorded rows"},
      {{"verify", src("scenarios/verify/tss_sliding_existence.toml"), "--set",
        "search.batch=4294967297"},
       "search.batch: must be an integer in [1, 1000000]"},
      {{"verify", src("scenarios/verify/tss_sliding_existence.toml"), "--set",
        "search.threads=4294967297"},
       "search.threads: threads must be -1 (all cores) or 1 to 256"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const auto out = base / ("o" + std::to_string(n++));
    std::vector<std::string> args = c.args;
    args.insert(args.begin() + 2, {"--out", out.string()});
    const auto r = run_argv(args, {}, base);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out));  // a refusal leaves nothing, not even an empty --out
  }
}

TEST_CASE("trust: one thread-count rule for every command", "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-threads");
  const std::string problem = src("scenarios/verify/tss_sliding_existence.toml");
  const std::string map = src("scenarios/singularity/semi_regular_yaw.toml");
  const std::string suite = src("scenarios/suites/tss_smc_reaching.toml");
  for (const std::string bad : {"0", "257", "2000", "-2", "x", "1.5"}) {
    for (const auto& args : std::vector<std::vector<std::string>>{{"verify", problem},
                                                                  {"singularity", "map", map},
                                                                  {"check", suite},
                                                                  {"sweep", suite}}) {
      std::vector<std::string> a = args;
      const auto out = base / "o";
      a.insert(a.end(), {"--out", out.string(), "--threads", bad});
      const auto r = run_argv(a, {}, base);
      INFO(args[0] << " --threads " << bad << ": " << r.output);
      CHECK(r.exit_code == 2);
      CHECK(r.output.find("--threads") != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
  // -1 (all cores) is accepted; verify reports the count it ran with
  const auto out = base / "all";
  const auto r = run_argv({"verify", src("scenarios/verify/double_integrator_gain.toml"), "--out",
                           out.string(), "--threads", "-1"},
                          {}, base);
  INFO(r.output);
  CHECK((r.exit_code == 0 || r.exit_code == 1));
  const int threads = json_of(out / "report.json")["settings"]["threads"].get<int>();
  CHECK(threads >= 1);
  CHECK(threads <= 256);
}

TEST_CASE("trust: crashes and unbounded work are clean refusals", "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-bounds");
  const std::string deep = std::string(100000, '(') + "x1" + std::string(100000, ')');
  const std::string sweep_base = "scenario = \"" + src("scenarios/chapter5/tss_5_1_1_smc.toml") +
                                 "\"\n[[parameter]]\nkey = \"sim.h\"\nlow = 1e-3\nhigh = 2e-3\n";
  auto file = [&](const std::string& name, const std::string& text) {
    const auto p = base / name;
    std::ofstream(p) << text;
    return p.string();
  };
  std::string deep_file;  // a surface nested 100000 deep (stack overflow, SIGSEGV, before)
  {
    std::string t = asmc_test::read_file(asmc_test::source("scenarios/compare/quadratic.toml"));
    const auto at = t.find("surfaces = [\"x1\"]");
    REQUIRE(at != std::string::npos);
    t.replace(at, 17, "surfaces = [\"" + deep + "\"]");
    deep_file = file("deep.toml", t);
  }
  std::string wide;  // 7 parameters of 10000 steps: 1e28 points, wraps 64 bits
  for (const char* k : {"sim.h", "sim.t_end", "plant.M", "plant.m", "plant.L", "plant.I_s", "c"})
    wide += std::string("[[parameter]]\nkey = \"") + k + "\"\nlow = 1\nhigh = 2\nsteps = 10000\n";
  struct Bad {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Bad> cases{
      {{"compare", deep_file}, "system.surfaces[0]: column 201: nested deeper than 200 levels"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "run.sample_dt=1e-12"},
       "run.sample_dt: (t_end - t0) / sample_dt = 2.1e+12 samples (about "},
      // a huge span at the file's sample_dt = 0.01: 1e14 samples, refused with the estimate
      // (2 runs x (t, x1, x2, flag) >= 2 x 32 bytes a sample: at least 6.4e6 GB)
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "run.t_end=1e12"},
       "run.sample_dt: (t_end - t0) / sample_dt = 1e+14 samples"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "run.t_end=1e12"},
       "GB held for the two runs): more than 1e6 samples"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "run.t_end=1e12", "--set",
        "run.sample_dt=1e7", "--set", "run.max_dt=1"},
       "run.max_dt: (t_end - t0) / max_dt = 1e+12 steps"},
      // the relay of width 0.001 over 1e5 s: 1e8 span-widths, hours of switching
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "run.t_end=1e5", "--set",
        "run.sample_dt=1"},
       "regularization.widths: (t_end - t0) / width = 1e+08 for width 0.001"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set",
        "run.max_events=1000000000000"},
       "run.max_events: must be an integer in [1, 1000000]"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set", "system.states=[]"},
       "system.states: empty"},
      {{"compare", src("scenarios/compare/quadratic.toml"), "--set",
        "system.states=[\"x1\",\"x1\"]"},
       "system.states: 'x1' is listed twice"},
      {{"sweep", file("empty.toml", "metrics = []\n" + sweep_base)}, "metrics: empty"},
      {{"sweep", file("wide.toml", "scenario = \"" + src("scenarios/chapter5/tss_5_1_1_smc.toml") +
                                       "\"\n" + wide)},
       "parameter: more than 1000000 grid points"},
      {{"sweep", file("lhs.toml", "method = \"lhs\"\nsamples = 100000000\n" + sweep_base)},
       "samples: must be an integer in [1, 1000000]"},
      {{"singularity", "map", src("scenarios/singularity/semi_regular_yaw.toml"), "--set",
        "singularity.map.points=[20000, 20000]"},
       "singularity.map.points: more than 1.6e7 poses"},
      {{"singularity", "map", src("scenarios/singularity/semi_regular_yaw.toml"), "--set",
        "singularity.map.u_range=[1, -1]"},
       "singularity.map.u_range: needs lower < upper"},
      {{"singularity", "map", src("scenarios/singularity/semi_regular_yaw.toml"), "--set",
        "singularity.map.points=[1e12, 3]"},
       "singularity.map.points: 2 to 20000"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const auto out = base / ("o" + std::to_string(n++));
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", out.string()});
    const auto r = run_argv(args, {}, base);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("trust: compare writes the same bytes in every run, whatever the address layout",
          "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-repro");
  for (const char* scenario : {"quadratic", "belt", "twisting"}) {
    std::vector<std::string> bytes;
    for (int run = 0; run < 3; ++run) {
      const auto out = base / (std::string(scenario) + std::to_string(run));
      // a different environment size moves the stack and the heap's start (and ASLR moves
      // the rest): an order that follows addresses would show here
      const auto env =
          asmc_test::environment_with({"ASMC_TEST_PAD=" + std::string(run * 4099, 'p')});
      const auto r =
          run_argv({"compare", src("scenarios/compare/" + std::string(scenario) + ".toml"), "--out",
                    out.string(), "--no-figure"},
                   env, base);
      INFO(r.output);
      REQUIRE((r.exit_code == 0 || r.exit_code == 3));
      bytes.push_back(asmc_test::read_file(out / "events.json") +
                      asmc_test::read_file(out / "filippov.csv"));
    }
    INFO(scenario);
    CHECK(bytes[0] == bytes[1]);
    CHECK(bytes[0] == bytes[2]);
  }
}

TEST_CASE("trust: nothing lost, nothing stale", "[apps][cli][trust]") {
  const auto base = scratch_dir("trust-lost");
  const std::string smc = src("scenarios/chapter5/tss_5_1_1_smc.toml");
  SECTION("a figure failure keeps the results, exits 0 and is named in summary.json") {
    const auto out = base / "nofig";
    const auto r = run_argv({"simulate", smc, "--out", out.string(), "--set", "sim.t_end=0.1"},
                            asmc_test::environment_with({"PATH=/nonexistent"}), base);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("warning: figure not made") != std::string::npos);
    CHECK(fs::exists(out / "trajectory.csv"));
    CHECK_FALSE(fs::exists(out / "trajectory.png"));
    const auto j = json_of(out / "summary.json");
    REQUIRE(j.contains("figure_warnings"));
    CHECK(j["figure_warnings"][0].get<std::string>().find("gnuplot") != std::string::npos);
  }
  SECTION("a reused --out loses the files of the earlier run that this run does not write") {
    const auto out = base / "reuse";
    auto run = [&](const std::string& mode) {
      const auto r = run_argv({"simulate", smc, "--out", out.string(), "--set", "sim.t_end=0.1",
                               "--set", "sim.mode=" + mode, "--no-figure"},
                              {}, base);
      INFO(r.output);
      REQUIRE(r.exit_code == 0);
    };
    run("ideal");
    REQUIRE(fs::exists(out / "events.json"));
    std::ofstream(out / "mine.txt") << "not asmc's\n";
    run("sampled");
    CHECK_FALSE(fs::exists(out / "events.json"));
    CHECK(fs::exists(out / "trajectory.csv"));
    CHECK(fs::exists(out / "mine.txt"));  // only files asmc wrote there are removed
  }
  SECTION("the staging folder of a dead run is removed by the next run; a live one is kept") {
    const auto out = base / "stale";
    fs::create_directories(out);
    const pid_t child = fork();
    if (child == 0) _exit(0);
    waitpid(child, nullptr, 0);  // a pid that no longer runs
    const auto dead = out / (".asmc-partial-" + std::to_string(child));
    const auto live = out / (".asmc-partial-" + std::to_string(getpid()));
    fs::create_directories(dead / "sub");
    std::ofstream(dead / "sub" / "big.csv") << "1,2,3\n";
    fs::create_directories(live);
    const auto r =
        run_argv({"simulate", smc, "--out", out.string(), "--set", "sim.t_end=0.05", "--no-figure"},
                 {}, base);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_FALSE(fs::exists(dead));
    CHECK(fs::exists(live));  // this test process still runs
    fs::remove_all(live);
  }
  SECTION("a refusal into an existing --out leaves it as it was") {
    const auto out = base / "kept";
    fs::create_directories(out);
    std::ofstream(out / "old.txt") << "x\n";
    const auto r =
        run_argv({"simulate", smc, "--out", out.string(), "--set", "sim.h=-1"}, {}, base);
    CHECK(r.exit_code == 2);
    CHECK(entries(out) == 1u);
  }
}
