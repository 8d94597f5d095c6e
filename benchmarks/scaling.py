#!/usr/bin/python3
"""Scaling of the 3D passes with particle count: time per call against N = 10^3 ... 10^6
(10, 22, 47 and 100 per side), 1 and 2 threads, from bench_solver (fastest of repetitions).
Fits the exponent alpha of time = c N^alpha by least squares in log-log (target 1.0 +- 0.1:
the neighbour search and the pair loops are O(N)) and gives the two-thread speed-up per N.
Writes the data as CSV (for plots) and prints the table.

  scaling.py [--build build] [--out build/scaling.csv] [--repetitions 3]
"""
import argparse
import csv
import datetime
import json
import math
import os
import platform
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PASSES = {"neighbours": "BM_Neighbours<3>", "density": "BM_Density<3>", "force": "BM_Force<3>",
          "gas step": "BM_GasStep<3>"}
SIDES = (10, 22, 47, 100)


def fit(ns, ts):
    xs, ys = [math.log(n) for n in ns], [math.log(t) for t in ts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    alpha = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    residual = sum((y - my - alpha * (x - mx)) ** 2 for x, y in zip(xs, ys))
    stderr = math.sqrt(residual / (len(xs) - 2) / sxx) if len(xs) > 2 else 0.0
    return alpha, stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "scaling.csv"))
    ap.add_argument("--repetitions", type=int, default=3)
    args = ap.parse_args()
    names = "|".join(f"{b}/{s}/{t}/real_time" for b in PASSES.values() for s in SIDES for t in (1, 2))
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([os.path.join(args.build, "bin", "bench_solver"),
                        f"--benchmark_filter=^({names})$",
                        f"--benchmark_repetitions={args.repetitions}", f"--benchmark_out={f.name}",
                        "--benchmark_out_format=json"], check=True, capture_output=True)
        data = json.load(open(f.name))
    fastest = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "iteration":
            key = b["run_name"]
            ms = b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            if key not in fastest or ms < fastest[key][0]:
                fastest[key] = (ms, b["particles"])
    rows = []
    print(f"{'pass':12s} {'threads':>7s} " + " ".join(f"{'N=' + str(s ** 3):>12s}" for s in SIDES)
          + f" {'alpha':>14s}")
    for name, bench in PASSES.items():
        for threads in (1, 2):
            ns, ts = [], []
            for side in SIDES:
                ms, n = fastest[f"{bench}/{side}/{threads}/real_time"]
                ns.append(n)
                ts.append(ms)
                one = fastest[f"{bench}/{side}/1/real_time"][0]
                rows.append({"pass": name, "threads": threads, "particles": int(n), "ms_per_call": ms,
                             "ns_per_particle": ms * 1e6 / n, "speedup_vs_1_thread": one / ms})
            alpha, err = fit(ns, ts)
            print(f"{name:12s} {threads:7d} " + " ".join(f"{t * 1e6 / n:9.1f} ns" for n, t in zip(ns, ts))
                  + f" {alpha:8.3f} ± {err:.3f}")
            rows.append({"pass": name, "threads": threads, "particles": 0, "ms_per_call": 0,
                         "ns_per_particle": 0, "speedup_vs_1_thread": 0, "alpha": alpha,
                         "alpha_stderr": err})
    print("\ntwo-thread speed-up: " + "; ".join(
        f"{r['pass']} N={r['particles']}: {r['speedup_vs_1_thread']:.2f}" for r in rows
        if r["threads"] == 2 and r["particles"] > 0))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    # When and where: the report shows a committed file as a baseline of that date and machine.
    measured = f"{datetime.date.today().isoformat()}, {os.cpu_count()}-core {platform.node()}"
    for r in rows:
        r["measured"] = measured
    fields = ["pass", "threads", "particles", "ms_per_call", "ns_per_particle", "speedup_vs_1_thread",
              "alpha", "alpha_stderr", "measured"]
    with open(args.out + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    os.replace(args.out + ".tmp", args.out)
    print(f"wrote {args.out} (rows with particles = 0 carry the fitted exponent)")


if __name__ == "__main__":
    main()
