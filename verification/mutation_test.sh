#!/usr/bin/env bash
# Mutation testing: every mutant of common/mutants.hpp, run by a mutants build (preset
# `mutants`), must make at least one of the quick studies named for it fail, while the same
# studies pass without a mutant. Prints the table and "mutants killed N of M"; exits 1 if any
# mutant survives, the control fails, or a mutant of the catalogue has no killer listed here.
# Usage: mutation_test.sh MUTANTS_MULTIGRAIN [OUT_JSON]
set -u
mg="$1"
out="${2:-}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# mutant | the studies that must catch it (a regex alternation) | how they catch it
killers=(
  "kernel-norm|soundwave-1d-order2|the removed density offset is 2e-2 from the lattice sum (bound 1e-6)"
  "kernel-gradient|soundwave-1d-order2|the wave's speed: v_g L1 2e-5 (bound 1e-6), no convergence"
  "drag-k|dustybox-drag-laws|law K relaxes at half its rate: v Linf 0.12 (bound 2e-3)"
  "drag-ts|dustybox-drag-laws|law t_s: v Linf 0.12"
  "drag-tau|dustybox-drag-laws|law tau: v Linf 0.12"
  "drag-epstein|dustybox-drag-laws|both Epstein laws: v Linf 0.12"
  "drag-kwok|dustybox-drag-laws|Epstein with Kwok: v Linf 1.8e-2"
  "reconstruct-slope|dustywave-twofluid-reconstruct|mc at 100 per wavelength: v_g L1 3.8e-5 (bound 2e-6)"
  "limiter-off|dustyshock-twofluid|mc's velocity total variation 0.47 (bound 0.3), overshoot 12.6 % (bound 10 %)"
  "dust-rate|diffusion-1d|eps L1 2.8e-3 against Barenblatt (bound 2e-4)"
  "backreaction-sum|dustyshock-onefluid-equal-split|ten equal species no longer move as one: v differs by 1.3e-2 of its maximum (bound 1e-5)"
  "dust-transform|diffusion-1d|eps L1 5.4e-4 (bound 2e-4)"
  "eos|soundwave-1d-order2|the wave's speed: v_g L1 2e-5"
  "viscosity|sod-order1|post-shock ringing: velocity total variation 1.75 (bound 0.3)"
  "second-stage|soundwave-1d-order2|no second order: v_g L1 9e-5; sod's energy drifts 2e-2"
  "reference-dustywave|dustywave-twofluid-drag-strength|rho_d against the wrong wave: L1 6.9e-6 (bound 2e-6)"
  "reference-settling|settling-1d|fronts against the wrong reference: 2.5-3.3 % (bound 1 %)"
)
fail=0
mapfile -t catalogue < <("$mg" list | awk '/^mutants/{m=1;next} /^[^ ]/{m=0} m&&NF{print $1}')
[ ${#catalogue[@]} -gt 0 ] || { echo "FAIL: $mg lists no mutants (not a mutants build?)"; exit 1; }
listed=" "
all_studies=""
for row in "${killers[@]}"; do
  IFS='|' read -r name studies why <<<"$row"
  listed+="$name "
  all_studies+="${all_studies:+|}$studies"
done
for m in "${catalogue[@]}"; do
  [[ "$listed" == *" $m "* ]] || { echo "FAIL: mutant $m has no killer in mutation_test.sh"; fail=1; }
done
# The control: the mutants build without a mutant passes every study used here.
unique=$(tr '|' '\n' <<<"$all_studies" | sort -u | paste -sd '|')
if ! env -u MULTIGRAIN_MUTANT "$mg" verify --only "^($unique)\$" --json "$tmp/control.json" \
    >"$tmp/control.txt" 2>&1; then
  echo "FAIL: without a mutant the killer studies do not all pass:"; tail -5 "$tmp/control.txt"
  fail=1
fi
killed=0
total=0
rows=()
printf '%-20s %-8s %-34s %7s  %s\n' mutant verdict "killed by" seconds how
for row in "${killers[@]}"; do
  IFS='|' read -r name studies why <<<"$row"
  total=$((total + 1))
  start=$(date +%s.%N)
  MULTIGRAIN_MUTANT="$name" "$mg" verify --only "^($studies)\$" --json "$tmp/m.json" \
    >/dev/null 2>"$tmp/m.err"
  seconds=$(python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.1f}')" "$start")
  failed=$(python3 -c 'import json, sys
try:
    d = json.load(open(sys.argv[1]))
except Exception:
    sys.exit(0)
print(",".join(s["name"] for s in d["studies"] if not s["passed"]))' "$tmp/m.json" 2>/dev/null)
  grep -q "running as mutant '$name'" "$tmp/m.err" || failed=""  # the mutant did not run
  if [ -n "$failed" ]; then
    killed=$((killed + 1)); verdict=killed
  else
    verdict=SURVIVED; fail=1
  fi
  printf '%-20s %-8s %-34s %7s  %s\n' "$name" "$verdict" "${failed:-none}" "$seconds" "$why"
  rows+=("$name|$verdict|${failed}|$seconds|$why")
  rm -f "$tmp/m.json"
done
echo "mutants killed $killed of $total"
if [ -n "$out" ]; then
  # Which code the table is of: the mutants binary's commit line, and when it ran.
  commit=$("$mg" --version 2>/dev/null | awk '/^commit /{print $2}')
  printf '%s\n' "${rows[@]}" | python3 -c 'import json, sys, datetime
rows = [l.rstrip("\n").split("|", 4) for l in sys.stdin if l.strip()]
out = {"killed": sum(r[1] == "killed" for r in rows), "total": len(rows),
       "commit": sys.argv[2],
       "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
       "mutants": [{"name": r[0], "killed": r[1] == "killed",
                    "killed_by": [s for s in r[2].split(",") if s], "seconds": float(r[3]),
                    "how": r[4]} for r in rows]}
tmp = sys.argv[1] + ".tmp"
json.dump(out, open(tmp, "w"), indent=1)
import os; os.replace(tmp, sys.argv[1])' "$out" "${commit:-unknown}"
fi
exit $fail
