#!/bin/bash
# The four one-fluid dust variables (--variable theta|sqrt-eps-rho|sqrt-dtg|eps) side by side on
# dust diffusion (3D, Phantom's test at its resolution, to t = 10), dust settling (1D, 400
# particles, and 3D, N_ACROSS across, to 15 orbits) and two stress cases (diffusion at eps =
# 0.99, the one-fluid dusty shock at dust-to-gas ratio 99): error, positivity, the largest total
# eps, dust-mass drift and cost. Prints a Markdown table; the runs alternate the variables so
# that a change of machine load spreads over all four.
#
#   bash benchmarks/dust_variables.sh [N_ACROSS] [THREADS] [JSON_DIR]
#
# (defaults 8 and 2; ~8 min on 2 cores). JSON_DIR, if given, keeps every run's JSON summary.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
n=${1:-8}
threads=${2:-2}
if [ -n "${3:-}" ]; then
  work=$3
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
variables="theta sqrt-eps-rho sqrt-dtg eps"
run() {  # case name, variable, scene and arguments...
  local name=$1 variable=$2
  shift 2
  "$mg" run "$@" --variable "$variable" --threads "$threads" --json "$work/$name.$variable.json" \
    > /dev/null 2> "$work/$name.$variable.err" || echo "$name $variable: failed (see stderr)" >&2
}
for v in $variables; do run diffusion3d "$v" diffusion; done
for v in $variables; do run settling1d "$v" settling --dim 1 --n 400; done
for v in $variables; do run settling3d "$v" settling --dim 3 --n "$n"; done
for v in $variables; do run stress-diffusion "$v" diffusion --dim 1 --n 100 --eps 0.99 --tmax 0.1; done
for v in $variables; do run stress-shock "$v" dustyshock --method onefluid --dtg 99 --tmax 0.1; done
/usr/bin/env python3 - "$work" $variables <<'EOF'
import json, os, sys
work, variables = sys.argv[1], sys.argv[2:]

def load(case, v):
    path = os.path.join(work, f"{case}.{v}.json")
    return json.load(open(path)) if os.path.exists(path) else None

def drift(d):
    return max(abs(x) for x in d["conservation"]["dust_mass"])

def fronts(d):
    # The five largest grains' fronts (%, smallest of them first): the smaller grains fall a
    # fraction of a smoothing length in 15 orbits, so their relative front error means little.
    return "/".join(f"{100 * e:+.2f}" for e in d["front_rel_error"][-5:])

def eps_l1(d):
    # The largest L1 of eps_j over species and output times, relative to the species' midplane
    # reference (its initial eps at z = 0 is its share of the dust).
    worst = 0.0
    for out in d.get("outputs", []):
        for k, e in out["errors"].items():
            worst = max(worst, e["L1"])
    return worst

print("| case | quantity | " + " | ".join(variables) + " |")
print("|---|---|" + "---|" * len(variables))
def row(case, label, f):
    cells = []
    for v in variables:
        d = load(case, v)
        cells.append(f(d) if d else "failed")
    print(f"| {case} | {label} | " + " | ".join(cells) + " |")

row("diffusion3d", "L2 over exact eps > 0 (Phantom's norm)", lambda d: f"{d['errors']['eps_support']['L2']:.3e}")
row("diffusion3d", "dust-mass drift", lambda d: f"{drift(d):.1e}")
row("diffusion3d", "steps; s per particle-step", lambda d: f"{d['steps']}; {d['seconds_per_particle_step']:.3g}")
for case in ("settling1d", "settling3d"):
    row(case, "fronts of 17/46/130/360/1000 µm (%)", fronts)
    row(case, "worst L1 of eps_j, 5 outputs", lambda d: f"{eps_l1(d):.3e}")
    row(case, "dust-mass drift (worst species)", lambda d: f"{drift(d):.1e}")
    row(case, "smallest eps_j (end)", lambda d: f"{d['dust_fractions']['min_eps']:.3g}")
    row(case, "steps; s per particle-step", lambda d: f"{d['steps']}; {d['seconds_per_particle_step']:.3g}")
for case in ("stress-diffusion", "stress-shock"):
    row(case, "smallest eps_j; largest total (end)", lambda d: f"{d['dust_fractions']['min_eps']:.3g}; {d['dust_fractions']['max_total']:.6f}")
    row(case, "dust-mass drift", lambda d: f"{drift(d):.1e}")
    row(case, "L1 (eps, or v)", lambda d: f"{d['errors'].get('eps', d['errors'].get('v'))['L1']:.3e}")
EOF
