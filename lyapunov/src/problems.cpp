// SPDX-License-Identifier: GPL-3.0-or-later
// The verification problems of `asmc verify` from configs (asmc/lyapunov/problems.hpp).
#include "asmc/lyapunov/problems.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "asmc/lyapunov/adaptive_condition.hpp"
#include "asmc/lyapunov/observer_storage.hpp"
#include "asmc/lyapunov/sigma_min_sliding.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: instantiates TssTpl for Interval and AutoDiff-over-Interval
#include "asmc/model/tss.hxx"

namespace asmc::lyapunov {
namespace {

std::uint64_t next_factory_id() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

/// The linear plant in the box's scalar, without casting its coefficients per call (a cast
/// built three 6 x 6 MatN of the scalar; issue 17). The double and Interval plants are cast
/// once and shared. The AutoDiff plant of in-place gradients is cast once per thread (its
/// constants carry zero derivatives of the gradient's fixed size, interval.hpp, so no
/// operation writes into them); other AutoDiff scalars are cast per call.
struct LinearFactory {
  MatN<double> K, B, G;
  LinearAffinePlant plant{K, B, G};
  LinearAffinePlantTpl<Interval> interval = plant.cast<Interval>();
  // these coefficients (a copy shares them): the key of the per-thread AutoDiff plant
  std::uint64_t id = next_factory_id();

  template <class S>
  decltype(auto) operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    if constexpr (std::is_same_v<S, double>)
      return (plant);
    else if constexpr (std::is_same_v<S, Interval>)
      return (interval);
    else if constexpr (is_in_place_interval_ad<S>)
      return thread_plant<S>();
    else
      return plant.cast<S>();
  }

  /// This thread's AutoDiff plant.
  template <class S>
  const LinearAffinePlantTpl<S>& thread_plant() const {
    struct Slot {
      std::uint64_t id = 0;
      LinearAffinePlantTpl<S> plant{MatN<S>(), MatN<S>(), MatN<S>()};
    };
    thread_local Slot slot;
    if (slot.id != id) {
      slot.plant = plant.cast<S>();
      slot.id = id;
    }
    return slot.plant;
  }
};
struct TssFactory {
  TssParameters p;
  template <class S>
  TssTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return TssTpl<S>(p.template cast<S>());
  }
};

/// The formula plant in the box's scalar (the programs are shared, the parameters cast).
struct FormulaFactory {
  std::shared_ptr<const expr::FormulaPlantProgram> program;
  std::vector<double> parameters;
  template <class S>
  expr::FormulaPlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return expr::FormulaPlantTpl<S>(program, std::vector<S>(parameters.begin(), parameters.end()));
  }
};

/// Calls fn(factory) with the plant's factory; `hexapod`: whether fn takes the hexapod.
template <bool hexapod, class Fn>
auto with_factory(const ProblemPlant& plant, Fn&& fn) {
  if (const auto* l = std::get_if<LinearPlantConfig>(&plant))
    return fn(LinearFactory{l->stiffness, l->damping, l->input});
  if (const auto* t = std::get_if<TssParameters>(&plant)) return fn(TssFactory{*t});
  if (const auto* e = std::get_if<expr::FormulaPlant>(&plant))
    return fn(FormulaFactory{e->program_ptr(), e->parameters()});
  if constexpr (hexapod) {
    return fn(HexapodPlant{Hexapod(std::get<HexapodParameters>(plant))});
  } else {
    throw std::invalid_argument("the hexapod is verified for the SMC properties only");
    return fn(TssFactory{});
  }
}

IntervalVector or_zero(const std::optional<IntervalVector>& v, int n) {
  return v ? *v : IntervalVector::Constant(n, Interval(0.0));
}

/// The conventional law's gain: k = L + rho (parameters rho, L) or a fixed k.
void smc_gain(const SmcProblemConfig& cfg, SmcLawData& d, std::vector<std::string>& params,
              std::vector<Interval>& values) {
  d.c = cfg.c;
  d.gain_from_bound = cfg.gain_from_bound;
  d.cancel_known = cfg.cancel_known;
  d.gain_param = static_cast<int>(params.size());
  if (d.gain_from_bound) {
    params.insert(params.end(), {"rho", "L"});
    values.insert(values.end(), {cfg.rho, cfg.L});
    d.bound_param = d.gain_param + 1;
  } else {
    params.push_back("k");
    values.push_back(cfg.k);
  }
}

void claimed_rate(const SmcProblemConfig& cfg, SmcLawData& d, std::vector<std::string>& params,
                  std::vector<Interval>& values) {
  if (cfg.claim != SmcClaim::LyapunovDecrease || !cfg.rate) return;
  params.push_back("rate");
  values.push_back(*cfg.rate);
  d.rate_param = static_cast<int>(params.size()) - 1;
}

/// x1, x2, xi (default [-L, L] with L the gain's bound, or 0), then the parameters.
IntervalVector smc_domain(const SmcProblemConfig& cfg, int n, const SmcLawData& d,
                          const std::vector<Interval>& values) {
  IntervalVector xi(n);
  if (cfg.xi) {
    xi = *cfg.xi;
  } else {
    const double L = d.gain_from_bound && d.bound_param >= 0 ? values[d.bound_param].upper() : 0.0;
    for (int i = 0; i < n; ++i) xi(i) = Interval(-L, L);
  }
  IntervalVector domain(3 * n + static_cast<int>(values.size()));
  domain << cfg.x1, cfg.x2, xi, Eigen::Map<const IntervalVector>(values.data(), values.size());
  return domain;
}

std::string default_equations(SmcClaim claim) {
  return claim == SmcClaim::SlidingExistence ? "(2.4)-(2.6)" : "(2.3)-(2.5)";
}

/// [box] mass, inertia of a hexapod problem: parameters of the true plant.
void hexapod_mismatch(const SmcProblemConfig& cfg, HexapodPlant& plant,
                      std::vector<std::string>& params, std::vector<Interval>& values,
                      std::vector<int>& mismatch) {
  if (cfg.mass) {
    plant.mass_param = static_cast<int>(params.size());
    mismatch.push_back(plant.mass_param);
    params.push_back("mass");
    values.push_back(*cfg.mass);
  }
  if (cfg.inertia) {
    plant.inertia_param = static_cast<int>(params.size());
    for (int i = 0; i < 3; ++i) {
      mismatch.push_back(plant.inertia_param + i);
      params.push_back(std::string("J") + "xyz"[i]);
      values.push_back((*cfg.inertia)(i));
    }
  }
}

/// The sigma_min summary over the final boxes of a search.
template <class Margins>
SigmaMinSummary sigma_min_summary(const Margins& f, int n, bool regularized, const BnbResult& r) {
  SigmaMinSummary out;
  double lower = std::numeric_limits<double>::infinity(), m_upper = 0;
  for (const auto& leaf : r.leaves) {
    const IntervalVector P = leaf.box.tail(leaf.box.size() - 3 * n);
    const Interval s = f.law_sigma_min(leaf.box);
    lower = std::min(lower, s.lower());
    if (regularized) {
      const Interval e = boost::numeric::square(P(1));
      m_upper = std::max(m_upper, (e / (boost::numeric::square(s) + e)).upper());
    }
  }
  out.sigma_min_g_lower = lower;
  if (regularized) out.m_eps_upper = m_upper;
  return out;
}

/// Sliding existence or decrease certified with an interval lower bound on sigma_min(g)
/// (plants with a near-singular g, the hexapod): lyapunov/sigma_min_sliding.hpp.
template <class Factory>
SmcProblem sigma_min_problem(const SmcProblemConfig& cfg, Factory factory, int n,
                             const std::vector<std::string>& coords) {
  SmcProblem out;
  out.equations = default_equations(cfg.claim);
  SigmaMinSlidingMargins<Factory> f(std::move(factory));
  f.n = n;
  f.claim = cfg.claim;
  f.smc.x1_target = cfg.x1_target;
  std::vector<std::string> params;
  std::vector<Interval> values;
  if (cfg.regularized) {
    out.equations =
        cfg.claim == SmcClaim::SlidingExistence ? "(2.23)-(2.26)" : "(2.3)-(2.5), (2.23)-(2.26)";
    f.law = SmcLaw::Regularized;
    f.smc.c = cfg.c;
    f.smc.gain_from_bound = false;
    params = {"k", "eps"};
    values = {cfg.k, cfg.eps};
    f.smc.gain_param = 0;
    f.eps_param = 1;
  } else {
    smc_gain(cfg, f.smc, params, values);
  }
  claimed_rate(cfg, f.smc, params, values);
  std::vector<int> mismatch;
  if constexpr (std::is_same_v<Factory, HexapodPlant>) {
    hexapod_mismatch(cfg, f.plant, params, values, mismatch);
    out.mass_param = f.plant.mass_param;
    out.inertia_param = f.plant.inertia_param;
  }
  const IntervalVector domain = smc_domain(cfg, n, f.smc, values);
  f.scale.resize(2 * n);
  for (int i = 0; i < 2 * n; ++i) f.scale(i) = boost::numeric::width(domain(i));
  f.param_scale = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(params.size()));
  for (const int j : mismatch) f.param_scale(j) = boost::numeric::width(domain(3 * n + j));
  out.law = f.smc;
  out.eps_param = f.eps_param;
  out.rate = f.smc.rate_param >= 0 ? values[f.smc.rate_param] : values[0];
  out.sigma_min = [f, n, reg = cfg.regularized](const BnbResult& r) {
    return sigma_min_summary(f, n, reg, r);
  };
  out.property = std::make_unique<MarginProperty<SigmaMinSlidingMargins<Factory>>>(
      f, cfg.name, smc_variable_names(n, params, coords), domain,
      cfg.claim == SmcClaim::SlidingExistence);
  return out;
}

/// The regularized SMC (2.23)-(2.26) with its closed-loop certificate (sliding existence).
template <class Factory>
SmcProblem regularized_problem(const SmcProblemConfig& cfg, Factory factory, int n,
                               const std::vector<std::string>& coords) {
  if (cfg.claim != SmcClaim::SlidingExistence)
    throw std::invalid_argument("the regularized SMC is verified for sliding existence");
  SmcProblem out;
  out.equations = "(2.23)-(2.26)";
  RegularizedSmcMargins<Factory> f;
  f.n = n;
  f.plant = std::move(factory);
  f.c = cfg.c;
  f.x1_target = cfg.x1_target;
  f.gain_param = 0;
  f.eps_param = 1;
  IntervalVector domain(3 * n + 2);
  domain << cfg.x1, cfg.x2, or_zero(cfg.xi, n), cfg.k, cfg.eps;
  out.law.c = f.c;
  out.law.x1_target = f.x1_target;
  out.law.gain_from_bound = false;
  out.eps_param = 1;
  out.rate = cfg.k;
  out.property = std::make_unique<MarginProperty<RegularizedSmcMargins<Factory>>>(
      f, cfg.name, smc_variable_names(n, {"k", "eps"}, coords), domain, true);
  return out;
}

/// The conventional SMC with its closed-loop certificate.
template <class Factory>
SmcProblem conventional_problem(const SmcProblemConfig& cfg, Factory factory, int n,
                                const std::vector<std::string>& coords) {
  SmcProblem out;
  out.equations = default_equations(cfg.claim);
  SmcMargins<Factory> f;
  f.n = n;
  f.claim = cfg.claim;
  f.plant = std::move(factory);
  f.law.x1_target = cfg.x1_target;
  std::vector<std::string> params;
  std::vector<Interval> values;
  smc_gain(cfg, f.law, params, values);
  claimed_rate(cfg, f.law, params, values);
  const IntervalVector domain = smc_domain(cfg, n, f.law, values);
  out.law = f.law;
  out.rate = f.law.rate_param >= 0 ? values[f.law.rate_param] : values[0];
  out.property = std::make_unique<MarginProperty<SmcMargins<Factory>>>(
      f, cfg.name, smc_variable_names(n, params, coords), domain,
      cfg.claim == SmcClaim::SlidingExistence);
  return out;
}

AdaptiveSummary adaptive_summary(const auto& f, const Interval& gamma0, const BnbResult& r) {
  // an upper bound from the interval enclosure on every final box (they cover the domain),
  // a lower bound attained at their midpoints (double)
  double upper = 0, lower = 0;
  for (const auto& leaf : r.leaves) {
    Tri exact = Tri::False;
    const auto enc = f.required(IntervalVector(leaf.box), &exact);
    const auto at = f.required(Eigen::VectorXd(midpoint(leaf.box)), &exact);
    if (f.per_component) {
      for (std::size_t i = 0; i < enc.size(); ++i) {
        upper = std::max(upper, enc[i].upper());
        lower = std::max(lower, at[i]);
      }
    } else {
      upper = std::max(upper, enc[0].upper());
      if (certainly(exact)) lower = std::max(lower, at[1]);
    }
  }
  return {upper, lower, lower < gamma0.lower() && upper < gamma0.lower()};
}

}  // namespace

int plant_dof(const ProblemPlant& plant) {
  if (const auto* l = std::get_if<LinearPlantConfig>(&plant))
    return static_cast<int>(l->input.rows());
  if (const auto* e = std::get_if<expr::FormulaPlant>(&plant)) return e->dof();
  return std::holds_alternative<TssParameters>(plant) ? 2 : 6;
}

std::vector<std::string> plant_coordinates(const ProblemPlant& plant) {
  if (std::holds_alternative<TssParameters>(plant)) return {"alpha", "beta"};
  if (std::holds_alternative<HexapodParameters>(plant))
    return {"X", "Y", "Z", "phi1", "phi2", "phi3"};
  if (const auto* e = std::get_if<expr::FormulaPlant>(&plant)) return e->program().coordinate_names;
  return {};
}

SmcProblem build_smc_problem(const SmcProblemConfig& cfg, const ProblemPlant& plant) {
  const int n = plant_dof(plant);
  const auto coords = plant_coordinates(plant);
  const bool hexapod = std::holds_alternative<HexapodParameters>(plant);
  return with_factory<true>(plant, [&](auto factory) {
    if constexpr (std::is_same_v<decltype(factory), HexapodPlant>) {
      return sigma_min_problem(cfg, std::move(factory), n, coords);
    } else {
      if (hexapod || cfg.sigma_min) return sigma_min_problem(cfg, std::move(factory), n, coords);
      if (cfg.regularized) return regularized_problem(cfg, std::move(factory), n, coords);
      return conventional_problem(cfg, std::move(factory), n, coords);
    }
  });
}

AdaptiveProblem build_adaptive_problem(const AdaptiveProblemConfig& cfg,
                                       const ProblemPlant& plant) {
  const int n = plant_dof(plant);
  const auto coords = plant_coordinates(plant);
  return with_factory<false>(plant, [&](auto factory) {
    AdaptiveConditionMargins<decltype(factory)> f;
    f.n = n;
    f.plant = std::move(factory);
    f.c = cfg.c;
    f.cancel_known = cfg.cancel_known;
    f.per_component = cfg.per_component;
    f.k_max = cfg.k_max;
    IntervalVector domain(4 * n + 3);
    domain << cfg.x1, cfg.x2, or_zero(cfg.xi, n), or_zero(cfg.xi_rate, n), cfg.gamma0, cfg.k_min,
        cfg.varrho;
    AdaptiveProblem out;
    out.summary = [f, gamma0 = cfg.gamma0](const BnbResult& r) {
      return adaptive_summary(f, gamma0, r);
    };
    out.property = std::make_unique<MarginProperty<decltype(f)>>(
        f, cfg.name, adaptive_condition_variable_names(n, coords), domain, true);
    return out;
  });
}

ObserverProblem build_observer_problem(const ObserverProblemConfig& cfg,
                                       const ProblemPlant& plant) {
  const int n = plant_dof(plant);
  const auto coords = plant_coordinates(plant);
  return with_factory<false>(plant, [&](auto factory) {
    ObserverStorageMargins<decltype(factory)> f;
    f.n = n;
    f.plant = std::move(factory);
    f.law.params = cfg.law;
    f.mu = f.law.mu_zone();
    f.claim_gamma = cfg.rate;
    IntervalVector domain(5 * n);
    domain << cfg.x1_hat, cfg.x2_hat, cfg.e1, cfg.e2, or_zero(cfg.xi, n);
    std::vector<std::string> names;
    for (const std::string part : {"x1_hat_", "x2_hat_", "e1_", "e2_", "xi_"})
      for (int i = 0; i < n; ++i)
        names.push_back(part + (coords.size() == static_cast<std::size_t>(n)
                                    ? coords[i]
                                    : std::to_string(i + 1)));
    ObserverProblem out;
    out.mu = f.mu;
    out.summary = [f](const BnbResult& r) {
      ObserverSummary s;
      s.mu = f.mu;
      for (const auto& leaf : r.leaves)
        s.sqrt_V_upper = std::max(
            s.sqrt_V_upper, boost::numeric::sqrt(f.storage(IntervalVector(leaf.box))).upper());
      return s;
    };
    out.property = std::make_unique<MarginProperty<decltype(f)>>(f, cfg.name, names, domain, false);
    return out;
  });
}

SmcProblemConfig smc_problem_config(const ConventionalSmcLaw& law, SmcClaim claim) {
  if (law.gain_mode == SmcGainMode::StateNorm)
    throw std::invalid_argument("the state-norm gain k = ||f + C x2|| + L + rho is not verified");
  SmcProblemConfig c;
  c.claim = claim;
  c.c = law.c;
  c.x1_target = law.x1_target;
  c.cancel_known = law.cancel_known;
  c.gain_from_bound = law.gain_mode == SmcGainMode::Bound;
  c.k = Interval(law.k);
  c.rho = Interval(law.rho);
  c.L = Interval(law.bound_L);
  return c;
}

SmcLayout smc_layout(const SmcProblem& p) {
  return {static_cast<int>(p.law.c.size()), p.law, p.eps_param, p.mass_param, p.inertia_param};
}

SmcPoint SmcLayout::point(const Eigen::VectorXd& x) const {
  SmcPoint p;
  p.x1 = x.segment(0, n);
  p.x2 = x.segment(n, n);
  p.xi = x.segment(2 * n, n);
  const auto param = [&](int i) { return x(3 * n + i); };
  if (law.gain_from_bound) {
    p.rho = param(law.gain_param);
    p.L = param(law.bound_param);
  } else {
    p.k = param(law.gain_param);
  }
  if (eps_param >= 0) p.eps = param(eps_param);
  if (mass_param >= 0) p.mass = param(mass_param);
  if (inertia_param >= 0) p.inertia = Eigen::Vector3d(x.segment<3>(3 * n + inertia_param));
  return p;
}

ObserverPoint observer_point(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size() / 5;
  ObserverPoint p;
  p.x1_hat = x.segment(0, n);
  p.x2_hat = x.segment(n, n);
  p.x1 = p.x1_hat + x.segment(2 * n, n);
  p.x2 = p.x2_hat + x.segment(3 * n, n);
  p.xi = x.segment(4 * n, n);
  return p;
}

double sup_norm(const IntervalVector& b) {
  double s = 0;
  for (Eigen::Index i = 0; i < b.size(); ++i)
    s += std::pow(std::max(std::abs(b(i).lower()), std::abs(b(i).upper())), 2);
  return std::sqrt(s);
}

}  // namespace asmc::lyapunov
