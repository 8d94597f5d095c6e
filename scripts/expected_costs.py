#!/usr/bin/env python3
"""Writes studies/expected_costs.json, the baseline of each study run's cost that
the progress estimate uses where the cache has no measurement of its own, from the results
of `multigrain report` or `verify --json` (the later file wins for a run in several).

Usage: expected_costs.py OUT.json "HOW MEASURED" RESULTS.json [RESULTS.json ...]
  HOW MEASURED: the machine, date and mode, e.g. "2026-12-25, 2-core VM, report default (2 runs
  at once, 1 thread each)"."""
import json
import os
import sys
import tempfile


def run_name(study, run):
    labels = " ".join(f"{k}={v}" for k, v in sorted(run["labels"].items()))
    return study["name"] + (" " + labels if labels else "")


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    out, how, inputs = argv[1], argv[2], argv[3:]
    runs = {}
    for path in inputs:
        with open(path) as f:
            results = json.load(f)
        for study in results["studies"]:
            for run in study["runs"]:
                s = run["summary"]
                if "failed" not in s and not run.get("from_cache") and "wall_seconds" in s:
                    runs[run_name(study, run)] = round(s["wall_seconds"], 3)
    text = json.dumps({"measured": how, "runs": dict(sorted(runs.items()))}, indent=1) + "\n"
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(out)) or ".", prefix=".tmp-")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    print(f"{out}: {len(runs)} runs")


if __name__ == "__main__":
    main(sys.argv)
