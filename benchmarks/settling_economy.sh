#!/bin/bash
# The MULTIGRAIN economy on the settling scene: one 10-species 3D run against ten 1-species runs
# in series, each species on its own with its own MRN share of the dust (the same sizes and
# dust-to-gas ratios as the 10-species run), 1 thread. Prints the wall times, the cost per
# particle-step, the economy (ten runs over one) and the marginal cost per species as a fraction
# of the scene's gas step (the step without the dust passes).
#
#   bash benchmarks/settling_economy.sh [N_ACROSS [ARGS...]]  (default 8: 2562 particles, ~3.5 min)
#
# ARGS: more options for every run, e.g. --variable eps --dust-flux limited.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
n=${1:-8}
shift || true
extra=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
run() {  # json, extra arguments...
  local json=$1
  shift
  "$mg" run settling --dim 3 --n "$n" --threads 1 --outputs 0 --json "$json" "${extra[@]}" "$@" \
    2> /dev/null
}
run "$work/ten.json"
# The 10-species run's own sizes (µm) and dust-to-gas ratios, one species at a time.
python3 - "$work/ten.json" > "$work/species" <<'EOF'
import json, sys
p = json.load(open(sys.argv[1]))["params"]
smin, smax, ns = float(p["smin"]), float(p["smax"]), int(p["species"])
sizes = [smin * (smax / smin) ** (j / (ns - 1)) for j in range(ns)]
weights = [s ** 0.5 for s in sizes]  # MRN: mass per species proportional to s^0.5
total = float(p["dtg"])
for s, w in zip(sizes, weights):
    print(repr(s), repr(total * w / sum(weights)))
EOF
i=0
while read -r size dtg; do
  i=$((i + 1))
  run "$work/one$i.json" --sizes "$size" --dtg "$dtg"
done < "$work/species"
python3 - "$work" "$i" <<'EOF'
import json, sys
work, count = sys.argv[1], int(sys.argv[2])
ten = json.load(open(work + "/ten.json"))
ones = [json.load(open("%s/one%d.json" % (work, k))) for k in range(1, count + 1)]
def per_step(d, passes=None):
    ps = d["pass_seconds"]
    t = d["wall_seconds"] if passes is None else sum(ps.get(p, 0.0) for p in passes)
    return t / (d["steps"] * d["particles"])
dust = ("dust", "dust_state")
wall_ones = sum(d["wall_seconds"] for d in ones)
one_step = sum(per_step(d) for d in ones) / count
gas_step = sum(per_step(d) - per_step(d, dust) for d in ones) / count
marginal = (per_step(ten, dust) - sum(per_step(d, dust) for d in ones) / count) / (count - 1)
print("one %d-species run: %.2f s, %d steps, %.3e s per particle-step"
      % (count, ten["wall_seconds"], ten["steps"], per_step(ten)))
print("%d 1-species runs:  %.2f s, %.3e s per particle-step (mean)" % (count, wall_ones, one_step))
print("economy: %.2fx in wall time, %.2fx per step" % (wall_ones / ten["wall_seconds"],
                                                       count * one_step / per_step(ten)))
print("marginal cost per species: %.3e s per particle-step, %.3f of the gas step (%.3e)"
      % (marginal, marginal / gas_step, gas_step))
EOF
