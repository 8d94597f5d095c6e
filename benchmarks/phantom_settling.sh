#!/bin/bash
# Side-by-side timing of Phantom's 3D one-fluid dust settling (ten grain sizes, 21 504
# particles, half an orbit at 50 au) and ours on the same disc, alternated in one period, 2
# threads; prints seconds per particle-step of each and, for both, the settling fronts and eps_j
# errors against our references at that time (Phantom's dump read by `multigrain check
# settling`).
#
#   bash benchmarks/phantom_settling.sh PHANTOM_BIN_DIR [ROUNDS] [VARIABLE] [DUST_FLUX]
#
# VARIABLE: our --variable (default theta); DUST_FLUX: our --dust-flux for VARIABLE eps (mean,
# donor or limited; default: the scene's).
# PHANTOM_BIN_DIR holds `phantom` and `phantomsetup` built with SETUP=dustsettle from a source
# tree patched with ../shared/peers/dustsettle_patch.diff (without it ten sizes run as one).
# Ours runs Phantom's grain sizes (the centres of its ten log bins) and dust-to-gas ratios, as
# `check` reads them from Phantom's dump, without the dust-flux limiter (Phantom's default
# ilimitdustflux = F) and with it (our default for the scene).
set -euo pipefail
bin=$(cd "${1:?usage: $0 PHANTOM_BIN_DIR [ROUNDS] [VARIABLE]}" && pwd)
rounds=${2:-2}
variable=${3:-theta}
flux_args=()
[ -n "${4:-}" ] && flux_args=(--dust-flux "$4")
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
setup="$here/../shared/peers/dustsettle-10grains.setup"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
[ -f "$setup" ] || { echo "missing $setup" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
ulimit -s unlimited || true
export OMP_NUM_THREADS=2
cp "$setup" dustsettle.setup
"$bin/phantomsetup" dustsettle < /dev/null > setup.log 2>&1
# Half an orbit at 50 au in Phantom's units (10 au, Msun, G = 1): pi 5^1.5.
half=$(python3 -c "import math; print(math.pi * 5 ** 1.5)")
sed -i "s/^\( *tmax =\).*$/                tmax =  $half    ! end time/;
        s/^\( *dtmax =\).*$/               dtmax =  $half    ! time between dumps/" dustsettle.in
cp dustsettle.in dustsettle.in.orig
cp dustsettle_00000.tmp dustsettle_00000.tmp.orig
report() {  # label json
  python3 - "$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[2]))
s = d["snapshots"][0] if "snapshots" in d else d
fronts = " ".join("%+.3f" % x for x in s["front_rel_error"][-3:])
l1 = " ".join("%.2e" % s["errors"]["eps%d" % j]["L1"] for j in (8, 9, 10))
speed = ", %.3g s per particle-step" % d["seconds_per_particle_step"] if "steps" in d else ""
print("%-22s%s; fronts of the 3 largest %s; eps L1 %s" % (sys.argv[1], speed, fronts, l1))
EOF
}
for ((i = 1; i <= rounds; ++i)); do
  cp dustsettle.in.orig dustsettle.in
  cp dustsettle_00000.tmp.orig dustsettle_00000.tmp
  rm -f dustsettle_00001
  "$bin/phantom" dustsettle.in > phantom.log 2>&1
  wall=$(grep "Total wall time" phantom.log | awk '{print $4}')
  steps=$(grep "Since last dump" phantom.log | tail -1 | awk '{print $5}')
  np=$(grep -m1 -o "npart,npart_total *= *[0-9]*" setup.log | awk '{print $3}')
  python3 -c "print('phantom: %d steps, %.3g s per particle-step' % ($steps, $wall / ($steps * $np)))"
  "$mg" check settling dustsettle_00001 --json check.json > /dev/null
  report "phantom" check.json
  sizes=$(python3 -c "import json; print(json.load(open('check.json'))['snapshots'][0]['params']['sizes'])")
  dtg=$(python3 -c "import json; print(json.load(open('check.json'))['snapshots'][0]['params']['dtg'])")
  rhog0=$(python3 -c "import json; print(json.load(open('check.json'))['snapshots'][0]['params']['rhog0'])")
  # Without the limiter the 5.6 mm grains (Stokes number above 1 from 2.47 H) run only in the
  # unrelaxed column: in the relaxed one the open top has expanded to lower densities, and the
  # first step's dust flux overshoots (the dust-mass guard stops it). So: limiter off on the
  # column as placed, limiter on (the scene's default) on the relaxed one (its default).
  for limit in off on; do
    relax=-1
    [ "$limit" = off ] && relax=0
    "$mg" run settling --dim 3 --n 16 --sizes "$sizes" --dtg "$dtg" --rhog0 "$rhog0" \
      --orbits 0.5 --threads 2 --dust-flux-limit "$limit" --relax "$relax" \
      --variable "$variable" "${flux_args[@]}" --json ours.json \
      2> /dev/null
    report "ours ($variable${4:+ $4}), limiter $limit, relax $relax" ours.json
  done
done
