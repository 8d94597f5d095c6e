#!/usr/bin/env python3
"""Test of phantom_times.py: every record of testdata/phantom_log_lines.txt read as the seconds it
says (s, min and h formats, recorded and constructed lines), and two whole logs' summaries.

  test_phantom_times.py                       our parser (CTest phantom_times_parser)
  test_phantom_times.py --only total --command "awk '{print \\$4}'"
                                              any shell command that reads one line on stdin
                                              and prints its seconds, against the records of
                                              one section (total, timer, since, box)
  ... --expect-wrong                          pass only if that command misreads at least one
                                              record: the negative controls (CTest
                                              phantom_times_catches_*), with the scripts' old
                                              parsers, show that the records catch them
"""
import argparse
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "testdata")
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import phantom_times  # noqa: E402


def records():
    """(section, expected seconds, origin, line) from the data file."""
    out = []
    with open(os.path.join(DATA, "phantom_log_lines.txt"), encoding="utf-8") as f:
        for raw in f:
            raw = raw.rstrip("\n")
            if not raw.strip() or raw.startswith("#"):
                continue
            expected, origin, line = raw.split(" | ", 2)
            if "Total wall time" in line or "WALL TIME" in line:
                section = "total"
            elif "─" in line:
                section = "timer"
            elif "Since last dump" in line:
                section = "since"
            else:
                section = "box"
            out.append((section, float(expected), origin, line))
    return out


def close(a, b):
    return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-9)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--command", help="a shell command to test instead of phantom_times.py")
    ap.add_argument("--only", choices=("total", "timer", "since", "box"),
                    help="only the records of this section")
    ap.add_argument("--expect-wrong", action="store_true",
                    help="succeed only if the parser misreads at least one record")
    args = ap.parse_args()
    failures = 0
    tested = 0
    seen = set()
    for section, expected, origin, line in records():
        if args.only and section != args.only:
            continue
        tested += 1
        seen.add(origin.split()[0])
        try:
            if args.command:
                run = subprocess.run(["bash", "-c", args.command], input=line + "\n",
                                     capture_output=True, text=True, timeout=30)
                got = float(run.stdout.split()[0])
            else:
                got = phantom_times.line_seconds(line)
        except (ValueError, IndexError) as e:
            print(f"FAIL {section:6s} {origin:32s} {line.strip()!r}: no number ({e})")
            failures += 1
            continue
        ok = close(got, expected)
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {section:6s} {origin:32s} expected {expected:10.6g}, "
              f"read {got:10.6g}: {line.strip()}")
    if tested == 0 or (not args.only and seen != {"recorded", "constructed"}):
        print("test_phantom_times: the data file lost its records")
        return 1
    if not args.command and not args.only:
        # Whole logs: a recorded end of a run in the min format, and a constructed run with two
        # dumps (an s table, then a min table), whose steps and step times add up.
        expect = {
            "phantom_dustywave_K1000_end.log": {
                "total_wall_s": 126.0, "steps": 223, "step_wall_s": 126.0, "step_cpu_s": 218.4,
                "dump_wall_s": 126.0, "npart": 6912},
            "phantom_two_dumps_constructed.log": {
                "total_wall_s": 293.8, "steps": 131, "step_wall_s": 94.70 + 196.8,
                "step_cpu_s": 187.90 + 390.6, "dump_wall_s": 95.0 + 197.0, "npart": 21504},
        }
        for name, fields in expect.items():
            with open(os.path.join(DATA, name), encoding="utf-8") as f:
                s = phantom_times.summary(f)
            for key, value in fields.items():
                ok = s[key] is not None and close(s[key], value)
                failures += not ok
                print(f"{'ok  ' if ok else 'FAIL'} summary {name}: {key} expected {value}, "
                      f"read {s[key]}")
        forces = phantom_times.summary(open(os.path.join(DATA, "phantom_two_dumps_constructed.log"),
                                            encoding="utf-8"))["timers"]
        ok = close(forces.get("step/force/local", -1), 76.30 + 2.64 * 60)
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} summary: step/force/local summed over both dumps "
              f"({forces.get('step/force/local')})")
    print(f"test_phantom_times: {failures} failure(s) in {tested} records"
          + (f" with {args.command!r}" if args.command else ""))
    if args.expect_wrong:
        print("test_phantom_times: " + ("the wrong parser is caught, as it should be" if failures
                                        else "NOT CAUGHT: the records let a wrong parser pass"))
        return 0 if failures else 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
