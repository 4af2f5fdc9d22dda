#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Side by side: the same closed-loop TSS in asmc and in SciPy's solve_ivp.

Model: the TSS of docs/tss-derivation.md (Table 1), boundary-layer SMC (2.4) with
k = L + rho, f and C x2 cancelled, disturbance xi = sin(10 t) per component. Both sides
integrate the continuous closed loop with Dormand-Prince 5(4) at the same tolerances;
a DOP853 run at rtol 1e-13 is the reference for the accuracy of both.

Usage: bench/scipy_tss_side_by_side.py [path/to/asmc]   (default build/release/apps/asmc)
Prints the wall times, their ratio, and the max state error of each against the reference.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

IS, IY, IPI, WZ, MU, R, M, L_TETHER = 5000.0, 3000.0, 2000.0, 2.0, 3.98e14, 2e6, 2000.0, 2000.0
K_ALPHA = MU * M * L_TETHER**2 / R**3
K_BETA = 3.0 * MU * IPI / R**3
C = np.array([1.0, 1.0])
BOUND_L, RHO, PHI = math.sqrt(2.0), 1.0, 0.05
T_END, H, TOL = 10.0, 0.01, 1e-8
X0 = np.array([0.5, 0.3, 0.0, 0.0])

SCENARIO = f"""
name = "tss-side-by-side"
[plant]
type = "tss"
[initial]
x1 = [{X0[0]}, {X0[1]}]
x2 = [{X0[2]}, {X0[3]}]
[disturbance]
type = "sinusoid"
amplitude = 1.0
frequency = 10.0
[controller]
type = "smc_boundary_layer"
c = [{C[0]}, {C[1]}]
x1_target = [0.0, 0.0]
gain = "bound"
rho = {RHO}
phi = {PHI}
[sim]
mode = "continuous"
stepper = "dopri5"
t_end = {T_END}
h = {H}
abs_tol = {TOL}
rel_tol = {TOL}
"""


def drift(x1, x2):
    sa, ca, sb, cb = math.sin(x1[0]), math.cos(x1[0]), math.sin(x1[1]), math.cos(x1[1])
    dI = IS - IY
    J = IY * ca * ca + IS * sa * sa
    Jp = 2.0 * dI * sa * ca
    g12 = WZ * cb * (IS + dI * (ca * ca - sa * sa))
    h0 = (g12 - Jp * x2[1] / 2.0) * x2[1] + sa * ca * (K_ALPHA + WZ * WZ * dI * cb * cb)
    h1 = (Jp * x2[1] - g12) * x2[0] - sb * cb * (K_BETA + WZ * WZ * dI * sa * sa)
    return np.array([-h0 / IS, -h1 / J]), np.array([1.0 / IS, 1.0 / J])


def rhs(t, x):
    x1, x2 = x[:2], x[2:]
    f, g = drift(x1, x2)
    sigma = x2 + C * x1
    v = (BOUND_L + RHO) * np.clip(sigma / PHI, -1.0, 1.0) + f + C * x2
    u = -v / g
    xi = np.sin(10.0 * t) * np.ones(2)
    return np.concatenate([x2, f + g * u + xi])


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else "build/release/apps/asmc"
    grid = np.linspace(0.0, T_END, int(round(T_END / H)) + 1)
    with tempfile.TemporaryDirectory() as d:
        scen = os.path.join(d, "s.toml")
        with open(scen, "w") as f:
            f.write(SCENARIO)
        out = os.path.join(d, "out")
        subprocess.run([exe, "simulate", scen, "--out", out, "--no-figure"], check=True,
                       stdout=subprocess.DEVNULL)
        summary = json.load(open(os.path.join(out, "summary.json")))
        data = np.genfromtxt(os.path.join(out, "trajectory.csv"), delimiter=",", names=True)
    asmc_states = np.stack([data["alpha"], data["beta"], data["dalpha"], data["dbeta"]], axis=1)
    asmc_time = summary["wall_time_s"]

    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, T_END), X0, method="RK45", rtol=TOL, atol=TOL, t_eval=grid)
    scipy_time = time.perf_counter() - start
    ref = solve_ivp(rhs, (0.0, T_END), X0, method="DOP853", rtol=1e-13, atol=1e-13, t_eval=grid)

    err_asmc = np.abs(asmc_states - ref.y.T).max()
    err_scipy = np.abs(sol.y.T - ref.y.T).max()
    diff = np.abs(asmc_states - sol.y.T).max()
    print(f"asmc  : {asmc_time * 1e3:9.2f} ms  steps {summary['steps']:7d}  rhs {summary['rhs_calls']:8d}  max error vs reference {err_asmc:.2e}")
    print(f"scipy : {scipy_time * 1e3:9.2f} ms  rhs {sol.nfev:8d}  max error vs reference {err_scipy:.2e}  (same tolerance {TOL:g})")
    print(f"same tolerance: speed ratio scipy/asmc = {scipy_time / asmc_time:.0f}x   max |asmc - scipy| = {diff:.2e}")
    # Equal accuracy: tighten SciPy's tolerance until its error is no larger than asmc's.
    for tol in (TOL / 10, TOL / 100, TOL / 1000):
        start = time.perf_counter()
        tight = solve_ivp(rhs, (0.0, T_END), X0, method="RK45", rtol=tol, atol=tol, t_eval=grid)
        t_tight = time.perf_counter() - start
        err = np.abs(tight.y.T - ref.y.T).max()
        if err <= err_asmc or tol == TOL / 1000:
            print(f"equal accuracy: scipy tolerance {tol:g}: {t_tight * 1e3:.1f} ms, error {err:.2e}; "
                  f"speed ratio scipy/asmc = {t_tight / asmc_time:.0f}x")
            break


if __name__ == "__main__":
    main()
