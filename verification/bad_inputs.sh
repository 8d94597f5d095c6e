#!/usr/bin/env bash
# Bad input, as a table: each row is the exit code, a pattern the message must contain, and the
# arguments. Every case runs in an empty directory, with output paths pointing there, and must
# leave no file behind (no half-written snapshot, JSON or report), never crash (exit 1 or 2
# only), and never print a NaN.
set -u
mg="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
fixtures="$(cd "$(dirname "$0")" && pwd)/fixtures/phantom"
work=$(mktemp -d)
inputs=$(mktemp -d)
trap 'rm -rf "$work" "$inputs"' EXIT
# Prepared bad files (outside the checked directory).
head -c 3000 "$fixtures/dustywave_K1000_00001" > "$inputs/truncated"
head -c 100 /dev/urandom > "$inputs/noise"
: > "$inputs/empty"
printf '# t = 1\nx,vx,m,rho\n0.5,0,1,abc\n' > "$inputs/bad.csv"
printf 'x,vx,m,rho\n0.5,0,1,1\n' > "$inputs/notime.csv"
printf '# t = 1\ny,vy\n0.5,0\n' > "$inputs/nox.csv"
printf '# t = 1\nx,vx,m,rho\n' > "$inputs/header-only.csv"
printf '# t = nan\nx,vx,m,rho\n0.5,0,1,1\n' > "$inputs/t-nan.csv"
printf '# t = -1\nx,vx,m,rho\n0.5,0,1,1\n' > "$inputs/negtime.csv"
printf '# t = 1\nx,vx,m,rho\n0.5,0,-1,1\n' > "$inputs/negmass.csv"
printf '# t = 1\nx,vx,m,rho,eps1\n0.5,0,1,1,1.5\n' > "$inputs/eps-over-1.csv"
mkdir "$inputs/adir"
# Phantom's own dump with one value made bad, as another code might have written it.
settle="$fixtures/dustsettle_10grains/dustsettle_00001"
edit="$(cd "$(dirname "$0")" && pwd)/phantom_edit.py"
python3 "$edit" "$settle" "$inputs/p-eps.dump" dustfrac 3 7 1.5
python3 "$edit" "$settle" "$inputs/p-negeps.dump" dustfrac 1 1 -0.1
python3 "$edit" "$settle" "$inputs/p-h0.dump" h 1 5 0
python3 "$edit" "$settle" "$inputs/p-time.dump" time 1 1 -1
python3 "$edit" "$settle" "$inputs/p-hfact.dump" hfact 1 1 0
python3 "$edit" "$settle" "$inputs/p-x-nan.dump" x 1 9 nan
"$mg" run soundwave --dim 1 --n 32 --tmax 0.1 --out "$inputs/snap.h5" --json "$inputs/snap.json"
"$mg" run soundwave --dim 1 --n 32 --tmax 100 --max-steps 150 --checkpoint "$inputs/ck.h5" \
  --checkpoint-every 100 --out "$inputs/stopped.h5" --json "$inputs/ck.json" 2>/dev/null
fail=0
count=0
while IFS='|' read -r code pattern args; do
  [ -z "$code" ] && continue
  case "$code" in \#*) continue ;; esac
  count=$((count + 1))
  eval "set -- $args"
  # Leading NAME=value words set the environment of that case only.
  envs=()
  while [ $# -gt 0 ] && [[ "$1" =~ ^[A-Z_]+= ]]; do envs+=("$1"); shift; done
  out=$(cd "$work" && env "${envs[@]}" "$mg" "$@" 2>&1 </dev/null)
  rc=$?
  if [ "$rc" != "$code" ]; then echo "FAIL [$args]: exit $rc, expected $code: $out" | head -3; fail=1; fi
  if ! grep -q -- "$pattern" <<<"$out"; then echo "FAIL [$args]: message lacks '$pattern': $out" | head -3; fail=1; fi
  # A NaN in the output is a failure, unless the input itself was one (echoed in the message).
  if grep -qiw "nan" <<<"$out" && ! grep -qiw "nan" <<<"$args"; then echo "FAIL [$args]: printed nan"; fail=1; fi
  if [ -n "$(ls -A "$work")" ]; then echo "FAIL [$args]: left $(ls -A "$work")"; fail=1; rm -rf "${work:?}"/*; fi
done <<EOF_TABLE
# malformed numbers
2|--n|run soundwave --n abc
2|--n|run soundwave --n 2.5
2|--K|run dustywave --K 1e
2|--tmax|run soundwave --tmax nan
2|--tmax|run soundwave --tmax inf
2|--amp|analytic soundwave --amp 0x1p3q
2|--t|analytic dustywave --t 1,abc
2|--x|analytic dustywave --x 0:1
# out-of-range values
2|--n|run soundwave --n 2
2|--tmax|run soundwave --tmax -1
2|--K|run dustywave --K 0
2|--K|analytic dustywave --K -1
2|--amp|run dustywave --amp 0.5
2|--hfact|run soundwave --hfact 0.5
2|--ccour|run soundwave --ccour 1.5
2|--cdust|run diffusion --cdust 0
2|--threads|run soundwave --threads -1
2|--dim|run soundwave --dim 2
2|--tmax|run sod --tmax 0.5
2|--eps|run diffusion --eps 1.5
2|--zmax|run settling --zmax 9
2|--smax|run settling --smin 10 --smax 1
2|--jobs|verify --jobs -3
2|--set|verify --set medium
# unknown problems, scenes, options, kernels, choices
2|unknown problem 'nosuchproblem'|analytic nosuchproblem
2|unknown scene 'nosuchscene'|run nosuchscene
2|did you mean 'dustywave'|run dustywav
2|unknown option '--nonsense'|run soundwave --nonsense 3
2|unknown command|frobnicate
2|--kernel|run soundwave --kernel gaussian
2|--reconstruct|run dustywave --reconstruct cubic
2|--drag|run dustybox --drag semi
2|--eos|run dustywave --eos polytropic
2|--only|verify --only '('
2|--only|verify --only ^no-such-study$
# mismatched species lists and inconsistent options
2|same length|run dustybox --K 1,2 --rhod 1,1,1
2|same length|analytic dustywave --K 1,3 --rhod 1,1,1
2|--sizes|run dustybox --sizes 1e-3 --K 1
2|--supersonic|run dustybox --sizes 1e-3,2e-3
2|--dust-energy-flux|run dustywave --method onefluid --eos adiabatic --dust-energy-flux heat
2|--visc-eps-factor|run dustyshock --visc-eps-factor on
2|--dust-flux-limit|run settling --dust-flux-limit maybe
2|--dust-flux-limit|run diffusion --dust-flux-limit tva
2|--dust-moment|run diffusion --dust-moment exact
2|--variable|run settling --variable dust-fraction
2|--dust-flux|run settling --variable theta --dust-flux donor
2|--dust-flux|run settling --variable eps --dust-flux upwind
2|--relax|run settling --relax -0.5
2|--relax|run settling --relax 101
2|--zgas|run settling --zgas 2.5
2|--zgas|run settling --zgas -0.5
2|--variable|run dustywave --variable sqrt-dtg
2|--variable|run dustyshock --method twofluid --variable sqrt-eps-rho
2|--reconstruct|run dustywave --method onefluid --reconstruct off
2|--ny|run soundwave --dim 3 --lattice close --ny 7
2|--n|run sod --n 100
# runaway runs refused before they start
2|--drag|run dustywave --drag explicit --K 1e9
2|--max-steps|run soundwave --max-steps 0
2|--max-wall|run soundwave --max-wall -1
2|--dt-min|run soundwave --dt-min 0
# missing, unreadable, truncated or corrupt snapshot files
2|does not exist|check dustywave $inputs/none.h5
2|does not exist|check dustywave $inputs/adir
1|truncated|check dustywave $inputs/truncated
1|not a Phantom dump|check dustywave $inputs/noise
1|file ends|check dustywave $inputs/empty
1|column 'rho'|check dustywave $inputs/bad.csv --format csv
1|no '# t|check dustywave $inputs/notime.csv --format csv
1|no 'x' column|check dustywave $inputs/nox.csv --format csv
2|--format|check dustywave $inputs/noise --format sph
2|two-fluid dust phase|check dustywave $fixtures/dustywave_K1000_00001 --K 1,2 --rhod 1,1
# restarts and checkpoints
2|does not exist|run soundwave --restart $inputs/none.h5
2|not a checkpoint|run soundwave --restart $inputs/snap.h5
2|scene 'soundwave'|run dustywave --restart $inputs/ck.h5
2|only --tmax and --threads|run soundwave --restart $inputs/ck.h5 --n 64
2|not after the checkpoint|run soundwave --restart $inputs/ck.h5 --tmax 0.01
1|not an HDF5|run soundwave --restart $inputs/noise
2|--checkpoint-every|run soundwave --checkpoint c.h5 --checkpoint-every 150
2|needs --checkpoint|run soundwave --checkpoint-every 100
2|does not exist|run soundwave --checkpoint /nonexistent-dir/c.h5
# unwritable output paths
2|does not exist|run soundwave --out /nonexistent-dir/x.h5
2|is a directory|run soundwave --out $inputs/adir
2|does not exist|run soundwave --json /nonexistent-dir/x.json
2|does not exist|verify --only ^diffusion-equal-split$ --json /nonexistent-dir/v.json
2|--mutants|verify --only ^diffusion-equal-split$ --mutants $inputs/noise
2|--mutants|verify --only ^diffusion-equal-split$ --mutants /nonexistent-dir/m.json
2|does not exist|check dustywave $fixtures/dustywave_K1000_00001 --json /nonexistent-dir/c.json
# empty option values are refused, not taken as not given
2|empty value|run soundwave --out ''
2|empty value|run soundwave --restart ''
2|empty value|run soundwave --max-wall ''
2|empty value|check dustywave $fixtures/dustywave_K1000_00001 --json ''
# one file for two outputs, or an output on an input: refused before the run
2|--out and --json|run soundwave --out x.h5 --json x.h5
2|--out and --checkpoint|run soundwave --checkpoint c.h5 --out c.h5
2|--out and --restart|run soundwave --restart $inputs/ck.h5 --tmax 200 --out $inputs/ck.h5
2|--json and --files|check soundwave $inputs/snap.h5 --json $inputs/snap.h5
# empty or non-finite input is never agreement
1|no particles to compare|check soundwave $inputs/header-only.csv --format csv
1|not finite and >= 0|check soundwave $inputs/t-nan.csv --format csv
1|not finite and >= 0|check soundwave $inputs/negtime.csv --format csv
# values in a file outside their range: the file, the line, the column and the range
1|negmass.csv:3: column 'm': -1 is not in (0, inf)|check soundwave $inputs/negmass.csv --format csv
1|eps-over-1.csv:3: column 'eps1': 1.5 is not in \[0, 1\]|check diffusion $inputs/eps-over-1.csv --format csv
# values in another code's file outside their range: the file, the array, the particle, the range
1|array 'dustfrac' 3, particle 7: 1.5 is not in \[0, 1\]|check settling $inputs/p-eps.dump
1|array 'dustfrac' 1, particle 1: -0.1 is not in \[0, 1\]|check settling $inputs/p-negeps.dump
1|particle 5 of type 1 has mass|check settling $inputs/p-h0.dump
1|time = -1 (hfact in (0, inf), time in \[0, inf))|check settling $inputs/p-time.dump
1|hfact = 0|check settling $inputs/p-hfact.dump
1|array 'x' holds a non-finite value (nan) at particle 9|check settling $inputs/p-x-nan.dump
# lists longer than any run takes are refused before they are expanded
2|'0:1:100000000' holds 100000000 values; at most 100|analytic dustybox --rhod 0:1:100000000
2|holds 100000000 values; at most 100|run dustybox --rhod 0:1:100000000
2|--x: '0:1:1e7' holds 10000000 values; at most 1000000|analytic dustywave --x 0:1:1e7
2|--t: '0:1:1e9' holds 1000000000 values; at most 1000000|analytic dustywave --t 0:1:1e9
# exact solutions at their extremes: a refusal with the range, never an abort or a NaN
2|--t|analytic dustybox --t -1
2|1e-6|analytic dustybox --rhod 1e-12,1 --K 1,1
2|species 1's drag rate|analytic dustywave --K 1e300
2|species 1's drag rate|analytic dustywave --tau 1e-300
2|below double precision|analytic dustywave --K 0 --t 1e300
2|linearisation holds only|analytic dustywave --K 0 --t 1e4
2|below double precision|analytic soundwave --t 1e300
2|integrated up to 1e+09 orbits|analytic settling --t 1e300
2|--x: a starting height of inf cm|analytic settling-front --t 15 --x 1e300
1|rho_d = inf at x = -0.5|analytic dustyshock --dtg 1e300 --t 0.2
# runs that cannot finish or cannot fit
1|cannot finish|run dustywave --method onefluid --K 1e-300
2|GB of memory|run dustybox --dim 3 --n 100000
2|GB of memory|MULTIGRAIN_MAX_MEMORY=1e6 run soundwave --dim 1 --n 10000 --tmax 0.1
2|the run's 101000 particles (1000 gas or mixture, 100 dust phase(s)|MULTIGRAIN_MAX_MEMORY=5e7 run dustybox --dim 1 --n 1000 --rhod 0.1:1:100 --K 1
2|100 one-fluid species): 1e+04 particles|MULTIGRAIN_MAX_MEMORY=2e7 run dustywave --method onefluid --dim 1 --n 10000 --rhod 0.001 --species 100
2|a stratified column of 200 across|MULTIGRAIN_MAX_MEMORY=1e9 run settling --dim 3 --n 200
2|--n: 7 is neither -1|run settling --n 7
2|MULTIGRAIN_MAX_MEMORY|MULTIGRAIN_MAX_MEMORY=lots run soundwave --dim 1 --n 32 --tmax 0.1
# options that do not apply to the run asked for: refused, not ignored
2|--ny: given, but|run soundwave --dim 1 --ny 6
2|--lattice: given, but|run dustywave --dim 1 --lattice cubic
2|--gamma: given, but|run dustywave --eos isothermal --gamma 1.4
2|--cdust: given, but|run soundwave --cdust 0.5
2|--cdrag: given, but|run dustybox --cdrag 0.5
2|--reconstruct: given, but|run dustywave --method onefluid --reconstruct mc
2|--Lxy: given, but|run settling --dim 1 --Lxy 0.5
2|--gamma: given, but problem dustywave|analytic dustywave --gamma 1.4
2|--gamma: given, but problem soundwave|analytic soundwave --eos isothermal --gamma 2
# an output that cannot be written is refused before the run (the name as the write makes it)
2|--out: '/proc/x.h5' cannot be written|run soundwave --out /proc/x.h5
2|--json: 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnx.json' cannot be written|run soundwave --json nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnx.json
2|--checkpoint|run soundwave --checkpoint /sys/c.h5
EOF_TABLE
echo "bad_inputs: $count cases"
[ "$count" -ge 40 ] || { echo "FAIL: only $count cases"; fail=1; }
exit $fail
