// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc pareto`: Pareto-optimal weights p1, p2 of (3.14) for given p0, eps, alpha, xi+,
// gamma, L_f, n (section 3.2.3; defaults are the seed's Table 2). Prints the utopia point,
// the optimum (projection of the utopia point onto the Pareto set) and, with --out DIR,
// writes the Pareto set to DIR/pareto.csv (staged, renamed when complete).
#include <fstream>
#include <iomanip>
#include <iostream>

#include "asmc/app/command.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/control/pareto.hpp"

namespace {

struct Options {
  asmc::ParetoParams p;
  std::string r2 = "power", r5 = "power", r4 = "proof", out;
};

const bool registered = asmc::app::register_command(
    "pareto", "Pareto-optimal p1, p2 of the observer-based adaptive SMC (3.2.3)",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<Options>();
      sub.add_option("--p0", o->p.p0, "weight p0 of (3.14), in (0, 1)")->capture_default_str();
      sub.add_option("--eps", o->p.eps, "epsilon of (3.13)")->capture_default_str();
      sub.add_option("--alpha", o->p.alpha, "alpha of (3.11)")->capture_default_str();
      sub.add_option("--xi-plus", o->p.xi_plus, "disturbance bound xi+")->capture_default_str();
      sub.add_option("--gamma", o->p.gamma, "gamma of (3.12), > 1")->capture_default_str();
      sub.add_option("--L-f", o->p.L_f, "L_f of the proof")->capture_default_str();
      sub.add_option("--n", o->p.n, "degrees of freedom")->capture_default_str();
      const std::vector<std::string> readings{"power", "product"};
      sub.add_option("--r2-factor", o->r2,
                     "eps factor in r2: power (eps^(10/27)) or product (10 eps/27)")
          ->check(CLI::IsMember(readings))
          ->capture_default_str();
      sub.add_option("--r5-factor", o->r5, "eps factor in r5: power or product")
          ->check(CLI::IsMember(readings))
          ->capture_default_str();
      sub.add_option("--r4-form", o->r4,
                     "r4: proof ((10/27) eps gamma sqrt(p1/2)) or printed (gamma eps sqrt(210)/27 "
                     "sqrt(p1))")
          ->check(CLI::IsMember(std::vector<std::string>{"proof", "printed"}))
          ->capture_default_str();
      sub.add_flag("--normalize", o->p.normalize, "scale F1, F2 to [0, 1] over the Pareto set");
      sub.add_option("--grid", o->p.grid, "samples of p1")->capture_default_str();
      sub.add_option("--out", o->out, "write the Pareto set (p1,p2,F1,F2) to DIR/pareto.csv");
      return [o] {
        auto f = [](const std::string& s) {
          return s == "power" ? asmc::EpsilonFactor::Power : asmc::EpsilonFactor::Product;
        };
        o->p.r2_factor = f(o->r2);
        o->p.r5_factor = f(o->r5);
        o->p.r4_form = o->r4 == "printed" ? asmc::R4Form::Printed : asmc::R4Form::FromProof;
        const auto r = asmc::compute_pareto(o->p);
        std::cout << std::setprecision(6) << "reading: r2 eps factor " << o->r2
                  << ", r5 eps factor " << o->r5 << ", r4 " << o->r4
                  << (o->p.normalize ? ", normalized distance" : ", raw distance") << "\n"
                  << "utopia F1 " << r.utopia_F1 << " (p1 " << r.p1_min_F1 << "), F2 "
                  << r.utopia_F2 << " (p1 " << r.p1_min_F2 << ")\n"
                  << "pareto points " << r.pareto_set.size() << "\n"
                  << "p1opt " << std::setprecision(4) << std::fixed << r.optimum.p1 << "\n"
                  << "p2opt " << r.optimum.p2 << "\n"
                  << std::defaultfloat << std::setprecision(6) << "F1 " << r.optimum.F1 << " F2 "
                  << r.optimum.F2 << " e2_plus " << 2.0 / r.optimum.F1 << " distance " << r.distance
                  << "\n";
        if (!o->out.empty()) {
          asmc::app::OutputDir dir(o->out);
          std::ofstream out(dir.file("pareto.csv"));
          if (!out) throw asmc::InputError("--out", "cannot write in " + o->out);
          out << "p1,p2,F1,F2\n";
          for (const auto& q : r.pareto_set)
            out << asmc::shortest(q.p1) << "," << asmc::shortest(q.p2) << ","
                << asmc::shortest(q.F1) << "," << asmc::shortest(q.F2) << "\n";
          out.close();
          dir.commit();
        }
        return 0;
      };
    });

}  // namespace
