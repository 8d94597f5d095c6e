#!/usr/bin/env bash
# A verdict can be reproduced from its JSON alone: one run of a verified study, re-run by
# `multigrain run` from the parameters its JSON recorded ("given"), gives the same errors, the
# same final state (its digest) and names the same binary.
# Usage: reproduce_test.sh MULTIGRAIN
set -u
mg="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for study in thread-invariance dustywave-twofluid-drag-strength; do
  "$mg" verify --only "^$study\$" --json "$tmp/v.json" --jobs 2 >/dev/null 2>&1 ||
    { echo "FAIL: verify $study exited non-zero"; fail=1; continue; }
  # The last run of the study, re-run from its recorded parameters.
  mapfile -t args < <(python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))["studies"][0]
r = s["runs"][-1]["summary"]
print(s["scene"])
for k, v in sorted(r["given"].items()):
    print("--" + k); print(v)' "$tmp/v.json")
  "$mg" run "${args[@]}" --json "$tmp/r.json" >/dev/null 2>&1 ||
    { echo "FAIL: run ${args[*]} exited non-zero"; fail=1; continue; }
  python3 -c 'import json, sys
v = json.load(open(sys.argv[1]))["studies"][0]["runs"][-1]["summary"]
r = json.load(open(sys.argv[2]))
bad = [k for k in ("errors", "state_digest", "conservation", "resolved", "build", "params")
       if v.get(k) != r.get(k)]
if bad or not v.get("build", {}).get("commit"):
    print("FAIL: the re-run differs in", bad or "build.commit (missing)")
    sys.exit(1)' "$tmp/v.json" "$tmp/r.json" || { echo "FAIL: $study: ${args[*]}"; fail=1; }
done
# The version names the commit and the flags.
"$mg" --version | grep -q "^commit [0-9a-f]\{40\}" ||
  { echo "FAIL: --version lacks the commit: $("$mg" --version)"; fail=1; }
[ $fail -eq 0 ] && echo "reproduce: runs re-run from their JSON give the same bits"
exit $fail
