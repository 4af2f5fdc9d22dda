// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Pareto tuning of the weights p0, p1, p2 of (3.14) (section 3.2.3). With p0 fixed and
/// p2 = 1 - p0 - p1 (3.28), two objectives of p1 in (0, 1 - p0):
///   F1(p1) = A + sqrt(A^2 + (p2/p1) r3),  A = sqrt(p1) r1 + (p2/sqrt(p1)) r2
///            (e2+ = 2 / F1: the "workability zone", to be made large),
///   F2(p1) = r4 + r5 / F1 + r6 / F1^2   (the zone mu of (3.17), to be made small),
///   r1 = sqrt(2)/(gamma-1),  r2 = 2 sqrt(L_f)/(gamma-1) + (alpha sqrt(2n) + 2 xi+)/((gamma-1) E),
///   r3 = 216 sqrt(L_f) / ((gamma-1) 10 eps),  r4 = gamma eps sqrt(210)/27 sqrt(p1),
///   r5 = 2 [p2 (alpha sqrt(n) + sqrt(2) xi+) + sqrt(p2/2) + E (p1 + sqrt(2 L_f) p2)],
///   r6 = 4 sqrt(2 L_f) p2.
/// This is the seed's printed text with two reading choices: E, printed both as eps^{10/27}
/// and as eps 10/27 for the same factor; and r4, printed as gamma eps sqrt(210)/27 sqrt(p1)
/// but, in the proof it comes from, (10/27) eps gamma sqrt(p1/2) (R4Form::FromProof).
/// docs/control.md reports what each reading gives for Table 2.
/// The 3.2.3 text writes F2 = r1 + r2/F1 + r3/F1^2, reusing r1..r3; (3.17) names them r4..r6,
/// which is what we use. The Pareto set P is the non-dominated part of the curve
/// (F1(p1), F2(p1)); the utopia point is (min F1, min F2); the optimum is the point of P
/// nearest to it (Euclidean, optionally after scaling each objective to [0, 1] over P).
#include <vector>

namespace asmc {

enum class EpsilonFactor { Power, Product };  // E = eps^{10/27} or E = 10 eps / 27
enum class R4Form {
  Printed,
  FromProof
};  // gamma eps sqrt(210)/27 sqrt(p1) | (10/27) eps gamma sqrt(p1/2)

struct ParetoParams {
  double p0 = 0.2, eps = 0.5, alpha = 50, xi_plus = 10, gamma = 70, L_f = 20;
  int n = 2;
  EpsilonFactor r2_factor = EpsilonFactor::Power;
  EpsilonFactor r5_factor = EpsilonFactor::Power;
  R4Form r4_form = R4Form::FromProof;
  bool normalize = false;  // distance to the utopia point in objectives scaled to [0, 1]
  int grid = 20000;        // samples of p1 for the Pareto set
};

struct ParetoPoint {
  double p1, p2, F1, F2;
};

struct ParetoResult {
  std::vector<ParetoPoint> pareto_set;  // ordered by p1
  double utopia_F1, utopia_F2;          // (min F1, min F2)
  double p1_min_F1, p1_min_F2;          // where each minimum is attained
  ParetoPoint optimum;                  // projection of the utopia point onto the set
  double distance;                      // from the utopia point to the optimum
};

double compute_pareto_F1(const ParetoParams& p, double p1);
double compute_pareto_F2(const ParetoParams& p, double p1);

/// Throws InputError for p0 outside (0, 1), gamma <= 1, eps <= 0 or n < 1.
ParetoResult compute_pareto(const ParetoParams& p);

}  // namespace asmc
