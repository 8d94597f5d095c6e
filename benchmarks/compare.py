#!/usr/bin/python3
"""Runs the pass benchmarks and compares them: counts against the committed baseline (the verdict),
time beside it (information), and time between two binaries alternated on this machine (--ab).

  counts  instructions and simulated D1 / last-level data-cache misses per pair of each pass
          (32 KB D1, 8 MB last level), from cachegrind (valgrind) on bench_counts: a 3D lattice of
          22^3 particles, one thread, built portably (-march=x86-64-v3, which valgrind decodes;
          the timed build uses -march=native) in build-counts/. The pass alone is the difference
          between two repetition counts. These travel: the same source gives the same
          instructions on any machine (0.0 % between runs), and the simulated caches are fixed,
          not the host's. A regression: instructions beyond +1 % (COUNT_BAND), or D1 or LL
          misses beyond +5 % (MISS_BAND) and by more than MISS_FLOOR per pair (their layout
          moves them by up to 2 % between runs of unchanged passes, and tiny bases move in
          relative terms by nothing that costs).
  time    x_calibration (ns per pair over the calibration loop's, same process) of the 3D
          passes of bench_solver at 47^3 particles, 1 thread, fastest of repetitions run in a
          random interleaved order with the calibration loop's. Printed beside the committed
          baseline/time.json as information only, never a verdict: on another quiet VM of the
          same kind the unchanged binary read density +14 %, force +38 %, gas step +24 % against
          it; the ratio to a scalar loop does not travel between machines (nor between
          periods of one: benchmarks/README.md).
  --ab    the time verdict: OTHER (a bench_solver binary, or a build directory holding
          bin/bench_solver) and this build's bench_solver run alternately, --runs rounds
          (default 5; ABBA order, so that a drift meets both alike), each round's ratio
          this/OTHER of x_calibration per pass; reported as median and spread (min-max over
          rounds). A regression only when the whole spread is beyond the band (--band, default
          5 %): every round slower by more than it; no verdict from fewer than 3 rounds.

  compare.py                 measure and compare; exit 1 on a count regression (time printed
                             as information)
  compare.py --ab OTHER      also the A/B of time against OTHER; exit 1 on a count regression
                             or an A/B time regression (--skip-counts for the A/B alone)
  compare.py --update        measure and write the baseline (benchmarks/baseline/*.json); the
                             time file, for information, is the median of --runs runs (default 5)
  compare.py --build DIR --counts-build DIR   use other builds (the fault test)
  --confirm N                accepted and ignored: it re-measured a time beyond the band of the
                             time baseline, which no longer gives a verdict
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
# Simulated misses move with the heap's layout: between two baselines of unchanged passes
# (2e0b4f6) D1 misses per pair moved by -2.0 % to +0.2 %, LL by +0.0 % to +0.6 %. A miss
# regression must pass the relative band and add more than the floor per pair.
MISS_BAND = 0.05
MISS_FLOOR = {"d1_misses": 0.02, "ll_misses": 0.005}
# The A/B band: a regression when every round's ratio is beyond it. One binary's interleaved
# runs stayed within -3.8 % and +4.9 % of their median (density, force, gas step; the neighbour
# build +8.9 %: benchmarks/README.md), so a single round's ratio can reach ~9 %; all of --runs
# rounds beyond 5 % is a change.
AB_BAND = 0.05
# Fewer rounds give no verdict: a self A/B of one binary (2 rounds of 1 repetition, load
# average 2.2 beside a build) read the neighbour build 1.22 and 1.35x "slower" than itself.
AB_MIN_ROUNDS = 3
# The band of the old time verdict against baseline/time.json, kept to mark the information
# column (a change beyond it is shown, not flagged).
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


def bench_solver_of(path):
    """A bench_solver binary, given itself or a build directory that holds bin/bench_solver."""
    binary = os.path.join(path, "bin", "bench_solver") if os.path.isdir(path) else path
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        sys.exit(f"compare: no bench_solver at {binary}")
    return os.path.abspath(binary)


def measure_time(binary, repetitions, interleave=True, quiet=False):
    """x_calibration as the fastest repetition's ns/pair over the calibration loop's fastest,
    from the same process (the fastest is the least disturbed by other jobs), the repetitions
    of all of them interleaved in a random order."""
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
    if CALIBRATION not in fastest:
        sys.exit(f"compare: {binary} ran no {CALIBRATION}")
    result = {}
    for ours, theirs in TIME_BENCHMARKS.items():
        if theirs not in fastest:
            print(f"  time   {ours:18s} (not in {binary})", flush=True)
            continue
        result[ours] = {"x_calibration": fastest[theirs] / fastest[CALIBRATION],
                        "ns_per_pair": fastest[theirs]}
        if not quiet:
            print(f"  time   {ours:18s} {result[ours]['x_calibration']:6.3f} x calibration",
                  flush=True)
    return result


def compare_counts(measured, baseline):
    """The verdict: instructions beyond COUNT_BAND, misses beyond MISS_BAND and MISS_FLOOR."""
    bad = []
    print(f"\ncounts (the verdict): per pair, regression beyond +{COUNT_BAND:.0%} in instructions, "
          f"+{MISS_BAND:.0%} and +{MISS_FLOOR['d1_misses']} (D1) / +{MISS_FLOOR['ll_misses']} (LL) "
          f"in misses")
    print(f"  {'pass':18s} {'instructions':>12s} {'now':>9s} {'change':>8s}   "
          f"{'D1 misses':>9s} {'now':>7s} {'change':>8s}   {'LL misses':>9s} {'now':>7s} {'change':>8s}")
    for name, now in measured.items():
        if name not in baseline:
            print(f"  {name:18s} {'(new)':>12s} {now['instructions']:9.1f}")
            continue
        base = baseline[name]
        cells, flags = [], []
        for key, fmt in (("instructions", "12.1f"), ("d1_misses", "9.3f"), ("ll_misses", "9.4f")):
            b, n = base.get(key), now[key]
            if b is None:
                cells.append(f"{'-':>9s} {n:7.3f} {'':>8s}")
                continue
            change = n / b - 1.0 if b > 0 else (0.0 if n == 0 else float("inf"))
            if key == "instructions":
                flag = change > COUNT_BAND
            else:
                flag = change > MISS_BAND and n - b > MISS_FLOOR[key]
            if flag:
                flags.append({"instructions": "counts", "d1_misses": "D1 misses",
                              "ll_misses": "LL misses"}[key])
            now_fmt = "9.1f" if key == "instructions" else "7.3f" if key == "d1_misses" else "7.4f"
            cells.append(f"{b:{fmt}} {n:{now_fmt}} {change:+8.1%}{'!' if flag else ' '}")
        print(f"  {name:18s} " + "  ".join(cells) + ("  REGRESSION" if flags else ""))
        bad += [f"{name} ({f})" for f in flags]
    return bad


def show_time(measured, baseline):
    """Time beside the committed baseline: information, never a verdict."""
    print(f"\ntime against baseline/time.json: information, not a verdict (x_calibration does "
          f"not travel between machines or periods; for a verdict: --ab OTHER_BINARY)")
    print(f"  {'pass':18s} {'baseline':>10s} {'now':>10s} {'change':>8s}")
    for name, now in measured.items():
        if name not in baseline:
            print(f"  {name:18s} {'(new)':>10s} {now['x_calibration']:10.4g}")
            continue
        base = baseline[name]["x_calibration"]
        change = now["x_calibration"] / base - 1.0
        note = f"  (beyond {NOISE_BAND:.0%}: measure with --ab)" if abs(change) > NOISE_BAND else ""
        print(f"  {name:18s} {base:10.4g} {now['x_calibration']:10.4g} {change:+8.1%}{note}")


def ab_time(this, other, rounds, repetitions, interleave, band):
    """Alternated A/B: OTHER (A) and this build (B), ABBA order; per pass the ratios B/A of
    x_calibration of each round. Returns the passes whose every ratio is beyond +band."""
    print(f"\ntime A/B (the time verdict): A = {other}\n                            "
          f"B = {this}\n  {rounds} rounds, ABBA order, fastest of {repetitions} interleaved "
          f"repetitions each", flush=True)
    ratios, ns = {}, {}
    for k in range(rounds):
        order = (("A", other), ("B", this)) if k % 2 == 0 else (("B", this), ("A", other))
        got = {}
        for label, binary in order:
            got[label] = measure_time(binary, repetitions, interleave, quiet=True)
        line = []
        for name in TIME_BENCHMARKS:
            if name in got["A"] and name in got["B"]:
                r = got["B"][name]["x_calibration"] / got["A"][name]["x_calibration"]
                ratios.setdefault(name, []).append(r)
                ns.setdefault(name, []).append((got["A"][name]["ns_per_pair"],
                                                got["B"][name]["ns_per_pair"]))
                line.append(f"{name} {r:.3f}")
        print(f"  round {k + 1} ({order[0][0]}{order[1][0]}): B/A " + ", ".join(line), flush=True)
    bad = []
    print(f"\n  {'pass':18s} {'B/A median':>10s} {'min-max':>13s} {'A ns/pair':>13s} "
          f"{'B ns/pair':>13s}  verdict (band {band:.0%})")
    for name, rs in ratios.items():
        lo, hi, med = min(rs), max(rs), statistics.median(rs)
        a_ns = [a for a, _ in ns[name]]
        b_ns = [b for _, b in ns[name]]
        if len(rs) < AB_MIN_ROUNDS:
            verdict = f"no verdict: {len(rs)} rounds, fewer than {AB_MIN_ROUNDS}"
        elif lo > 1 + band:
            verdict = "REGRESSION (every round beyond the band)"
            bad.append(f"{name} (time)")
        elif hi < 1 - band:
            verdict = "faster (every round beyond the band)"
        elif lo >= 1 - band and hi <= 1 + band:
            verdict = "within the band"
        else:
            verdict = "no verdict: the spread crosses the band (more --runs, a quieter period)"
        print(f"  {name:18s} {med:10.3f} {lo:6.3f}-{hi:6.3f} {min(a_ns):6.2f}-{max(a_ns):6.2f} "
              f"{min(b_ns):6.2f}-{max(b_ns):6.2f}  {verdict}")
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
                    help="timed runs; the median of their ratios is shown (default 1, 5 with "
                    "--update); with --ab the rounds of the A/B (default 5)")
    ap.add_argument("--confirm", type=int, default=2,
                    help="accepted for old command lines and ignored: the time baseline no "
                    "longer gives a verdict, so there is nothing to confirm")
    ap.add_argument("--ab", metavar="OTHER_BINARY",
                    help="the time verdict: alternate OTHER_BINARY (bench_solver, or a build "
                    "directory) with this build's, --runs rounds")
    ap.add_argument("--band", type=float, default=AB_BAND,
                    help=f"the A/B band (default {AB_BAND}): a regression when every round's "
                    "ratio is beyond 1 + band")
    ap.add_argument("--skip-time", action="store_true")
    ap.add_argument("--skip-counts", action="store_true")
    args = ap.parse_args()
    runs = args.runs or (5 if args.update or args.ab else 1)
    if runs < 1 or args.repetitions < 1 or args.confirm < 0 or not 0 < args.band < 1:
        sys.exit("compare: --runs and --repetitions must be at least 1, --confirm at least 0, "
                 "--band in (0, 1)")
    if args.ab and (args.update or args.skip_time):
        sys.exit("compare: --ab measures time; not with --update or --skip-time")
    this = bench_solver_of(args.build) if not args.skip_time else None
    other = bench_solver_of(args.ab) if args.ab else None
    measured = {}
    if not args.skip_counts:
        print("counts (cachegrind, portable build):", flush=True)
        measured["counts"] = measure_counts(build_counts(args.counts_build))
    if not args.skip_time and not args.ab:
        print("time (bench_solver, this machine, same process as the calibration loop):", flush=True)
        each = [measure_time(this, args.repetitions, not args.sequential) for _ in range(runs)]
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
        bad += compare_counts(measured["counts"], baseline)
    if "time" in measured:
        path = os.path.join(args.baseline, "time.json")
        show_time(measured["time"], json.load(open(path)) if os.path.exists(path) else {})
    if args.ab:
        bad += ab_time(this, other, runs, args.repetitions, not args.sequential, args.band)
    if bad:
        print("\nREGRESSION: " + ", ".join(bad))
        return 1
    print("\nno regression beyond the bands"
          + ("" if args.ab or args.skip_time else " (time not judged: --ab OTHER_BINARY)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
