#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Piecewise-polynomial problems of scenarios/compare/ (closed forms in docs/speed.md),
solved the way a SciPy user would: solve_ivp with terminal event functions and hand-written
mode logic (one-sided fields until a surface is reached, then the Filippov sliding field with
the weights' exits as events), for RK45, DOP853 and LSODA at several tolerances. Prints the
RHS calls (nfev, the initial step selection included) and the final-state error against the
closed form, and, if the asmc executable is given (or found at build/ci/apps/asmc), asmc's
counts from `asmc compare <scenario> --out D --no-figure` (summary.json, filippov.counters).

    /usr/bin/python3 bench/scipy_events_pwpoly.py   (Debian python3-scipy) [path/to/asmc]
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))


def quadratic():
    """x1' = u + 1/2, x2' = u^2 + u, u = 1 below x1 = 0, -1 above; from (-1, 0): x1 = 0 at
    t = 2/3 (x2 = 4/3), then sliding with weight 3/4 and x2' = 1/2: x2(2.1) = 2.05."""

    def side(t, x):
        return np.array([1.5, 2.0])

    def slide(t, x):  # (2.31) with grad h = (1, 0): f_- = (3/2, 2), f_+ = (-1/2, 0)
        fm, fp = np.array([1.5, 2.0]), np.array([-0.5, 0.0])
        w = fm[0] / (fm[0] - fp[0])
        return (1 - w) * fm + w * fp

    phases = {
        "below": (side, [(lambda t, x: x[0], +1, "slide", [0])]),
        "slide": (slide, []),  # the weight is constant (3/4): no exit
    }
    return "quadratic", phases, "below", np.array([-1.0, 0.0]), 2.1, np.array([0.0, 2.05])


def intersection():
    """x1' = u1, x2' = u2, x3' = (1 + u1)(1 + u2)/2, u_j = -sign(x_j); from (1, 2, 0): x1 = 0 at
    t = 1, sliding on x1 (u1 = 0, x3' = 0) until x2 = 0 at t = 2, then on both with the
    bilinear weights 1/2 (x3' = 1/2): x(3) = (0, 0, 1/2)."""

    def f(u1, u2):
        return np.array([u1, u2, (1 + u1) * (1 + u2) / 2])

    def both_plus(t, x):
        return f(-1.0, -1.0)

    def on_x1(t, x):  # (2.31) on x1 with u2 = -1: weights 1/2 of u1 = +-1
        return 0.5 * f(1.0, -1.0) + 0.5 * f(-1.0, -1.0)

    def on_both(t, x):  # the bilinear combination of the four corners, weights 1/2 each
        return sum(0.25 * f(a, b) for a in (-1.0, 1.0) for b in (-1.0, 1.0))

    phases = {
        "plus": (both_plus, [(lambda t, x: x[0], -1, "x1", [0])]),  # x1 is reached first
        "x1": (on_x1, [(lambda t, x: x[1], -1, "both", [0, 1])]),
        "both": (on_both, []),
    }
    return "intersection", phases, "plus", np.array([1.0, 2.0, 0.0]), 3.0, np.array([0.0, 0.0, 0.5])


def solve(problem, method, tol):
    """The phases of `problem` one after another; each event is terminal and names the next
    phase and the surfaces (state components) the state is put on exactly."""
    _, phases, phase, x, T, _ = problem
    t, nfev, events = 0.0, 0, 0
    while t < T:
        fun, evs = phases[phase]
        funcs = []
        for g, direction, _, _ in evs:
            e = (lambda g: lambda t, x: g(t, x))(g)
            e.terminal, e.direction = True, direction
            funcs.append(e)
        sol = solve_ivp(fun, (t, T), x, method=method, rtol=tol, atol=tol, events=funcs or None)
        nfev += sol.nfev
        t, x = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:
            break
        fired = next(i for i, te in enumerate(sol.t_events) if len(te))
        t, x = sol.t_events[fired][0], sol.y_events[fired][0].copy()
        _, _, phase, on = evs[fired]
        x[on] = 0.0
        events += 1
    return x, nfev, events


def asmc_counts(exe, name):
    with tempfile.TemporaryDirectory() as d:
        toml = os.path.join(HERE, "..", "scenarios", "compare", name + ".toml")
        subprocess.run([exe, "compare", toml, "--out", d, "--no-figure"], check=True, capture_output=True)
        with open(os.path.join(d, "summary.json")) as f:
            return json.load(f)["filippov"]


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "build", "ci", "apps", "asmc")
    for problem in (quadratic(), intersection()):
        name, exact = problem[0], problem[5]
        for method in ("RK45", "DOP853", "LSODA"):
            for k in (6, 9, 12):
                x, nfev, events = solve(problem, method, 10.0**-k)
                err = float(np.abs(x - exact).max())
                print(f"{name} scipy {method} tol 1e-{k}: {nfev} RHS calls, {events} events, error {err:.1e}")
        if not os.path.exists(exe):
            print(f"(no asmc at {exe})")
            continue
        fil = asmc_counts(exe, name)
        c = fil["counters"]
        x = np.array(fil["x_final"]) if "x_final" in fil else None
        err = f", error {float(np.abs(x - exact).max()):.1e}" if x is not None else ""
        print(f"{name} asmc compare (tol 1e-12): {c['rhs_calls']} RHS calls, {c['steps']} steps{err}")


if __name__ == "__main__":
    main()
