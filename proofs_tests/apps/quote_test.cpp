// SPDX-License-Identifier: GPL-3.0-or-later
// One quoting function per language (docs/trust.md): for any text, the quoted form read back
// by that language's own reader (gnuplot, toml++ through TomlDocument, an RFC 4180 reader)
// is the text, and gnuplot runs nothing of it.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "asmc/app/progress.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc_test/cli.hpp"
#include "asmc_test/rc.hpp"

namespace fs = std::filesystem;

namespace {

/// Texts made of pieces every reader treats specially (quotes, escapes, substitutions,
/// separators, line breaks, control and non-ASCII characters).
rc::Gen<std::string> hostile_text() {
  static const std::vector<std::string> pieces{
      "a",    "Z9", " ", "'", "''", "\"", "\\",  "\\n", "\n", "\r", "\t", "\x01", "\x7f", "é",
      "中文", "$(", ")", "`", ";",  "#",  "[x]", "=",   ",",  "@m", "{",  "}",    "%s",   "&"};
  return rc::gen::map(
      rc::gen::container<std::vector<std::size_t>>(rc::gen::inRange<std::size_t>(0, pieces.size())),
      [](const std::vector<std::size_t>& k) {
        std::string s;
        for (auto i : k) s += pieces[i];
        return s;
      });
}

/// What gnuplot prints for `print <literal>` (stdout), run with an argument vector.
std::string gnuplot_print(const std::string& literal, const fs::path& dir) {
  const auto script = dir / "p.gp", out = dir / "p.out";
  std::ofstream(script) << "print " << literal << "\n";
  std::string exe = "gnuplot", arg = script.string();
  char* argv[] = {exe.data(), arg.data(), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) return "<no gnuplot>";
  int status = 0;
  waitpid(pid, &status, 0);
  return asmc_test::read_file(out);
}

/// Fields of one RFC 4180 record (the test's own reader).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

}  // namespace

TEST_CASE("trust: gnuplot_quoted is printed by gnuplot as the text and runs nothing",
          "[apps][trust][quote]") {
  const auto dir = asmc_test::scratch_dir("quote-gnuplot");
  const auto marker = dir / "MARKER";
  const std::string m = marker.string();
  for (const std::string& text :
       {std::string("it's"), std::string("`touch ") + m + "`", "$(touch " + m + ")",
        "x' . system(\"touch " + m + "\") . '", std::string("a\nprint system('touch ") + m + "')",
        std::string("ünï 中文 \"q\" ; @x")}) {
    INFO(text);
    std::string shown = text;
    for (auto& c : shown)
      if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    CHECK(gnuplot_print(asmc::app::gnuplot_quoted(text), dir) == shown + "\n");
  }
  CHECK_FALSE(fs::exists(marker));
  rc::prop("any text", [&] {
    const std::string text = *hostile_text();
    std::string shown = text;
    for (auto& c : shown)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    RC_ASSERT(gnuplot_print(asmc::app::gnuplot_quoted(text), dir) == shown + "\n");
  });
}

TEST_CASE("trust: toml_quoted reads back as the text", "[apps][trust][quote]") {
  rc::prop("any text", [] {
    const std::string text = *hostile_text();
    const auto doc = asmc::app::TomlDocument::parse(
        "name = " + asmc::app::toml_quoted(text) + "\n[plant]\nmass = 1\n", "q.toml");
    RC_ASSERT(doc.root().string("name") == text);
    RC_ASSERT(doc.root().section("plant").number("mass") == 1.0);  // nothing injected
  });
}

TEST_CASE("trust: csv_field reads back as one field", "[apps][trust][quote]") {
  rc::prop("any text without a line break", [] {
    std::string text = *hostile_text();
    for (auto& c : text)
      if (c == '\n' || c == '\r') c = ' ';  // the test's reader takes one line
    const auto f = csv_fields(asmc::app::csv_field(text) + ",next");
    RC_ASSERT(f.size() == 2u);
    RC_ASSERT(f[0] == text);
    RC_ASSERT(f[1] == std::string("next"));
  });
  CHECK(asmc::app::csv_field("plain") == "plain");
  CHECK(asmc::app::csv_field("a\nb") == "\"a\nb\"");
}

TEST_CASE("trust: shell_quoted is read back by sh as one word and expands nothing",
          "[apps][trust][quote]") {
  const auto dir = asmc_test::scratch_dir("quote-shell");
  const std::string marker = (dir / "MARKER").string();
  // sh prints its one argument word between brackets: two words or an expansion show
  const auto sh_word = [](const std::string& word) {
    return asmc_test::run_program({"sh", "-c", "printf '[%s]' " + word}).output;
  };
  for (const std::string& text : {"$(touch " + marker + ")", "`touch " + marker + "`",
                                  "a b; touch " + marker, std::string("it's"), std::string("")})
    CHECK(sh_word(asmc::app::shell_quoted(text)) == "[" + text + "]");
  CHECK_FALSE(fs::exists(marker));
  CHECK(asmc::app::shell_quoted("/tmp/o-1/replay.toml") == "/tmp/o-1/replay.toml");
  rc::prop("any text", [&] {
    const std::string text = *hostile_text();
    RC_ASSERT(sh_word(asmc::app::shell_quoted(text)) == "[" + text + "]");
    RC_ASSERT(asmc_test::split_words(asmc::app::shell_quoted(text)) ==
              std::vector<std::string>{text});
  });
}

TEST_CASE("trust: integers are refused outside their range, --set keys without empty segments",
          "[apps][trust][toml]") {
  const auto doc = asmc::app::TomlDocument::parse("n = 4294967297\nm = -1\nk = 7\n", "i.toml");
  CHECK_THROWS_WITH(doc.root().integer_in("n", 1, 1, 6),
                    "i.toml: n: must be an integer in [1, 6] (got 4294967297)");
  CHECK_THROWS_AS(doc.root().integer_in("m", 1, 0, 6), asmc::InputError);
  CHECK(doc.root().integer_in("k", 1, 1, 7) == 7);
  CHECK(doc.root().integer_in("absent", 3, 1, 7) == 3);
  for (const std::string bad : {"sim..h=1", ".sim.h=1", "sim.h.=1", "..=1", ".=1"}) {
    INFO(bad);
    CHECK_THROWS_AS(asmc::app::TomlDocument::parse("[sim]\nh = 2\n", "s.toml", {bad}),
                    asmc::InputError);
  }
  const auto ok = asmc::app::TomlDocument::parse("[sim]\nh = 2\n", "s.toml", {"sim.h=3"});
  CHECK(ok.root().section("sim").number("h") == 3.0);
}

TEST_CASE("trust: the progress line shows done/total, rate and ETA", "[apps][trust]") {
  CHECK(asmc::app::Progress::line("asmc check: cases", 25, 100, 5.0) ==
        "asmc check: cases: 25/100 (25%), 5/s, ETA 15 s");
  CHECK(asmc::app::Progress::line("x", 100, 100, 4.0) == "x: 100/100 (100%), 25/s");
  CHECK(asmc::app::Progress::line("x", 7, 0, 2.0) == "x: 7, 3.5/s");
}
