#!/bin/bash
# Side-by-side timing of Phantom's 3D two-fluid DUSTYWAVE (explicit drag, 112 steps to t = 0.05)
# and ours on the same case, alternated in one period, 2 threads; prints seconds per
# particle-step of each and our errors at t = 0.5.
#
#   bash benchmarks/phantom_dustywave.sh PHANTOM_BIN_DIR [ROUNDS]
#
# PHANTOM_BIN_DIR holds `phantom` and `phantomsetup` built with SETUP=dustywave (Phantom's
# Makefile: make SYSTEM=gfortran SETUP=dustywave; make SYSTEM=gfortran SETUP=dustywave setup).
# Phantom rewrites its .in to restart from the last dump and deletes the initial dump after
# reading it, so both are restored before every run.
set -euo pipefail
bin=$(cd "${1:?usage: $0 PHANTOM_BIN_DIR [ROUNDS]}" && pwd)
rounds=${2:-2}
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
ulimit -s unlimited || true
export OMP_NUM_THREADS=2
# Phantom's defaults for this setup: 64 particles per wavelength, K = 1000, dust-to-gas 1.
printf '\n\n\n\n\n\n\n\n\n\n' | "$bin/phantomsetup" dustywave > setup1.log 2>&1 || true
"$bin/phantomsetup" dustywave > setup2.log 2>&1
sed -i 's/^\( *tmax =\).*$/               tmax =       0.05    ! end time/;
        s/^\( *dtmax =\).*$/              dtmax =       0.05    ! time between dumps/' dustywave.in
cp dustywave.in dustywave.in.orig
cp dustywave_00000.tmp dustywave_00000.tmp.orig
common="--dim 3 --kernel quintic --hfact 1.0 --eos adiabatic --offset 0"
for ((i = 1; i <= rounds; ++i)); do
  cp dustywave.in.orig dustywave.in
  cp dustywave_00000.tmp.orig dustywave_00000.tmp
  "$bin/phantom" dustywave.in > phantom.log 2>&1
  step=$(grep -E "^ *├─step" phantom.log | tail -1 | awk '{print $3}' | tr -d s)
  steps=$(grep -c "^ t = " phantom.log)
  np=$(grep -m1 -o "np = *[0-9]*" phantom.log | awk '{print $3}')
  python3 -c "print('phantom  explicit: %d steps, %.3g s per particle-step' % ($steps, $step / ($steps * $np)))"
  "$mg" run dustywave $common --drag explicit --tmax 0.05 --json exp.json > /dev/null
  "$mg" run dustywave $common --tmax 0.5 --json imp.json > /dev/null
  for f in exp imp; do
    python3 - "$f.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
n = 2 * d["particles"]
e = d["errors"]
print("ours %-8s: %d steps to t = %g, %.3g s per particle-step; L1 v_g %.3f %%, rho_d %.3f %% of A"
      % (d["params"]["drag"], d["steps"], d["t_end"], d["wall_seconds"] / (d["steps"] * n),
         100 * e["v_g"]["L1"] / 1e-4, 100 * e["rho_d"]["L1"] / 1e-4))
EOF
  done
done
