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

# The partial write a SIGKILL left (the last case) belongs to a process that no longer exists:
# the next write of that file removes it, and leaves a live process's temporary alone.
compgen -G "kill.h5.tmp.*" >/dev/null || fail "stale temporary: the in-write kill left none"
sleep 300 &
alive=$!
touch "kill.h5.tmp.$alive"
"$M" run dustywave --dim 3 --n 24 --tmax 0.01 --out kill.h5 --json /dev/null
stale=$(compgen -G "kill.h5.tmp.*" | grep -v "\.$alive\$" || true)
[ -z "$stale" ] || fail "stale temporary not removed by the next write: $stale"
[ -e "kill.h5.tmp.$alive" ] || fail "a live process's temporary was removed"
kill $alive; rm -f "kill.h5.tmp.$alive"
echo "stale temporary: removed by the next write of kill.h5; a live process's kept"

# A second signal inside a write ends the program at once, without its temporary: the file on
# disk keeps its previous content.
rm -f kill.h5 kill.h5.tmp.*
MULTIGRAIN_TEST_HOLD_WRITE=2 "$M" run "${args[@]}" --checkpoint kill.h5 --checkpoint-every 100 \
  --json /dev/null 2>second.err &
pid=$!
wait_for kill.h5
for _ in $(seq 400); do compgen -G "kill.h5.tmp.*" >/dev/null && break; sleep 0.05; done
compgen -G "kill.h5.tmp.*" >/dev/null || fail "second signal: no write in progress seen"
kill -TERM $pid; sleep 0.1; kill -TERM $pid
status=0
wait $pid || status=$?
[ $status -eq 143 ] || fail "second signal: exit $status, not 143 (SIGTERM)"
left=$(compgen -G "kill.h5.tmp.*" || true)
[ -z "$left" ] || fail "second signal: its temporary is left: $left"
"$D" kill.h5 kill.h5 >/dev/null || fail "second signal: the checkpoint on disk is not readable"
echo "second signal inside a write: exit $status, no temporary left, the checkpoint intact"

# A scene with intermediate outputs (settling, 5 per run): a run stopped after its checkpoint
# at step 200 and restarted reports every output, and the same numbers as the uninterrupted
# run (the reference column is advanced through the output times whichever were asked for).
settle=(settling --n 50 --orbits 1 --outputs 5)
"$M" run "${settle[@]}" --json settle-full.json
"$M" run "${settle[@]}" --checkpoint settle.h5 --checkpoint-every 200 --max-steps 250 \
  --json /dev/null 2>/dev/null && fail "settling: --max-steps 250 did not stop the run"
"$M" run settling --restart settle.h5 --json settle-restarted.json
/usr/bin/python3 - settle-full.json settle-restarted.json <<'PY' || fail "settling restart differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
if len(b.get("outputs", [])) != len(a["outputs"]):
    print(f"{len(b.get('outputs', []))} outputs after the restart, {len(a['outputs'])} without")
    sys.exit(1)
diff = [k for k in ("outputs", "errors", "conservation", "steps") if a.get(k) != b.get(k)]
if diff:
    print("differ in", diff)
    sys.exit(1)
PY
echo "settling restart: all $(/usr/bin/python3 -c "import json; print(len(json.load(open('settle-full.json'))['outputs']))") outputs, the same numbers as the uninterrupted run"

# A write that fails (here a file size limit, as a full disk) is an error naming the file and
# the reason, exit 1: no crash inside libhdf5 at exit, no temporary left, and the message says
# which checkpoint, if any, holds the last state.
status=0
(ulimit -f 20; trap '' XFSZ; exec "$M" run "${args[@]}" --checkpoint full-disk.h5 \
  --checkpoint-every 100 --out full-disk-out.h5 --json /dev/null) 2>full-disk.err || status=$?
[ $status -eq 1 ] || fail "full disk: exit $status, not 1: $(cat full-disk.err)"
grep -q "checkpoint at t = .* not written: failed writing full-disk.h5.tmp.*File too large; no checkpoint was written before it" \
  full-disk.err || fail "full disk: $(cat full-disk.err)"
left=$(compgen -G "full-disk*.tmp.*" || true)
[ -z "$left" ] || fail "full disk: temporaries left: $left"
echo "full disk: exit 1, '$(head -c 120 full-disk.err)...'"
