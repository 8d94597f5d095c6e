#!/usr/bin/env python3
"""Corrupted snapshot files through the entry points that read them: `check` on our snapshot,
our checkpoint and Phantom's HDF5 conversion, and `run --restart` on our checkpoint. Each file
has 1 to 8 random bits flipped (a fixed seed: the same files every run). Every run must end
with exit 0, 1 or 2 (a clear refusal or a result), never a signal, and print only UTF-8 text.
Usage: corrupt_files_test.py path/to/multigrain FIXTURE_DIR [FLIPS]"""
import os
import random
import shutil
import subprocess
import sys
import tempfile

mg, fixtures = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
flips = int(sys.argv[3]) if len(sys.argv) > 3 else 100
work = tempfile.mkdtemp()


def run(args):
    return subprocess.run([mg] + args, capture_output=True, timeout=120, cwd=work)


# Our own files: a snapshot and a checkpoint of a short run.
checkpoint, snapshot = os.path.join(work, "ck.h5"), os.path.join(work, "snap.h5")
run(["run", "soundwave", "--dim", "1", "--n", "32", "--tmax", "100", "--max-steps", "150",
     "--checkpoint", checkpoint, "--checkpoint-every", "100", "--out", snapshot,
     "--json", "/dev/null"])
sources = {
    "checkpoint": (checkpoint, [["check", "soundwave", "{f}", "--dim", "1", "--n", "32"],
                                ["run", "soundwave", "--restart", "{f}", "--tmax", "100.5",
                                 "--json", "/dev/null", "--out", "restarted.h5"]]),
    "snapshot": (snapshot, [["check", "soundwave", "{f}", "--dim", "1", "--n", "32"]]),
    "phantom-h5": (os.path.join(fixtures, "dustywave_K1000_00001.h5"),
                   [["check", "dustywave", "{f}", "--K", "1000"]]),
}
findings, outcomes = [], {}
rng = random.Random(20261224)
for name, (source, commands) in sources.items():
    data = open(source, "rb").read()
    for i in range(flips):
        damaged = bytearray(data)
        for _ in range(rng.choice([1, 1, 2, 4, 8])):
            position = rng.randrange(len(damaged))
            damaged[position] ^= 1 << rng.randrange(8)
        path = os.path.join(work, f"{name}-{i}.h5")
        open(path, "wb").write(damaged)
        for command in commands:
            result = run([a.replace("{f}", path) for a in command])
            outcomes[result.returncode] = outcomes.get(result.returncode, 0) + 1
            try:
                (result.stderr + result.stdout).decode("utf-8")
            except UnicodeDecodeError:
                findings.append(f"{name} flip {i}, {command[0]}: message is not UTF-8")
            if result.returncode not in (0, 1, 2):
                findings.append(f"{name} flip {i}, {command[0]}: exit {result.returncode}")
        os.remove(path)
print(f"corrupt files: {sum(outcomes.values())} runs on {flips} files per source; exits "
      + ", ".join(f"{code}: {count}" for code, count in sorted(outcomes.items())))
for f in findings[:20]:
    print("FAIL:", f)
shutil.rmtree(work)
sys.exit(1 if findings else 0)
