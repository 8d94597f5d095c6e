#!/usr/bin/python3
"""Runs the pass benchmarks and compares them with the committed baseline.

Two measures, the deterministic one first:
  counts  instructions and simulated D1 / last-level data-cache misses per pair of each pass
          (32 KB D1, 8 MB last level), from cachegrind (valgrind) on bench_counts: a 3D lattice of 22^3 particles, one
          thread, built portably (-march=x86-64-v3, which valgrind decodes; the timed build
          uses -march=native) in build-counts/. The pass alone is the difference between two
          repetition counts. Noise cannot move it: the band is 1 %.
  time    x_calibration (ns per pair over the calibration loop's, same process) of the 3D
          passes of bench_solver at 47^3 particles, 1 thread, fastest of repetitions run in a
          random interleaved order with the calibration loop's, so that a load that comes and
          goes meets both alike (run in sequence, each benchmark's repetitions together, a
          passing load moved the ratios of one binary by up to 29 %, interleaved by 7-12 %:
          benchmarks/README.md); the band (NOISE_BAND) covers what repeat runs moved it.

  compare.py                 measure and compare; exit 1 on a regression beyond the band (a time
                             beyond it is measured again, up to --confirm times, and must stay
                             beyond it in the fastest of those runs)
  compare.py --update        measure and write the baseline (benchmarks/baseline/*.json); the
                             time baseline is the median of --runs runs (default 5 here)
  compare.py --build DIR --counts-build DIR   use other builds (the fault test)
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
COUNT_PASSES = {  # pass: (repetitions low, high)
    "neighbours": (1, 3),
    "density": (1, 3),
    "force": (1, 3),
    "gas-step": (1, 2),
    "onefluid-step-1": (1, 2),
    "onefluid-step-10": (1, 2),
    "twofluid-step": (1, 2),
}
TIME_BENCHMARKS = {  # our name: Google Benchmark name
    "neighbours": "BM_Neighbours<3>/47/1/real_time",
    "density": "BM_Density<3>/47/1/real_time",
    "force": "BM_Force<3>/47/1/real_time",
    "gas-step": "BM_GasStep<3>/47/1/real_time",
}
CALIBRATION = "BM_Calibration/real_time"
COUNT_BAND = 0.01
# Measured: 10 interleaved runs in 20 minutes, one of them beside another job, stayed within
# -3.8 % and +4.9 % of their median for density, force and the gas step, +8.9 % for the
# neighbour build (benchmarks/README.md).
NOISE_BAND = 0.10


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def build_counts(counts_build):
    if not os.path.exists(os.path.join(counts_build, "build.ninja")):
        run(["cmake", "-S", ROOT, "-B", counts_build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
             "-DMULTIGRAIN_NATIVE=OFF", "-DCMAKE_CXX_FLAGS=-march=x86-64-v3"])
    run(["cmake", "--build", counts_build, "--target", "bench_counts"])
    return os.path.join(counts_build, "bin", "bench_counts")


def cachegrind(binary, pass_name, repetitions):
    # Fixed simulated caches (32 KB L1s, an 8 MB last level), not the host's: the same
    # numbers on every machine.
    out = run(["valgrind", "--tool=cachegrind", "--cache-sim=yes", "--cachegrind-out-file=/dev/null",
               "--I1=32768,8,64", "--D1=32768,8,64", "--LL=8388608,16,64",
               binary, pass_name, str(repetitions)])
    numbers = {}
    for key, pattern in (("instructions", r"I\s+refs:\s+([\d,]+)"),
                         ("d1_misses", r"D1\s+misses:\s+([\d,]+)"),
                         ("ll_misses", r"LLd misses:\s+([\d,]+)")):
        m = re.search(pattern, out.stderr)
        if not m:
            sys.exit(f"compare: no cachegrind summary for {pass_name}:\n{out.stderr[-2000:]}")
        numbers[key] = int(m.group(1).replace(",", ""))
    numbers["pairs"] = json.loads(out.stdout)["pairs"]
    return numbers


def measure_counts(binary):
    result = {}
    for name, (low, high) in COUNT_PASSES.items():
        a, b = cachegrind(binary, name, low), cachegrind(binary, name, high)
        per = (high - low) * a["pairs"]
        result[name] = {k: (b[k] - a[k]) / per for k in ("instructions", "d1_misses", "ll_misses")}
        result[name]["pairs"] = a["pairs"]
        print(f"  counts {name:18s} {result[name]['instructions']:9.1f} instructions/pair", flush=True)
    return result


def measure_time(build, repetitions, interleave=True):
    """x_calibration as the fastest repetition's ns/pair over the calibration loop's fastest,
    from the same process (the fastest is the least disturbed by other jobs), the repetitions
    of all of them interleaved in a random order."""
    binary = os.path.join(build, "bin", "bench_solver")
    names = "|".join(re.escape(n) for n in list(TIME_BENCHMARKS.values()) + [CALIBRATION])
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        run([binary, f"--benchmark_filter=^({names})$", f"--benchmark_repetitions={repetitions}",
             f"--benchmark_out={f.name}", "--benchmark_out_format=json"]
            + (["--benchmark_enable_random_interleaving=true"] if interleave else []))
        data = json.load(open(f.name))
    fastest = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "iteration":
            name = b["run_name"]
            fastest[name] = min(fastest.get(name, float("inf")), b["ns_per_pair"])
    result = {}
    for ours, theirs in TIME_BENCHMARKS.items():
        result[ours] = {"x_calibration": fastest[theirs] / fastest[CALIBRATION],
                        "ns_per_pair": fastest[theirs]}
        print(f"  time   {ours:18s} {result[ours]['x_calibration']:6.3f} x calibration", flush=True)
    return result


def compare(kind, measured, baseline, key, band):
    bad = []
    print(f"\n{kind}: {key}, regression beyond +{band:.0%}")
    print(f"  {'pass':18s} {'baseline':>12s} {'now':>12s} {'change':>8s}")
    for name, now in measured.items():
        if name not in baseline:
            print(f"  {name:18s} {'(new)':>12s} {now[key]:12.4g}")
            continue
        base = baseline[name][key]
        change = now[key] / base - 1.0
        flag = change > band
        print(f"  {name:18s} {base:12.4g} {now[key]:12.4g} {change:+8.1%}{'  REGRESSION' if flag else ''}")
        if flag:
            bad.append(f"{name} ({kind})")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--update", action="store_true", help="write the baseline instead of comparing")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="the timed (release) build")
    ap.add_argument("--counts-build", default=os.path.join(ROOT, "build-counts"))
    ap.add_argument("--baseline", default=os.path.join(HERE, "baseline"))
    ap.add_argument("--repetitions", type=int, default=7, help="timed repetitions (the fastest counts)")
    ap.add_argument("--sequential", action="store_true",
                    help="run each benchmark's repetitions together (Google Benchmark's default), "
                    "not interleaved: only to measure what interleaving buys")
    ap.add_argument("--runs", type=int, default=0,
                    help="timed runs; the median of their ratios counts (default 1, 5 with --update)")
    ap.add_argument("--confirm", type=int, default=2,
                    help="timed runs again, at most, to confirm a time beyond the band (default 2)")
    ap.add_argument("--skip-time", action="store_true")
    ap.add_argument("--skip-counts", action="store_true")
    args = ap.parse_args()
    measured = {}
    if not args.skip_counts:
        print("counts (cachegrind, portable build):", flush=True)
        measured["counts"] = measure_counts(build_counts(args.counts_build))
    if not args.skip_time:
        print("time (bench_solver, this machine, same process as the calibration loop):", flush=True)
        runs = args.runs or (5 if args.update else 1)
        if runs < 1 or args.repetitions < 1 or args.confirm < 0:
            sys.exit("compare: --runs and --repetitions must be at least 1, --confirm at least 0")
        each = [measure_time(args.build, args.repetitions, not args.sequential) for _ in range(runs)]
        measured["time"] = {
            name: {key: statistics.median(r[name][key] for r in each) for key in each[0][name]}
            for name in each[0]}
        if runs > 1:
            for name, value in measured["time"].items():
                print(f"  median {name:18s} {value['x_calibration']:6.3f} x calibration "
                      f"({runs} runs)", flush=True)
    if args.update:
        os.makedirs(args.baseline, exist_ok=True)
        for kind, values in measured.items():
            path = os.path.join(args.baseline, f"{kind}.json")
            with open(path + ".tmp", "w") as f:
                json.dump(values, f, indent=2, sort_keys=True)
                f.write("\n")
            os.replace(path + ".tmp", path)
            print(f"wrote {path}")
        return 0
    bad = []
    if "counts" in measured:
        baseline = json.load(open(os.path.join(args.baseline, "counts.json")))
        bad += compare("counts", measured["counts"], baseline, "instructions", COUNT_BAND)
    if "time" in measured:
        baseline = json.load(open(os.path.join(args.baseline, "time.json")))

        def beyond_band():
            return [name for name, now in measured["time"].items() if name in baseline and
                    now["x_calibration"] / baseline[name]["x_calibration"] - 1 > NOISE_BAND]

        # A load that lasts through most of a run moves it past the band (one binary read 0.95 and
        # 1.23 x for the gas step in consecutive runs); a regression stays in every run. So a time
        # beyond the band is measured again, up to --confirm times, keeping each benchmark's
        # fastest run.
        for attempt in range(args.confirm):
            slow = beyond_band()
            if not slow:
                break
            print(f"\ntime: {', '.join(slow)} beyond the band; measuring again to confirm "
                  f"({attempt + 1}/{args.confirm}), keeping each benchmark's fastest run", flush=True)
            again = measure_time(args.build, args.repetitions, not args.sequential)
            for name, value in again.items():
                if value["x_calibration"] < measured["time"][name]["x_calibration"]:
                    measured["time"][name] = value
        bad += compare("time", measured["time"], baseline, "x_calibration", NOISE_BAND)
    if bad:
        print("\nREGRESSION: " + ", ".join(bad))
        return 1
    print("\nno regression beyond the bands")
    return 0


if __name__ == "__main__":
    sys.exit(main())
