#!/bin/bash
# Where the 3D settling column's eps error comes from: ours on Phantom's own column (its lattice
# 16 across a 2 H box, 24 layers deep, stretched in z; 21 504 particles; gas to the dust top;
# quintic kernel, hfact 1; not relaxed; Phantom's variable sqrt(eps/(1 - eps)) and no flux
# limiter), then one change at a time: the evolved variable and its flux, the kernel, the time
# step factors, the column's lattice and relaxation, the gas above the dust, the flux limiter.
# Each row: particles, steps and seconds to the end (2 threads), and eps_j L1 per species against
# our reference, beside Phantom's own dump of the same case read by `multigrain check`.
#
#   bash benchmarks/settling_error_budget.sh PHANTOM_CHECK_JSON [ORBITS] [OUT_DIR]
#
# PHANTOM_CHECK_JSON: `multigrain check settling <dump> --json` of Phantom's dump at ORBITS
# (benchmarks/phantom_settling.sh --like-for-like --keep DIR leaves it as
# DIR/round1/phantom/check.json; ORBITS 0.5 there). OUT_DIR keeps our JSON (default: a temporary
# directory, removed).
set -euo pipefail
usage="usage: $0 PHANTOM_CHECK_JSON [ORBITS] [OUT_DIR]"
check=$(cd "$(dirname "${1:?$usage}")" && pwd)/$(basename "$1")
orbits=${2:-0.5}
here=$(cd "$(dirname "$0")/.." && pwd)
mg="$here/build/bin/multigrain"
[ -x "$mg" ] || { echo "build multigrain first (bash scripts/build.sh)" >&2; exit 1; }
if [ -n "${3:-}" ]; then
  mkdir -p "$3"
  out=$(cd "$3" && pwd)
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
read -r sizes dtg rhog0 < <(python3 -c "import json, sys
p = json.load(open(sys.argv[1]))['snapshots'][0]['params']; print(p['sizes'], p['dtg'], p['rhog0'])" "$check")
like="--column phantom --n 16 --Lxy 2 --zgas 3 --kernel quintic --hfact 1 --relax 0 --variable sqrt-dtg --dust-flux-limit off"
# name|options after Phantom's (a later option of the same name wins)
variants=(
  "phantom-like|"
  "variable theta (eq. 41 flux)|--variable theta"
  "variable eps, limited donor|--variable eps --dust-flux limited"
  "variable eps, mean|--variable eps --dust-flux mean"
  "kernel cubic, hfact 1.2|--kernel cubic --hfact 1.2"
  "time steps halved|--ccour 0.15 --cforce 0.125"
  "relaxed 1 orbit|--relax 1"
  "gas to 4 H|--zgas 4"
  "flux limiter on|--dust-flux-limit on"
  "relaxed 1 orbit, eps limited donor|--relax 1 --variable eps --dust-flux limited"
  "relaxed 0.25 orbit|--relax 0.25"
  "relaxed 2 orbits|--relax 2"
)
export OMP_NUM_THREADS=2
for variant in "${variants[@]}"; do
  name=${variant%%|*}
  file="$out/$(tr -c 'a-zA-Z0-9\n' '-' <<< "$name").json"
  # Phantom's options, each pair "--name value" replaced by the variant's of the same name.
  declare -A option=()
  order=()
  read -r -a words <<< "$like ${variant#*|}"
  for ((w = 0; w < ${#words[@]}; w += 2)); do
    [ -n "${option[${words[w]}]+set}" ] || order+=("${words[w]}")
    option[${words[w]}]=${words[w + 1]}
  done
  args=()
  for name_ in "${order[@]}"; do args+=("$name_" "${option[$name_]}"); done
  unset option
  "$mg" run settling --dim 3 --sizes "$sizes" --dtg "$dtg" --rhog0 "$rhog0" --orbits "$orbits" \
    --threads 2 "${args[@]}" --json "$file" 2> "${file%.json}.log" ||
    echo "{\"failed\": \"$(tail -1 "${file%.json}.log" | tr -d '"')\"}" > "$file"
  echo "$name|$file"
done > "$out/runs"
python3 - "$check" "$out/runs" <<'EOF'
import json, sys
phantom = json.load(open(sys.argv[1]))["snapshots"][0]
species = len(phantom["front_rel_error"])
sizes = phantom["params"]["sizes"].split(",")
print("| run | particles | steps | s | " + " | ".join("%.3g um" % float(s) for s in sizes) + " |")
print("|---" * (4 + species) + "|")
row = lambda e: " | ".join("%.2e" % e["eps%d" % j]["L1"] for j in range(1, species + 1))
print("| Phantom | %s | | | %s |" % (sum(phantom["particles"].values()), row(phantom["errors"])))
for line in open(sys.argv[2]):
    name, path = line.rstrip("\n").split("|")
    d = json.load(open(path))
    if "failed" in d:
        print("| %s | failed: %s |" % (name, d["failed"]))
        continue
    print("| %s | %d | %d | %.1f | %s |" % (name, d["particles"], d["steps"], d["wall_seconds"],
                                          row(d["errors"])))
EOF
