// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/reproduce_verify.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/verify.hpp"

namespace fs = std::filesystem;

namespace asmc::app {

std::vector<VerificationSpec> parse_verifications(const TomlSection& root, const fs::path& base,
                                                  const fs::path& out,
                                                  const std::vector<std::string>& only) {
  const bool wanted = only.empty() || std::find(only.begin(), only.end(), "verify") != only.end();
  std::vector<VerificationSpec> specs;
  for (const auto& v : root.sections("verification")) {
    VerificationSpec s;
    s.id = v.string("id");
    s.text = v.string("text");
    s.seed = v.string("seed");
    s.note = v.string("note", "");
    s.paving_caption = v.string("paving_caption", "");
    if (!v.has("expect")) v.fail("expect", "missing (certified, refuted or undecided)");
    s.expect = v.choice("expect", {"certified", "refuted", "undecided"}, "certified");
    s.problem = base / v.string("problem");
    if (!fs::is_regular_file(s.problem)) v.fail("problem", "no such file " + s.problem.string());
    if (!wanted) continue;
    VerifyOptions o;
    o.problem = s.problem;
    o.no_figure = false;
    o.out = out;  // run_verify adds verify/<id>/
    s.loaded = load_verify_problem(o);
    specs.push_back(std::move(s));
  }
  return specs;
}

std::string run_verifications(const std::vector<VerificationSpec>& specs, OutputDir& out,
                              VerificationTally& tally) {
  if (specs.empty()) return "";
  std::ostringstream md;
  md << "\n## Interval verification (`asmc verify`)\n\n"
     << "Each problem of `scenarios/verify/` decided over a whole box by interval branch and "
        "bound (docs/verification.md); outputs under `verify/<id>/` (report.json, paving, "
        "replay.toml for a refuted SMC problem).\n\n"
     << "| id | claim | the seed says | verdict | certified / refuted / undecided | boxes | "
        "time [s] | expected |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int done = 0;
  std::ostringstream pavings;  // the 2-D pavings, after the table
  for (const auto& s : specs) {
    ++done;
    if (show_progress())
      std::cerr << "\r[verify " << done << "/" << specs.size() << "] " << s.id
                << "                    " << std::flush;
    const auto report = run_verify(*s.loaded, out, "verify/" + s.id + "/");
    const std::string verdict = report["verdict"].get<std::string>();
    const bool agrees = verdict == s.expect;
    ++(agrees ? tally.agree : tally.disagree);
    const auto& f = report["fractions"];
    std::ostringstream fr, secs;
    fr << std::setprecision(4) << f["certified"].get<double>() << " / "
       << f["refuted"].get<double>() << " / " << f["undecided"].get<double>();
    secs << std::setprecision(3) << report["counters"]["seconds"].get<double>();
    std::string detail;
    if (report["counterexample"].is_object()) {
      std::ostringstream cx;
      cx << "; counterexample " << report["counterexample"]["point"].dump();
      if (report["replay"].is_object() && report["replay"].contains("command"))
        cx << "; replay: `" << report["replay"]["command"].get<std::string>() << "`";
      detail = cx.str();
    }
    if (report.contains("adaptive_condition")) {
      std::ostringstream ac;
      ac << std::setprecision(6) << "; gamma0 needed > "
         << report["adaptive_condition"]["required_gamma0"]["attained_lower"].get<double>()
         << " (enclosure upper "
         << report["adaptive_condition"]["required_gamma0"]["upper"].get<double>() << ")";
      detail += ac.str();
    }
    if (report.contains("observer_storage")) {
      std::ostringstream os;
      const auto& o = report["observer_storage"];
      os << std::setprecision(6) << "; mu = " << o["mu"].get<double>()
         << ", sqrt(V) <= " << o["sqrt_V_upper"].get<double>() << " on the box"
         << (o["vacuous"].get<bool>() ? " (vacuous: the box lies inside the zone)" : "");
      detail += os.str();
    }
    if (report["reaching_time"].is_object()) {
      std::ostringstream rt;
      rt << std::setprecision(5)
         << "; t_reach <= " << report["reaching_time"]["bound_upper"].get<double>() << " s";
      detail += rt.str();
    }
    auto cell = [](std::string t) {
      std::string o;
      for (char ch : t) o += ch == '|' ? std::string("\\|") : std::string(1, ch);
      return o;
    };
    md << "| " << s.id << " | " << cell(s.text) << " (`" << s.problem.filename().string() << "`) | "
       << cell(s.seed) << " | **" << verdict << "**" << cell(detail) << " | " << fr.str() << " | "
       << report["counters"]["boxes"].get<long>() << " | " << secs.str() << " | " << s.expect
       << (agrees ? "" : " (**differs**)") << (s.note.empty() ? "" : ": " + cell(s.note)) << " |\n";
    const std::string paving = "verify/" + s.id + "/paving.png";
    if (!s.paving_caption.empty() && fs::is_regular_file(out.staging() / paving))
      pavings << "![" << s.id << " paving](" << paving << ")\n\n*" << paving << ": " << s.id << ", "
              << verdict << ", certified / refuted / undecided fractions " << fr.str()
              << " of the box (green / red / amber boxes). " << s.paving_caption << "*\n\n";
  }
  if (show_progress()) std::cerr << "\n";
  md << "\n" << pavings.str();
  return md.str();
}

}  // namespace asmc::app
