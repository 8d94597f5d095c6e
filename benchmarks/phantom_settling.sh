#!/bin/bash
# Side-by-side timing of Phantom's 3D one-fluid dust settling (ten grain sizes, 21 504
# particles, half an orbit at 50 au) and ours on the same disc to the same end time, alternated
# in one period, 2 threads. For each run it prints the steps to that time, the seconds spent in
# them (Phantom's step timer; our wall_seconds, both without set-up and start-up) and per
# particle-step, and the settling fronts and eps_j errors against our references at that time
# (Phantom's dump read by `multigrain check settling`); then Phantom over ours both ways.
#
#   bash benchmarks/phantom_settling.sh [--keep DIR] [--like-for-like] PHANTOM_BIN_DIR [ROUNDS]
#        [VARIABLE] [DUST_FLUX]
#
# --like-for-like: ours on Phantom's own column (--column phantom: its close-packed lattice 16
# across a 2 H box, 24 layers deep, stretched in z; gas to the dust top, --zgas 3; quintic
# kernel, hfact 1.0; not relaxed), the same 21 504 particles, with Phantom's variable sqrt(eps/(1
# - eps)) (--variable sqrt-dtg) and no flux limiter, as Phantom runs; then the same column with
# VARIABLE (default eps) and our limiter. Without it, the earlier comparison below.
#
# VARIABLE: our --variable (default theta); DUST_FLUX: our --dust-flux for VARIABLE eps (mean,
# donor or limited; default: the scene's).
# --keep DIR (or KEEP=DIR in the environment): work in DIR (created; must be empty) and leave it:
# Phantom's set-up, logs and dumps of every round (DIR/round<i>/phantom/), our JSON summaries and
# final snapshots (DIR/round<i>/ours-*), so that every number printed can be checked again.
# Without it the work directory is a temporary one, removed at the end.
# PHANTOM_BIN_DIR holds `phantom` and `phantomsetup` built with SETUP=dustsettle from a source
# tree patched with benchmarks/phantom/dustsettle_patch.diff (without it ten sizes run as one;
# benchmarks/phantom/README.md). Phantom's times are read from its log by
# benchmarks/phantom_times.py (every unit it prints).
# Ours runs Phantom's grain sizes (the centres of its ten log bins) and dust-to-gas ratios, as
# `check` reads them from Phantom's dump, without the dust-flux limiter (Phantom's default
# ilimitdustflux = F) and with it (our default for the scene). The set-ups still differ
# (ours: cubic kernel, hfact 1.2, a 0.5 H box 16 across; Phantom's: quintic, hfact 1.0, a
# 2 H x 2.45 H box): per particle-step and to the end time are both printed because they
# differ.
set -euo pipefail
usage="usage: $0 [--keep DIR] [--like-for-like] PHANTOM_BIN_DIR [ROUNDS] [VARIABLE] [DUST_FLUX]"
keep=${KEEP:-}
like=0
while [ $# -gt 0 ]; do
  case $1 in
    --keep) keep=${2:?$usage}; shift 2 ;;
    --like-for-like) like=1; shift ;;
    --keep=*) keep=${1#--keep=}; shift ;;
    -h | --help) echo "$usage"; exit 0 ;;
    --) shift; break ;;
    -*) echo "$usage" >&2; exit 2 ;;
    *) break ;;
  esac
done
bin=$(cd "${1:?$usage}" && pwd)
rounds=${2:-2}
variable=${3:-$([ "$like" = 1 ] && echo eps || echo theta)}
flux_args=()
[ -n "${4:-}" ] && flux_args=(--dust-flux "$4")
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
times="$here/benchmarks/phantom_times.py"
setup="$here/benchmarks/phantom/dustsettle-10grains.setup"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
[ -f "$setup" ] || { echo "missing $setup" >&2; exit 1; }
if [ -n "$keep" ]; then
  mkdir -p "$keep"
  work=$(cd "$keep" && pwd)
  [ -z "$(ls -A "$work")" ] || { echo "--keep $keep: not empty" >&2; exit 1; }
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
cd "$work"
ulimit -s unlimited || true
export OMP_NUM_THREADS=2
# Phantom's output on failure, and where it is kept.
phantom_failed() {  # log
  echo "phantom failed; the end of $1:" >&2
  tail -20 "$1" >&2
  [ -n "$keep" ] && echo "(kept in $work)" >&2
  exit 1
}
cp "$setup" dustsettle.setup
"$bin/phantomsetup" dustsettle < /dev/null > setup.log 2>&1 || phantom_failed "$work/setup.log"
# Half an orbit at 50 au in Phantom's units (10 au, Msun, G = 1): pi 5^1.5.
half=$(python3 -c "import math; print(math.pi * 5 ** 1.5)")
sed -i "s/^\( *tmax =\).*$/                tmax =  $half    ! end time/;
        s/^\( *dtmax =\).*$/               dtmax =  $half    ! time between dumps/" dustsettle.in
report() {  # label json numbers-file [phantom-log phantom_times.py]: the results, printed, and
  # "steps seconds per-particle-step end-time" written to numbers-file
  python3 - "$@" <<'EOF'
import json, math, subprocess, sys
d = json.load(open(sys.argv[2]))
s = d["snapshots"][0] if "snapshots" in d else d
fronts = " ".join("%+.3f" % x for x in s["front_rel_error"][-3:])
l1 = " ".join("%.2e" % s["errors"]["eps%d" % j]["L1"] for j in (8, 9, 10))
if len(sys.argv) > 4:  # Phantom: the dump's time; steps and step time from its log
    t = s["t"]
    log = json.loads(subprocess.run([sys.executable, sys.argv[5], "summary", sys.argv[4]],
                                    check=True, capture_output=True, text=True).stdout)
    steps, seconds, n = log["steps"], log["step_wall_s"], log["npart"]
    extra = ", %.2f s in all (Phantom's total wall time)" % log["total_wall_s"]
else:
    t, steps, seconds, n = d["t_end"], d["steps"], d["wall_seconds"], d["particles"]
    extra = ""
per = seconds / (steps * n)
print("%-36s %d particles, %d steps to %.4f orbits: %.2f s in steps%s, %.3g s per particle-step;"
      "\n%-36s fronts of the 3 largest %s; eps L1 %s"
      % (sys.argv[1], n, steps, t / (2 * math.pi), seconds, extra, per, "", fronts, l1))
with open(sys.argv[3], "w") as f:
    print(steps, seconds, per, repr(t), file=f)
EOF
}
ratios() {  # the numbers-files of Phantom and of ours
  python3 - "$@" <<'EOF'
import sys
p, o = open(sys.argv[1]).read().split(), open(sys.argv[2]).read().split()
# Phantom's dump time and ours agree up to the unit constants (1.7e-5 of an orbit at one orbit)
same = abs(float(p[3]) / float(o[3]) - 1) < 1e-3
print("%-36s Phantom / ours: %.3gx per particle-step, %.3gx to %s"
      % ("", float(p[2]) / float(o[2]), float(p[1]) / float(o[1]),
         "the same end time" if same else
         "their end times, which DIFFER (%g and %g): not a comparison" % (float(p[3]), float(o[3]))))
EOF
}
for ((i = 1; i <= rounds; ++i)); do
  mkdir -p "round$i/phantom"
  cp dustsettle.in dustsettle_00000.tmp "round$i/phantom/"
  (cd "round$i/phantom" && "$bin/phantom" dustsettle.in > phantom.log 2>&1) ||
    phantom_failed "$work/round$i/phantom/phantom.log"
  check="round$i/phantom/check.json"
  "$mg" check settling "round$i/phantom/dustsettle_00001" --json "$check" > /dev/null
  report "phantom (round $i)" "$check" "round$i/phantom/numbers" "round$i/phantom/phantom.log" \
    "$times"
  params=$(python3 -c "import json; p = json.load(open('$check'))['snapshots'][0]['params']; print(p['sizes'], p['dtg'], p['rhog0'])")
  read -r sizes dtg rhog0 <<< "$params"
  if [ "$like" = 1 ]; then
    # Phantom's column and numerics (the first), then our variable and limiter on it.
    phantom_column=(--column phantom --n 16 --Lxy 2 --zgas 3 --kernel quintic --hfact 1
                    --relax 0)
    variants=("phantom-like|${phantom_column[*]} --variable sqrt-dtg --dust-flux-limit off"
              "phantom-column-$variable|${phantom_column[*]} --variable $variable ${flux_args[*]}")
  else
    # Without the limiter the 5.6 mm grains (Stokes number above 1 from 2.47 H) run only in the
    # unrelaxed column: in the relaxed one the open top has expanded to lower densities, and
    # the first step's dust flux overshoots (the dust-mass guard stops it). So: limiter off on
    # the column as placed, limiter on (the scene's default) on the relaxed one (its default).
    variants=("limiter-off|--n 16 --dust-flux-limit off --relax 0 --variable $variable ${flux_args[*]}"
              "limiter-on|--n 16 --dust-flux-limit on --relax -1 --variable $variable ${flux_args[*]}")
  fi
  for variant in "${variants[@]}"; do
    name=${variant%%|*}
    read -r -a args <<< "${variant#*|}"
    out=()
    [ -n "$keep" ] && out=(--out "round$i/ours-$name.h5")
    "$mg" run settling --dim 3 --sizes "$sizes" --dtg "$dtg" --rhog0 "$rhog0" \
      --orbits 0.5 --threads 2 "${args[@]}" --json "round$i/ours-$name.json" \
      "${out[@]}" 2> "round$i/ours-$name.log"
    report "ours: $name" "round$i/ours-$name.json" "round$i/ours-$name.numbers"
    ratios "round$i/phantom/numbers" "round$i/ours-$name.numbers"
  done
done
[ -n "$keep" ] && echo "kept: $work"
exit 0
