#!/usr/bin/env bash
# Command-line contract: CSV header and precision, per-problem help, and clear errors with a
# non-zero exit for bad input.
set -u
mg="$1"
fail=0
check() {  # check <description> <command...>: command must succeed
  local what="$1"; shift
  if ! "$@" >/dev/null 2>&1; then echo "FAIL: $what"; fail=1; fi
}
expect_error() {  # expect_error <pattern> <args...>: non-zero exit and message matching pattern
  local pattern="$1"; shift
  local out; out=$("$mg" "$@" 2>&1); local rc=$?
  if [ $rc -eq 0 ]; then echo "FAIL: '$*' exited 0"; fail=1; return; fi
  if ! grep -q -- "$pattern" <<<"$out"; then echo "FAIL: '$*' message lacks '$pattern': $out"; fail=1; fi
  if grep -qi "nan" <<<"$out"; then echo "FAIL: '$*' printed nan"; fail=1; fi
}
for p in $("$mg" list | awk '/^analytic problems/{a=1;next} /^[^ ]/{a=0} a&&NF{print $1}'); do
  check "$p --help" "$mg" analytic "$p" --help
  out=$("$mg" analytic "$p" 2>&1) || { echo "FAIL: $p on defaults: $out"; fail=1; continue; }
  head -1 <<<"$out" | grep -q '^x,\|^t,x,' || { echo "FAIL: $p header: $(head -1 <<<"$out")"; fail=1; }
  if grep -qi "nan\|inf" <<<"$out"; then echo "FAIL: $p printed nan/inf"; fail=1; fi
done
header=$("$mg" analytic dustywave --K 1,3 --rhod 1,1 --t 0.1 --x 0,0.5 | head -1)
[ "$header" = "x,rho_g,v_g,rho_d1,v_d1,rho_d2,v_d2" ] || { echo "FAIL: two-species header: $header"; fail=1; }
header=$("$mg" analytic dustywave --t 0.1 --x 0.25 | head -1)
[ "$header" = "x,rho_g,v_g,rho_d,v_d" ] || { echo "FAIL: one-species header: $header"; fail=1; }
# Full precision: rho_g at x = 0.25, t = 0 is exactly 1 + 1e-4 and must print as 1.0001.
val=$("$mg" analytic dustywave --t 0 --x 0.25 | sed -n 2p | cut -d, -f2)
[ "$val" = "1.0001" ] || { echo "FAIL: precision: rho_g(0.25,0) printed as $val"; fail=1; }
"$mg" analytic dustywave --help | grep -q -- "--K" || { echo "FAIL: help lacks --K"; fail=1; }
"$mg" analytic dustywave --help | grep -q "default" || { echo "FAIL: help lacks defaults"; fail=1; }
expect_error "--K" analytic dustywave --K -1
expect_error "--K" analytic dustywave --K abc
expect_error "--rhod" analytic dustywave --rhod 1,1,1 --K 1,2
expect_error "--amp" analytic dustywave --amp 2
expect_error "--ts" analytic dustywave --ts 0.1 --K 3
expect_error "--t" analytic dustywave --t -1
expect_error "--x" analytic dustywave --x 0:1
expect_error "unknown\|not expected\|extras\|following argument" analytic dustywave --nonsense 3
expect_error "dustyw\|Subcommand\|subcommand\|problem" analytic notaproblem
for s in $("$mg" list | awk '/^scenes/{a=1;next} /^[^ ]/{a=0} a&&NF{print $1}'); do
  "$mg" run "$s" --help | grep -q "default" || { echo "FAIL: run $s --help lacks defaults"; fail=1; }
done
# A one-fluid run: the JSON carries the dust mass drift of every species and the dust pass.
json=$("$mg" run diffusion --dim 1 --n 50 --tmax 0.1 --species 3)
has() { grep -q -- "$1" <<<"$json" || { echo "FAIL: diffusion JSON lacks $1"; fail=1; }; }
has '"dust":'
has '"eps3"'
has '"neighbour_builds": 1'
has '"max_total"'
has '"min_eps"'
grep -q '"force":' <<<"$json" && { echo "FAIL: fixed particles ran the force pass"; fail=1; }
# Moving particles: every step's density pass sums each particle at least once, and a converged
# h once only (Sod: about 1.3 sums per particle and step).
sums=$("$mg" run sod --tmax 0.05 | python3 -c 'import json,sys; print(json.load(sys.stdin)["density_sums_per_particle_step"])')
python3 -c "import sys; sys.exit(0 if 1.0 <= $sums < 2.0 else 1)" ||
  { echo "FAIL: sod density_sums_per_particle_step = $sums, not in [1, 2)"; fail=1; }
drifts=$(tr -d ' \n' <<<"$json" | sed -n 's/.*"dust_mass":\[\([^]]*\)\].*/\1/p')
[ "$(tr ',' '\n' <<<"$drifts" | grep -c .)" = 3 ] || { echo "FAIL: dust_mass entries: $drifts"; fail=1; }
expect_error "--species" run diffusion --species 0
expect_error "--cdust" run diffusion --cdust 2
expect_error "--tmax" run diffusion --tmax 100
expect_error "--core-skin" run soundwave --core-skin 0.5
expect_error "--skin" run soundwave --skin 0
# Two-fluid scene parameters.
expect_error "--K" run dustywave --K 0
expect_error "--dim" run dustywave --dim 2
expect_error "--ny" run dustywave --dim 3 --ny 7
expect_error "--species is 3" run dustywave --species 3 --rhod 1,2
expect_error "only one of --K, --tau and --ts" run dustywave --tau 0.1 --ts 0.2
expect_error "--supersonic" run dustybox --sizes 1 --dim 3
expect_error "--sizes" run dustybox --sizes 1 --K 2
expect_error "--graindens" run dustybox --sizes 1 --dim 1 --graindens -3
expect_error "--visc-eps-factor: applies to --method onefluid" run dustywave --visc-eps-factor on
expect_error "--dust-flux-limit: applies to --method onefluid" run dustywave --dust-flux-limit on
expect_error "--species: applies to --method onefluid" run dustyshock --species 2
expect_error "--drag: applies to --method twofluid" run dustyshock --method onefluid --drag explicit
expect_error "--reconstruct: applies to --method twofluid" run dustywave --method onefluid --reconstruct off
expect_error "--offset" run dustywave --method onefluid --offset 0
# Usage errors exit 2 with our own words (what was not recognised, what is allowed, the nearest
# match); nothing is run and no output file is left.
expect_usage() {  # expect_usage <pattern> <args...>: exit 2 and a message matching pattern
  local pattern="$1"; shift
  local out; out=$("$mg" "$@" 2>&1); local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL: '$*' exited $rc, not 2: $out"; fail=1; return; fi
  if ! grep -q -- "$pattern" <<<"$out"; then echo "FAIL: '$*' message lacks '$pattern': $out"; fail=1; fi
}
expect_usage "unknown scene 'nosuchscene'; scenes are: soundwave" run nosuchscene
expect_usage "did you mean 'dustywave'" run dustywav
expect_usage "a scene is required" run
expect_usage "unknown problem 'notaproblem'; problems are: dustywave" analytic notaproblem
expect_usage "unknown command 'frobnicate'" frobnicate
expect_usage "a command is required" 
expect_usage "unknown option '--bogus' for 'multigrain run soundwave'" run soundwave --bogus 1
expect_usage "did you mean '--tmax'" run soundwave --tmx=3
expect_usage "unknown option '--nonsense' for 'multigrain analytic dustywave'" analytic dustywave --nonsense 3
expect_usage "--n" run soundwave --n abc
expect_usage "--kernel" run soundwave --kernel sextic
tmp=$(mktemp -d)
expect_usage "directory '/nonexistent-dir' does not exist" run soundwave --out /nonexistent-dir/x.h5
expect_usage "--json: directory" run soundwave --json /nonexistent-dir/x.json
expect_usage "is a directory" run soundwave --out "$tmp"
expect_usage "--K" run dustywave --K 0 --out "$tmp/never.h5"
[ -e "$tmp/never.h5" ] && { echo "FAIL: a refused run left $tmp/never.h5"; fail=1; }
ls "$tmp" | grep -q . && { echo "FAIL: refused runs left files: $(ls "$tmp")"; fail=1; }
# Runaway runs: --max-steps and --max-wall stop with a message, the last state written and exit 1.
"$mg" run soundwave --tmax 1e30 --max-steps 20 --out "$tmp/stop.h5" --json "$tmp/stop.json" \
  >/dev/null 2>"$tmp/stop.err"
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: --max-steps stop exited $rc, not 1"; fail=1; }
grep -q -- "--max-steps 20 reached" "$tmp/stop.err" || { echo "FAIL: --max-steps message: $(cat "$tmp/stop.err")"; fail=1; }
[ -s "$tmp/stop.h5" ] || { echo "FAIL: --max-steps left no snapshot"; fail=1; }
grep -q '"stopped_by": "max-steps"' "$tmp/stop.json" || { echo "FAIL: JSON lacks stopped_by"; fail=1; }
grep -q '"steps": 20' "$tmp/stop.json" || { echo "FAIL: JSON steps after --max-steps 20"; fail=1; }
start=$(date +%s.%N)
"$mg" run soundwave --dim 3 --tmax 1e30 --max-wall 0.5 --out "$tmp/wall.h5" >/dev/null 2>&1
rc=$?
took=$(python3 -c "import time; print(time.time() - $start)")
[ $rc -eq 1 ] || { echo "FAIL: --max-wall stop exited $rc, not 1"; fail=1; }
python3 -c "import sys; sys.exit(0 if $took < 10 else 1)" || { echo "FAIL: --max-wall 0.5 took $took s"; fail=1; }
[ -s "$tmp/wall.h5" ] || { echo "FAIL: --max-wall left no snapshot"; fail=1; }
# A runtime failure (here the dust-mass guard, after 300 good steps) exits 1 and leaves the last
# good state, at most 100 steps old, where --out points.
"$mg" run diffusion --dim 1 --n 50 --tmax 10 --dust-mass-tol 3e-6 --out "$tmp/fail.h5" \
  >/dev/null 2>"$tmp/fail.err"
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a runtime failure exited $rc, not 1"; fail=1; }
grep -q "the last good state (t = 8.*step 300) is in $tmp/fail.h5" "$tmp/fail.err" ||
  { echo "FAIL: runtime failure message: $(cat "$tmp/fail.err")"; fail=1; }
[ -s "$tmp/fail.h5" ] || { echo "FAIL: a runtime failure left no last good state"; fail=1; }
# A collapsing time step stops the run, names the bound that set it, and leaves the last good
# state.
"$mg" run dustywave --drag explicit --dt-min 1e-3 --out "$tmp/collapse.h5" >/dev/null 2>"$tmp/collapse.err"
rc=$?
[ $rc -eq 1 ] && grep -q "time step collapsed.*set by the drag bound" "$tmp/collapse.err" &&
  [ -s "$tmp/collapse.h5" ] ||
  { echo "FAIL: time-step collapse: exit $rc, $(cat "$tmp/collapse.err")"; fail=1; }
expect_usage "--max-steps" run soundwave --max-steps 0
expect_usage "--max-steps" run soundwave --max-steps 2.5
expect_usage "--max-wall" run soundwave --max-wall -1
# verify and report: usage errors before any work, the list names the studies, --json holds
# the verdicts, and report writes its files.
expect_usage "--set" verify --set medium
expect_usage "--only" verify --only "("
expect_usage "--only" verify --only "^no-such-study$"
expect_usage "--jobs" verify --jobs -1
expect_usage "--json" verify --only "^soundwave-1d-order2$" --json /nonexistent-dir/v.json
expect_usage "--set" report --set medium --out "$tmp/r"
"$mg" list | grep -q "soundwave-1d-order2" || { echo "FAIL: list lacks the studies"; fail=1; }
"$mg" verify --only "^diffusion-equal-split$" --json "$tmp/v.json" >/dev/null 2>&1 ||
  { echo "FAIL: verify of a passing study exited non-zero"; fail=1; }
grep -q '"passed": true' "$tmp/v.json" || { echo "FAIL: verify --json lacks the verdict"; fail=1; }
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib, jinja2" 2>/dev/null; then
  "$mg" report --only "^diffusion-equal-split$" --out "$tmp/r" >/dev/null 2>&1 ||
    { echo "FAIL: report exited non-zero"; fail=1; }
  for f in index.html report.md results.json data/diffusion-equal-split-runs.csv; do
    [ -s "$tmp/r/$f" ] || { echo "FAIL: report did not write $f"; fail=1; }
  done
fi
# The renderer is started without a shell: an --out holding spaces, both quotes, unicode and a
# command is a directory name like any other (it once ran the command, then claimed the report
# was written).
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib, jinja2" 2>/dev/null; then
  hostile="$tmp/it's \"grain\" Größe µm; touch $tmp/INJECTED; echo '"
  "$mg" report --only "^diffusion-equal-split$" --out "$hostile" >/dev/null 2>&1 ||
    { echo "FAIL: report into a path with quotes exited non-zero"; fail=1; }
  [ -e "$tmp/INJECTED" ] && { echo "FAIL: report --out ran a command from its path"; fail=1; }
  [ -s "$hostile/index.html" ] || { echo "FAIL: report into a path with quotes wrote no index.html"; fail=1; }
  for page in index.html report.md; do
    grep -qF "$tmp" "$hostile/$page" 2>/dev/null && { echo "FAIL: $page names an absolute path"; fail=1; }
  done
fi
# check: another code's snapshot (or ours) against the exact solution. A round trip gives the
# run's own errors; bad files and options are clear errors.
"$mg" run dustywave --n 32 --K 10,100 --rhod 0.5,0.5 --tmax 0.05 --out "$tmp/w.h5" --json "$tmp/w.json" >/dev/null 2>&1
"$mg" check dustywave "$tmp/w.h5" --json "$tmp/c.json" >/dev/null 2>&1 ||
  { echo "FAIL: check of our own snapshot exited non-zero"; fail=1; }
if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 -c 'import json, sys
# The norms and the removed offset; the lattice-sum prediction of the offset belongs to the run
# alone (a snapshot from a file does not say which lattice it started from).
keys = ("L1", "L2", "Linf", "offset", "points")
run = json.load(open(sys.argv[1]))["errors"]
chk = json.load(open(sys.argv[2]))["snapshots"][0]["errors"]
same = run.keys() == chk.keys() and all(
    {k: v for k, v in run[f].items() if k in keys} == chk[f] for f in run)
sys.exit(0 if same else 1)' "$tmp/w.json" "$tmp/c.json" ||
    { echo "FAIL: check of a run's snapshot differs from the run's errors"; fail=1; }
fi
expect_usage "files" check dustywave
expect_usage "does not exist" check dustywave "$tmp/none.h5"
expect_usage "--format" check dustywave "$tmp/w.h5" --format sph
expect_usage "--K" check dustywave "$tmp/w.h5" --K -1
expect_usage "two-fluid dust phase" check dustywave "$tmp/w.h5" --K 10,20,30 --rhod 1,1,1
head -c 3000 "$(dirname "$0")/fixtures/phantom/dustywave_K1000_00001" > "$tmp/cut"
out=$("$mg" check dustywave "$tmp/cut" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "truncated\|ends inside" <<<"$out" ||
  { echo "FAIL: a truncated Phantom dump: exit $rc, $out"; fail=1; }
# Phantom's 10-species settling dump (committed test data: a missing file fails) against our
# settling reference: one orbit in our time unit (2 pi), ten species, a front for each.
settle="$(dirname "$0")/fixtures/phantom/dustsettle_10grains/dustsettle_00001"
if [ ! -f "$settle" ]; then
  echo "FAIL: $settle is missing (verification/fixtures/phantom/README.md)"; fail=1
else
  "$mg" check settling "$settle" --json "$tmp/s.json" >/dev/null 2>&1 ||
    { echo "FAIL: check settling of Phantom's dump exited non-zero"; fail=1; }
  python3 -c 'import json, math, sys
s = json.load(open(sys.argv[1]))["snapshots"][0]
# and the column read as Phantom set it up (dustsettle.setup: npartx = 8, x over 0.5 code
# units of 10 au, 2 H at H = 2.5 au): our scene on its lattice, 8 across a 2 H box.
ok = abs(s["t"] - 2 * math.pi) < 1e-3 and len(s["front_rel_error"]) == 10 and \
     all(("eps%d" % k) in s["errors"] for k in range(1, 11)) and \
     s["params"]["column"] == "phantom" and s["params"]["n"] == "8" and \
     abs(float(s["params"]["Lxy"]) - 2) < 1e-3
sys.exit(0 if ok else 1)' "$tmp/s.json" || { echo "FAIL: check settling: $(head -c 300 "$tmp/s.json")"; fail=1; }
fi
# Settling's intermediate outputs: errors and fronts at each of --outputs equally spaced times,
# the last at the end, equal to the run's own final results.
"$mg" run settling --n 60 --species 3 --orbits 0.4 --outputs 2 --json "$tmp/o.json" 2>/dev/null ||
  { echo "FAIL: settling with --outputs exited non-zero"; fail=1; }
python3 -c 'import json, math, sys
d = json.load(open(sys.argv[1]))
o = d.get("outputs", [])
ok = len(o) == 2 and abs(o[0]["t"] - 0.4 * math.pi) < 1e-9 and abs(o[1]["t"] - d["t_end"]) < 1e-12 \
     and o[1]["front_rel_error"] == d["front_rel_error"] and o[1]["errors"] == d["errors"] \
     and len(o[0]["front_rel_error"]) == 3 and "eps3" in o[0]["errors"]
sys.exit(0 if ok else 1)' "$tmp/o.json" || { echo "FAIL: settling outputs: $(head -c 300 "$tmp/o.json")"; fail=1; }
# The TVA's height of validity per species against its closed form: the initial mixture column
# is a Gaussian of scale height H/sqrt(1 + dtg) below the dust top, so tau_j Omega = St_j(0)
# exp((1 + dtg) z^2/2H^2) reaches 1 at z = H sqrt(2 ln(1/St_j(0))/(1 + dtg)); the share of
# each species' dust above that height is the column's above it (uniform eps at the start).
"$mg" run settling --n 200 --sizes 1000,3000,10000,400000 --orbits 0.001 --json "$tmp/tva.json" 2>/dev/null ||
  { echo "FAIL: settling with large grains exited non-zero"; fail=1; }
python3 -c 'import json, math, sys
d = json.load(open(sys.argv[1]))
st, z, share = d["stokes_midplane"], d["tva_valid_below"], d["tva_invalid_dust_share"]
closed = [0.0 if s >= 1 else min(3.0, math.sqrt(2 * math.log(1 / s) / 1.01)) for s in st]
# The mass share above z of the mixture Gaussian up to the dust top (2.988 H), to a particle
# (1/200 of the column).
top, w = 2.988, math.sqrt(2 / 1.01)
above = [(math.erf(top / w) - math.erf(min(c, top) / w)) / math.erf(top / w) for c in closed]
ok = len(st) == 4 and all(abs(a - b) < 1e-6 for a, b in zip(z, closed)) and \
     closed[0] == 3.0 and 0 < closed[2] < closed[1] < 3.0 and closed[3] == 0.0 and \
     share[0] == 0.0 and 0 < share[1] < share[2] and \
     all(abs(a - b) < 1 / 200 for a, b in zip(share[1:3], above[1:3]))
sys.exit(0 if ok else 1)' "$tmp/tva.json" || { echo "FAIL: TVA heights: $(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d.get(\"stokes_midplane\"), d.get(\"tva_valid_below\"), d.get(\"tva_invalid_dust_share\"))" "$tmp/tva.json")"; fail=1; }
# The 3D column's default (--n -1: 8 across, 2 554 particles) and the scatter of eps_j about the
# one-height average: zero in the limit t -> 0, where every layer carries one dust fraction.
"$mg" run settling --dim 3 --relax 0 --orbits 1e-6 --species 3 --json "$tmp/s3.json" 2>/dev/null ||
  { echo "FAIL: 3D settling at its default resolution exited non-zero"; fail=1; }
python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
ok = d["particles"] == 2554 and len(d["eps_scatter"]) == 3 and max(d["eps_scatter"]) < 1e-5
sys.exit(0 if ok else 1)' "$tmp/s3.json" || { echo "FAIL: 3D default: $(head -c 300 "$tmp/s3.json")"; fail=1; }
# check on our own snapshot of a run given --sizes (its file holds the default --smin too, which
# must not count as given beside --sizes): the run's own errors.
"$mg" run settling --n 60 --sizes 1,100 --orbits 0.05 --out "$tmp/own.h5" --json "$tmp/own.json" 2>/dev/null ||
  { echo "FAIL: settling --sizes --out exited non-zero"; fail=1; }
"$mg" check settling "$tmp/own.h5" --json "$tmp/own-check.json" 2>"$tmp/own-check.err" ||
  { echo "FAIL: check of our own --sizes snapshot: $(cat "$tmp/own-check.err")"; fail=1; }
python3 -c 'import json, sys
run, chk = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))["snapshots"][0]
sys.exit(0 if run["errors"] == chk["errors"] and run["front_height"] == chk["front_height"] else 1)' \
  "$tmp/own.json" "$tmp/own-check.json" || { echo "FAIL: check of our own snapshot differs from its run"; fail=1; }
# A verify cache entry that was edited, truncated, replaced by noise or of the wrong shape is
# redone, never judged and never a crash: the study gives the verdict of a fresh run.
"$mg" verify --only '^diffusion-equal-split$' --cache "$tmp/cache" --json "$tmp/v0.json" >/dev/null 2>&1 ||
  { echo "FAIL: verify with a cache"; fail=1; }
entries=("$tmp"/cache/*.json)
for damage in edit truncate noise shape; do
  "$mg" verify --only '^diffusion-equal-split$' --cache "$tmp/cache" --json "$tmp/v.json" >/dev/null 2>&1
  python3 - "${entries[0]}" "$damage" <<'PY'
import json, sys
path, damage = sys.argv[1:3]
text = open(path).read()
if damage == "edit":  # a better error than the run gave, the checksum left as it was
    entry = json.loads(text)
    for field in entry["summary"]["errors"].values():
        for norm in field:
            field[norm] = 0.0
    text = json.dumps(entry)
elif damage == "truncate":
    text = text[: len(text) // 2]
elif damage == "noise":
    text = "\x00\x17garbage"
else:
    text = '{"identity": 5, "summary": [], "summary_checksum": 1}'
open(path, "w").write(text)
PY
  if ! "$mg" verify --only '^diffusion-equal-split$' --cache "$tmp/cache" --json "$tmp/v.json" >/dev/null 2>&1; then
    echo "FAIL: verify with a cache entry damaged ($damage)"; fail=1
  fi
  python3 - "$tmp/v.json" "$tmp/v0.json" "$damage" <<'PY' || fail=1
import json, sys
now, first = (json.load(open(p)) for p in sys.argv[1:3])
runs = [r for s in now["studies"] for r in s["runs"]]
fresh = [r for r in runs if not r["from_cache"]]
errors = lambda d: [r["summary"]["errors"] for s in d["studies"] for r in s["runs"]]
if len(fresh) != 1 or errors(now) != errors(first):
    print(f"FAIL: damaged cache entry ({sys.argv[3]}): {len(fresh)} runs redone, errors "
          f"{'as' if errors(now) == errors(first) else 'unlike'} a fresh run's")
    sys.exit(1)
PY
done
# A file name just below the file system's limit (252 bytes + .h5) is written: the write's
# temporary sibling is shortened to fit, not NAME.tmp.PID past the limit.
long_name="$tmp/$(printf 'q%.0s' $(seq 252)).h5"
check "a 255-byte file name" "$mg" run soundwave --dim 1 --n 32 --tmax 0.01 --out "$long_name" --json /dev/null
[ -f "$long_name" ] || { echo "FAIL: the 255-byte name was not written"; fail=1; }
rm -rf "$tmp"
exit $fail
