#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Figure of bench/tether_bench.cpp: CPU time of one ROS2 step against N, sparse KLU vs dense LU
(CPU time, not wall time: the machines this runs on are shared).

    tether_bench --benchmark_out=tether.json --benchmark_out_format=json
    python3 bench/tether_plot.py tether.json OUTDIR      # writes tether_scale.csv, tether_scale.png

Prints the crossover: the N (interpolated log-log between measured N) above which the sparse
step is cheaper than the dense one.
"""
import math
import json
import os
import subprocess
import sys

data = json.load(open(sys.argv[1]))
out = sys.argv[2]
rows = []
for b in data["benchmarks"]:
    if b.get("run_type") == "aggregate":
        continue
    name, n = b["name"].split("/")[:2]
    rows.append((name, int(n), b["cpu_time"], b.get("klu_bytes", 0.0), b.get("states", 0.0)))
rows.sort(key=lambda r: (r[0], r[1]))
csv = os.path.join(out, "tether_scale.csv")
with open(csv, "w") as f:
    f.write("method,segments,us_per_step,klu_bytes,states\n")
    for r in rows:
        f.write("%s,%d,%.6g,%.6g,%.6g\n" % r)
sparse = {r[1]: r[2] for r in rows if r[0] == "sparse_step"}
dense = {r[1]: r[2] for r in rows if r[0] == "dense_step"}
common = sorted(set(sparse) & set(dense))
crossover = None
for a, b in zip(common, common[1:]):
    ra, rb = math.log(dense[a] / sparse[a]), math.log(dense[b] / sparse[b])
    if ra <= 0 < rb:  # dense cheaper at a, sparse cheaper at b
        crossover = math.exp(math.log(a) + (math.log(b) - math.log(a)) * (-ra) / (rb - ra))
if crossover is None and common and dense[common[0]] > sparse[common[0]]:
    print("crossover: sparse is already cheaper at the smallest N = %d (dense / sparse = %.3g)"
          % (common[0], dense[common[0]] / sparse[common[0]]))
elif crossover is not None:
    print("crossover: sparse cheaper than dense above N = %.3g segments" % crossover)
for n in common:
    print("N = %6d: sparse %10.4g us, dense %10.4g us, dense / sparse %.3g"
          % (n, sparse[n], dense[n], dense[n] / sparse[n]))
title = "crossover N = %.2g" % crossover if crossover else "no crossover in the measured range"
script = """set terminal pngcairo size 1000,420 font 'sans,10'
set termoption noenhanced
set output 'tether_scale.png'
set datafile separator ','
set logscale xy
set grid
set key left top
set multiplot layout 1,2 title 'flexible tether: one ROS2 step (RHS, Jacobian, factorization, 2 solves); %s'
set xlabel 'segments N'
set ylabel 'CPU time per step [us]'
plot 'tether_scale.csv' every ::1 using 2:(strcol(1) eq "sparse_step" ? $3 : 1/0) with linespoints lw 1.5 title 'sparse (KLU)', \\
     '' every ::1 using 2:(strcol(1) eq "dense_step" ? $3 : 1/0) with linespoints lw 1.5 title 'dense (Eigen LU)', \\
     '' every ::1 using 2:(strcol(1) eq "sparse_step" ? 2.0*$2 : 1/0) with lines dt 2 title 'slope 1', \\
     '' every ::1 using 2:(strcol(1) eq "dense_step" ? 0.05*$2**3 : 1/0) with lines dt 3 title 'slope 3'
set ylabel 'KLU memory [bytes]'
plot 'tether_scale.csv' every ::1 using 2:(strcol(1) eq "sparse_step" ? $4 : 1/0) with linespoints lw 1.5 title 'KLU bytes', \\
     '' every ::1 using 2:(strcol(1) eq "sparse_step" ? 3000.0*$2 : 1/0) with lines dt 2 title 'slope 1'
unset multiplot
""" % title
subprocess.run(["gnuplot"], input=script.encode(), cwd=out, check=True)
