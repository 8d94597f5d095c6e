#!/usr/bin/env bash
# Kill a long run with SIGTERM and with SIGKILL (at several moments, some inside a checkpoint
# write): the checkpoint left behind is intact and readable, and `run --restart` from it gives
# the uninterrupted run's result exactly (the JSON's errors and conservation, and every value
# of the final snapshot as `check` reads it).
# Usage: restart_test.sh path/to/multigrain path/to/snapshot_diff
set -euo pipefail
M=$(realpath "$1")
D=$(realpath "$2")
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
cd "$work"
args=(dustywave --dim 3 --n 24 --tmax 8)
fail() { echo "restart_test: FAIL: $*" >&2; exit 1; }

# The same numbers, without timings and run statistics a restart need not share.
same_results() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("errors", "conservation", "steps", "dt_min", "dt_max")
diff = [k for k in keys if a.get(k) != b.get(k)]
if diff:
    print("differ in", diff)
    sys.exit(1)
PY
}
same_snapshot() { "$D" "$1" "$2" >/dev/null || { "$D" "$1" "$2"; return 1; }; }  # value for value
wait_for() { for _ in $(seq 600); do [ -e "$1" ] && return 0; sleep 0.05; done; fail "$1 never appeared"; }

"$M" run "${args[@]}" --out full.h5 --json full.json
steps=$(/usr/bin/python3 -c "import json; print(json.load(open('full.json'))['steps'])")
echo "uninterrupted: $steps steps"

# SIGTERM: the run stops at its next checkpoint (every 100 steps), writes it there even
# though the cadence (the default, 1000 steps) would not, says so, and exits 1.
"$M" run "${args[@]}" --checkpoint term.h5 --out term-out.h5 --json term.json 2>term.err &
pid=$!
sleep 1.5
[ ! -e term.h5 ] || fail "SIGTERM: a checkpoint before the default cadence"
kill -TERM $pid
status=0
wait $pid || status=$?
[ $status -eq 1 ] || fail "SIGTERM: exit $status, not 1"
grep -q "stopped by a signal at the checkpoint" term.err || fail "SIGTERM: $(cat term.err)"
grep -q -- "--restart term.h5" term.err || fail "SIGTERM: no restart advice: $(cat term.err)"
"$M" run dustywave --restart term.h5 --out term-restarted.h5 --json term-restarted.json
same_results full.json term-restarted.json || fail "SIGTERM restart differs from the uninterrupted run"
same_snapshot full.h5 term-restarted.h5 || fail "SIGTERM restart: final snapshot differs"
echo "SIGTERM: stopped at $(grep -o 'step [0-9]*' term.err | head -1); restart reproduces the run"

# SIGKILL at several moments, checkpoints every 100 steps, and once the moment a checkpoint's
# temporary file appears (inside the write): whatever the moment, the checkpoint on disk is a
# complete file (a write in progress is a temporary beside it, renamed only when complete).
kill_and_restart() {  # $1: "after <seconds>" or "in-write"
  rm -f kill.h5 kill.h5.tmp.*
  local hold=0
  [ "$1" = in-write ] && hold=2  # each write waits 2 s before its rename (a test hook)
  MULTIGRAIN_TEST_HOLD_WRITE=$hold "$M" run "${args[@]}" --checkpoint kill.h5 --checkpoint-every 100 \
    --json /dev/null 2>/dev/null &
  local pid=$!
  wait_for kill.h5
  if [ "$1" = in-write ]; then
    for _ in $(seq 400); do compgen -G "kill.h5.tmp.*" >/dev/null && break; sleep 0.05; done
  else
    sleep "${1#after }"
  fi
  kill -KILL $pid
  wait $pid 2>/dev/null || true
  local left=no
  compgen -G "kill.h5.tmp.*" >/dev/null && left=yes
  "$D" kill.h5 kill.h5 >/dev/null || fail "SIGKILL ($1): the checkpoint is not readable"
  "$M" run dustywave --restart kill.h5 --out kill-restarted.h5 --json kill-restarted.json
  same_results full.json kill-restarted.json || fail "SIGKILL ($1): restart differs"
  same_snapshot full.h5 kill-restarted.h5 || fail "SIGKILL ($1): final snapshot differs"
  local t
  t=$("$M" check dustywave kill.h5 --dim 3 --n 24 --tmax 8 |
    /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['snapshots'][0]['t'])")
  echo "SIGKILL ($1): the checkpoint on disk is at t = $t, a partial write beside it: $left;" \
    "it reads, and its restart reproduces the run"
  [ "$1" != in-write ] || [ $left = yes ] || fail "SIGKILL (in-write): the kill missed the write"
}
kill_and_restart "after 0.9"
kill_and_restart "after 2.4"
kill_and_restart in-write
