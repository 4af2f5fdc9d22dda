#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Side by side: the singularity map of scenarios/singularity/telescope_xy.toml in asmc and in
numpy (docs/speed.md, "Singularity map against numpy").

numpy computes the same grid: the unit-consistent line matrices W of the telescope hexapod
(rows [n_i, (A_i x n_i) / L], singularity/include/asmc/singularity/plucker.hpp) at every
pose of the X-Y slice, in batches of rows, then det W (numpy.linalg.det), the singular values
(numpy.linalg.svd(W, compute_uv=False)) and, as the second kernel, eigvalsh of W^T W (what
asmc's kernel computes: the extremes of W^T W), single-threaded OpenBLAS. The columns are
those of asmc's map.csv (u, v, det, sigma_min, condition, rank, rate_map_det); the script
checks them against asmc's map.npy (u, v exactly; det and sigma_min to 1e-9 relative).

Kernel: asmc's BM_KernelRow (bench/singularity_bench.cpp: the 400 line matrices of one X row
at Y = 0.1, yaw 0.35) against numpy's det + svd and det + W^T W + eigvalsh on the same 400
matrices and on the whole grid (per pose; W's construction not counted).
Whole command: the wall time of `asmc singularity map ... --threads T` (computation, map.csv,
map.npy, loci, the figure) against numpy's computation of the columns (W included) + np.save
+ np.savetxt of the 7 columns (no loci, no figure).

Usage: bench/numpy_map_side_by_side.py [--build build/bench] [--points 1801] [--threads 1]
           [--repeats 3] [--out DIR]
    (--points 201 for a quick run; a python3 with numpy: the system's /usr/bin/python3)
"""
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads OpenBLAS
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tomllib  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios/singularity/telescope_xy.toml"

# HexapodGeometry::telescope() (model/src/hexapod.cpp), micrometres: base plane z = 0 and
# the platform joints in the platform frame (z = 0).
BASE_UM = [(227600, 653800), (-227600, 653800), (-680000, -129700),
           (-452300, -524000), (452300, -524000), (680000, -129700)]
MOVER_UM = [(472800, 512200), (-472800, 512200), (-680000, 153300),
            (-207200, -665500), (207200, -665500), (680000, 153300)]


def joints(um):
    return np.array([[x * 1e-6, y * 1e-6, 0.0] for x, y in um]).T  # 3 x 6


def rotation_xyz(phi):
    """R of the x-y-z Tait-Bryan angles (hexapod_rotation, model/include/asmc/model/hexapod.hpp)."""
    c1, c2, c3 = np.cos(phi)
    s1, s2, s3 = np.sin(phi)
    return np.array([[c2 * c3, -c2 * s3, s2],
                     [c1 * s3 + s1 * s2 * c3, c1 * c3 - s1 * s2 * s3, -s1 * c2],
                     [s1 * s3 - c1 * s2 * c3, s1 * c3 + c1 * s2 * s3, c1 * c2]])


def read_map_spec(points):
    with open(SCENARIO, "rb") as f:
        sc = tomllib.load(f)
    assert sc["plant"]["geometry"] == "telescope" and sc["plant"]["orientation"] == "tait_bryan_xyz"
    m = sc["singularity"]["map"]
    assert m["axes"] == ["X", "Y"]
    return {"pose": np.array(m["pose"], float), "u": m["u_range"], "v": m["v_range"],
            "points": points, "tol": sc["singularity"].get("rank_tolerance", 1e-9)}


def grid(lo, hi, n):
    # map_coordinate: lower + (upper - lower) * index / (points - 1), in that order
    return lo + (hi - lo) * np.arange(n, dtype=float) / (n - 1)


class Geometry:
    def __init__(self, pose):
        self.A = joints(BASE_UM)
        b = joints(MOVER_UM)
        self.L = float(np.mean(np.linalg.norm(b, axis=0)))  # characteristic_length
        self.RB = rotation_xyz(pose[3:]) @ b  # constant orientation: R b_i once
        self.z = pose[2]
        self.rate_map_det = float(np.cos(pose[4]))  # det E of the x-y-z angles

    def lines(self, x, y):
        """W of the poses (x[k], y[k], z): shape (poses, 6, 6), rows = legs."""
        p = np.stack([x, y, np.full_like(x, self.z)], axis=1)  # poses x 3
        B = p[:, :, None] + self.RB[None, :, :]  # poses x 3 x 6
        A = np.broadcast_to(self.A[None], B.shape)
        d = B - A
        moment = np.cross(A, B, axis=1)  # A x B = A x (B - A)
        norm = np.linalg.norm(d, axis=1)[:, None, :]
        W = np.concatenate([d / norm, moment / norm / self.L], axis=1)  # poses x 6 x 6 (cols)
        return np.ascontiguousarray(W.transpose(0, 2, 1))


def kernel_svd(W):
    return np.linalg.det(W), np.linalg.svd(W, compute_uv=False)


def kernel_eigvalsh(W):
    G = np.matmul(W.transpose(0, 2, 1), W)
    return np.linalg.det(W), np.sqrt(np.maximum(np.linalg.eigvalsh(G), 0))[:, ::-1]


def numpy_map(spec, geo, rows_per_batch=64):
    """The map's 7 columns; seconds spent building W, in det + svd, and in det + eigvalsh."""
    n = spec["points"]
    u, v = grid(*spec["u"], n), grid(*spec["v"], n)
    M = np.empty((n * n, 7))
    t_lines = t_svd = t_eig = 0.0
    for j0 in range(0, n, rows_per_batch):
        j1 = min(n, j0 + rows_per_batch)
        uu = np.tile(u, j1 - j0)
        vv = np.repeat(v[j0:j1], n)
        t0 = time.perf_counter()
        W = geo.lines(uu, vv)
        t1 = time.perf_counter()
        det, s = kernel_svd(W)
        t2 = time.perf_counter()
        kernel_eigvalsh(W)
        t3 = time.perf_counter()
        smin, smax = s[:, -1], s[:, 0]
        with np.errstate(divide="ignore"):
            cond = np.where(smin > 0, smax / smin, np.inf)
        M[j0 * n:j1 * n] = np.column_stack(
            [uu, vv, det, smin, cond, np.where(smin > spec["tol"] * smax, 6.0, 5.0),
             np.full_like(uu, geo.rate_map_det)])
        t_lines += t1 - t0
        t_svd += t2 - t1
        t_eig += t3 - t2
    return M, t_lines, t_svd, t_eig


def bench_row(geo_row, repeats):
    """numpy's two kernels per pose on BM_KernelRow's 400 matrices (best of `repeats`)."""
    x = -0.3 + 0.6 * np.arange(400) / 399.0
    W = geo_row.lines(x, np.full_like(x, 0.1))
    best = {}
    for name, k in (("svd", kernel_svd), ("eigvalsh", kernel_eigvalsh)):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(50):
                k(W)
            times.append((time.perf_counter() - t0) / (50 * 400))
        best[name] = min(times)
    return best


def asmc_kernel_row(bench):
    """BM_KernelRow's seconds per pose."""
    r = subprocess.run([str(bench), "--benchmark_filter=BM_KernelRow$", "--benchmark_format=json",
                        "--benchmark_min_time=0.5"], capture_output=True, text=True, check=True)
    b = json.loads(r.stdout)["benchmarks"][0]
    unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    return b["real_time"] * unit / 400, b.get("qr_share", 0.0), b.get("svd_share", 0.0)


def run_asmc(asmc, n, threads, out):
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    subprocess.run([str(asmc), "singularity", "map", str(SCENARIO), "--threads", str(threads),
                    "--set", f"singularity.map.points=[{n},{n}]", "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def numpy_outputs(M, out, names):
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    np.save(out / "map.npy", M)
    t1 = time.perf_counter()
    np.savetxt(out / "map.csv", M, delimiter=",", fmt="%.17g", comments="",
               header=",".join(names + ["det", "sigma_min", "condition", "rank", "rate_map_det"]))
    return t1 - t0, time.perf_counter() - t1


def compare(M, asmc_npy):
    A = np.load(asmc_npy)
    assert A.shape == M.shape, (A.shape, M.shape)
    assert np.array_equal(A[:, :2], M[:, :2]), "grid coordinates differ"
    rel = lambda c: float(np.max(np.abs(A[:, c] - M[:, c]) / np.maximum(np.abs(M[:, c]), 1e-300)))
    return rel(2), rel(3), int(np.sum(A[:, 5] != M[:, 5]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build/bench"))
    ap.add_argument("--points", type=int, default=1801)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="/tmp/asmc-numpy-map")
    a = ap.parse_args()
    build, out, n = Path(a.build), Path(a.out), a.points
    spec = read_map_spec(n)
    geo = Geometry(spec["pose"])
    print(f"load average {os.getloadavg()[0]:.1f}, numpy {np.__version__}, "
          f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}, grid {n} x {n}")
    asmc_pose, qr_share, svd_share = asmc_kernel_row(build / "bench/singularity_bench")
    row_pose = np.array([0, 0, 0.4036, 0, 0, 0.35])  # BM_KernelRow's pose
    np_row = bench_row(Geometry(row_pose), a.repeats)
    t_asmc = min(run_asmc(build / "apps/asmc", n, a.threads, out / f"asmc{k}")
                 for k in range(a.repeats))
    best = None
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        M, t_lines, t_svd, t_eig = numpy_map(spec, geo)
        t_compute = time.perf_counter() - t0 - t_eig  # the svd columns: eigvalsh timed aside
        t_save, t_txt = numpy_outputs(M, out / "numpy", ["X", "Y"])
        run = (t_compute + t_save + t_txt, t_compute, t_lines, t_svd, t_eig, t_save, t_txt)
        best = run if best is None or run[0] < best[0] else best
    total, t_compute, t_lines, t_svd, t_eig, t_save, t_txt = best
    det_rel, smin_rel, rank_diff = compare(M, out / "asmc0/map.npy")
    summary = json.loads((out / "asmc0/summary.json").read_text())["kernel"]
    poses = n * n
    print(f"same grid: det rel. diff <= {det_rel:.1e}, sigma_min rel. diff <= {smin_rel:.1e}, "
          f"{rank_diff} ranks differ; asmc kernel counters {summary}")
    print(f"kernel, BM_KernelRow's 400 matrices: asmc {asmc_pose * 1e6:.3f} us/pose "
          f"(qr_share {qr_share}, svd_share {svd_share}); numpy det+svd "
          f"{np_row['svd'] * 1e6:.3f} us ({np_row['svd'] / asmc_pose:.1f}x), det+eigvalsh(W^T W) "
          f"{np_row['eigvalsh'] * 1e6:.3f} us ({np_row['eigvalsh'] / asmc_pose:.1f}x)")
    print(f"kernel, whole grid (numpy batched, W built aside: {t_lines / poses * 1e6:.3f} us/pose):"
          f" det+svd {t_svd / poses * 1e6:.3f} us/pose ({t_svd / poses / asmc_pose:.1f}x asmc), "
          f"det+eigvalsh {t_eig / poses * 1e6:.3f} us/pose ({t_eig / poses / asmc_pose:.1f}x)")
    print(f"whole command: asmc --threads {a.threads} {t_asmc:.2f} s (best of {a.repeats}); "
          f"numpy {total:.2f} s = compute {t_compute:.2f} + np.save {t_save:.2f} + "
          f"np.savetxt {t_txt:.2f}: {total / t_asmc:.1f}x "
          f"(compute + np.save only: {(t_compute + t_save) / t_asmc:.1f}x)")
    print(f"load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
