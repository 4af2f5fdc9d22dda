#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Side by side: the same closed-loop TSS in asmc and in SciPy's solve_ivp.

Model: the TSS of docs/tss-derivation.md (Table 1), boundary-layer SMC (2.4) with
k = L + rho, f and C x2 cancelled, disturbance xi = sin(10 t) per component, 10 s, the
continuous closed loop. A DOP853 run at rtol = atol = 1e-13 is the reference.

asmc runs each of ASMC_VARIANTS (Dormand-Prince 5(4) with steps cut at the record grid, the
default; Dormand-Prince with `dense_output = true`; Runge-Kutta-Fehlberg 7(8)) at each
tolerance of ASMC_TOLS. SciPy runs each of its best
methods (RK45, DOP853, LSODA), each with two right-hand sides (numpy arrays, as a SciPy user
writes it, and plain Python floats, the fastest pure-Python form), over a ladder of
tolerances; for each asmc run the script picks, per method, SciPy's cheapest run whose
final-state error is no larger than asmc's (equal or better accuracy) and prints the ratio
of wall times. SciPy's time is the minimum of REPEATS runs; asmc's is the in-process
`wall_time_s` of summary.json (the whole command, process start-up included, beside it).

Usage: bench/scipy_tss_side_by_side.py [path/to/asmc]   (default build/release/apps/asmc)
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
T_END, H = 10.0, 0.01
ASMC_TOLS = (1e-6, 1e-8, 1e-10)
ASMC_VARIANTS = (("dopri5", False), ("dopri5", True), ("rkf78", False))  # (stepper, dense_output)
SCIPY_TOLS = tuple(10.0**-e for e in range(4, 14))
REPEATS = 3
X0 = np.array([0.5, 0.3, 0.0, 0.0])

def scenario(tol, stepper="dopri5", dense=False):
    return f"""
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
stepper = "{stepper}"
dense_output = {"true" if dense else "false"}
t_end = {T_END}
h = {H}
abs_tol = {tol}
rel_tol = {tol}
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



def drift_float(a, b, da, db):
    sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
    dI = IS - IY
    J = IY * ca * ca + IS * sa * sa
    Jp = 2.0 * dI * sa * ca
    g12 = WZ * cb * (IS + dI * (ca * ca - sa * sa))
    h0 = (g12 - Jp * db / 2.0) * db + sa * ca * (K_ALPHA + WZ * WZ * dI * cb * cb)
    h1 = (Jp * db - g12) * da - sb * cb * (K_BETA + WZ * WZ * dI * sa * sa)
    return -h0 / IS, -h1 / J, 1.0 / IS, 1.0 / J


def rhs_float(t, x):
    a, b, da, db = x
    f0, f1, g0, g1 = drift_float(a, b, da, db)
    k = BOUND_L + RHO
    xi = math.sin(10.0 * t)
    out = [da, db, 0.0, 0.0]
    for i, (fi, gi, xi1, xi2) in enumerate(((f0, g0, a, da), (f1, g1, b, db))):
        s = min(1.0, max(-1.0, (xi2 + C[i] * xi1) / PHI))
        u = -(k * s + fi + C[i] * xi2) / gi
        out[2 + i] = fi + gi * u + xi
    return out


def run_asmc(exe, tol, d, stepper, dense):
    tag = f"{stepper}{'-dense' if dense else ''}-{tol:g}"
    scen = os.path.join(d, f"s{tag}.toml")
    with open(scen, "w") as f:
        f.write(scenario(tol, stepper, dense))
    out = os.path.join(d, f"out{tag}")
    start = time.perf_counter()
    subprocess.run([exe, "simulate", scen, "--out", out, "--no-figure"], check=True,
                   stdout=subprocess.DEVNULL)
    whole = time.perf_counter() - start
    summary = json.load(open(os.path.join(out, "summary.json")))
    data = np.genfromtxt(os.path.join(out, "trajectory.csv"), delimiter=",", names=True)
    final = np.array([data["alpha"][-1], data["beta"][-1], data["dalpha"][-1], data["dbeta"][-1]])
    return summary, whole, final


def run_scipy(method, fun, tol):
    best = math.inf
    for _ in range(REPEATS):
        start = time.perf_counter()
        sol = solve_ivp(fun, (0.0, T_END), X0, method=method, rtol=tol, atol=tol)
        best = min(best, time.perf_counter() - start)
    return best, sol


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else "build/release/apps/asmc"
    print("load:", open("/proc/loadavg").read().strip())
    ref = solve_ivp(rhs, (0.0, T_END), X0, method="DOP853", rtol=1e-13, atol=1e-13)
    x_ref = ref.y[:, -1]
    scipy_runs = []  # (method, rhs name, tol, seconds, nfev, final error)
    for method in ("RK45", "DOP853", "LSODA"):
        for name, fun in (("numpy", rhs), ("float", rhs_float)):
            for tol in SCIPY_TOLS:
                seconds, sol = run_scipy(method, fun, tol)
                err = np.abs(sol.y[:, -1] - x_ref).max()
                scipy_runs.append((method, name, tol, seconds, sol.nfev, err))
    print("scipy runs: method rhs tol ms nfev final_error")
    for r in scipy_runs:
        print(f"  {r[0]:6s} {r[1]:5s} {r[2]:7.0e} {r[3] * 1e3:9.2f} {r[4]:8d} {r[5]:.2e}")
    with tempfile.TemporaryDirectory() as d:
        for (stepper, dense), tol in [(v, t) for v in ASMC_VARIANTS for t in ASMC_TOLS]:
            summary, whole, final = run_asmc(exe, tol, d, stepper, dense)
            err = np.abs(final - x_ref).max()
            t_asmc = summary["wall_time_s"]
            label = stepper + (" dense" if dense else "")
            print(f"asmc {label} tol {tol:g}: {t_asmc * 1e3:.3f} ms in process, {whole * 1e3:.1f} ms "
                  f"whole command, rhs {summary['rhs_calls']}, final error {err:.2e}")
            best = None
            for method in ("RK45", "DOP853", "LSODA"):
                ok = [r for r in scipy_runs if r[0] == method and r[5] <= err]
                if not ok:
                    print(f"  {method:6s}: no run as accurate (best {min(r[5] for r in scipy_runs if r[0] == method):.2e})")
                    continue
                r = min(ok, key=lambda r: r[3])
                print(f"  {method:6s}: cheapest as accurate: {r[1]} rhs, tol {r[2]:.0e}, {r[3] * 1e3:.2f} ms, "
                      f"error {r[5]:.2e}: ratio {r[3] / t_asmc:.0f}x (whole command {r[3] / whole:.1f}x)")
                best = r if best is None or r[3] < best[3] else best
            if best:
                print(f"  SciPy's best as accurate: {best[0]} ({best[1]} rhs, tol {best[2]:.0e}): "
                      f"ratio {best[3] / t_asmc:.0f}x in process, {best[3] / whole:.1f}x whole command")


if __name__ == "__main__":
    main()
