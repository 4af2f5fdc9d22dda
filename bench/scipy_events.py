#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The belt stick-slip problem of bench/filippov_bench.cpp, solved the way a SciPy user
would: solve_ivp with event functions and hand-written mode logic (slip phases with the
one-sided field, stick phases with the Filippov field (2.31)). Prints RHS calls, wall time
and final-state error per tolerance, and, if the asmc benchmark binary is given (or found
at build/bench/bench/filippov_bench), the ratio SciPy / asmc of RHS calls and time.

    /usr/bin/python3 bench/scipy_events.py   (Debian python3-scipy) [path/to/filippov_bench]
"""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

K, MU, VB = 1.0, 1.0, 0.5
T = math.pi / 6 + math.sqrt(3.0) + math.pi
EXACT = np.array([1.0, -0.5])


def f_side(side):
    u = MU if side < 0 else -MU  # u = -mu sign(v - vb)
    return lambda t, x: np.array([x[1], -K * x[0] + u])


def f_slide(t, x):
    f1, f2 = f_side(-1)(t, x), f_side(+1)(t, x)
    w = f1[1] / (f1[1] - f2[1])  # (2.31) with grad h = (0, 1)
    return (1 - w) * f1 + w * f2


def solve(tol):
    t, x, mode = 0.0, np.zeros(2), -1  # -1: v < vb, +1: v > vb, 0: sliding
    nfev = 0
    while t < T:
        if mode == 0:
            fun = f_slide

            def exit_lo(t, x):  # weight (mu - k x)/(2 mu) reaches 0
                return (MU - K * x[0]) / (2 * MU)

            def exit_hi(t, x):
                return 1 - (MU - K * x[0]) / (2 * MU)

            events = [exit_lo, exit_hi]
        else:
            fun = f_side(mode)

            def hit(t, x):
                return x[1] - VB

            events = [hit]
        for e in events:
            e.terminal = True
            e.direction = -1 if mode == 0 else (1 if mode < 0 else -1)
        sol = solve_ivp(fun, (t, T), x, method="RK45", rtol=tol, atol=tol, events=events)
        nfev += sol.nfev
        t, x = sol.t[-1], sol.y[:, -1]
        if sol.status != 1:
            break
        if mode == 0:
            mode = -1 if len(sol.t_events[0]) else +1
        else:
            s1, s2 = f_side(-1)(t, x)[1], f_side(+1)(t, x)[1]  # (2.29)
            mode = 0 if (s1 > 0 and s2 < 0) else -mode
            if mode == 0:
                x = np.array([x[0], VB])
    return x, nfev


def main():
    rows = []
    for k in (6, 9, 12):
        tol = 10.0 ** -k
        reps, t0 = 0, time.process_time()
        while True:
            x, nfev = solve(tol)
            reps += 1
            if time.process_time() - t0 > 0.5:
                break
        wall = (time.process_time() - t0) / reps
        err = float(np.linalg.norm(x - EXACT))
        rows.append((k, nfev, wall, err))
        print(f"scipy solve_ivp RK45+events tol 1e-{k}: {nfev} RHS calls, {wall*1e6:.0f} us, error {err:.2e}")
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "build", "bench",
                                                             "bench", "filippov_bench")
    if not os.path.exists(exe):
        print(f"(no asmc benchmark at {exe}: build it with cmake --preset bench to print the ratios)")
        return
    out = subprocess.run([exe, "--benchmark_filter=BM_event_driven", "--benchmark_format=json"], check=True,
                         capture_output=True, text=True).stdout
    asmc = {int(b["name"].split("/")[1]): b for b in json.loads(out)["benchmarks"]}
    for k, nfev, wall, err in rows:
        if k not in asmc:
            continue
        b = asmc[k]
        us = b["cpu_time"] if b["time_unit"] == "us" else b["cpu_time"] / 1e3
        print(f"tol 1e-{k}: asmc {int(b['rhs_calls'])} RHS calls, {us:.0f} us, error {b['error']:.2e}; "
              f"ratio scipy/asmc: RHS calls {nfev / b['rhs_calls']:.2f}, time {wall * 1e6 / us:.1f}")


if __name__ == "__main__":
    main()
