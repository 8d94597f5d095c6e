#!/usr/bin/env bash
# Out of memory at every stage of a run: a 3D two-fluid wave (221 184 particles) under address
# space limits from 400 MB to 1.2 GB (ulimit -v) fails at the lattice, the neighbour lists, the
# cross lists or the first snapshot, depending on the limit. Every case must end with exit 1 and
# a message saying out of memory, never std::terminate or a signal (a bad_alloc inside an OpenMP
# region used to abort with no message). Not under the sanitizers (their shadow memory needs
# the address space).
# Usage: out_of_memory_test.sh path/to/multigrain
set -u
mg=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
for limit in 400000 500000 600000 700000 800000 900000 1000000 1100000 1200000; do
  status=0
  (ulimit -v $limit; exec "$mg" run dustywave --dim 3 --n 64 --ny 48 --tmax 0.001 \
    --json /dev/null --out oom.h5) 2>oom.err || status=$?
  if [ $status -ne 1 ] || ! grep -q "out of memory" oom.err || grep -q "terminate" oom.err; then
    echo "FAIL: ulimit -v $limit KB: exit $status: $(head -c 300 oom.err)"
    fail=1
  else
    echo "ulimit -v $limit KB: exit 1: $(head -c 100 oom.err)"
  fi
  rm -f oom.h5 ./*.tmp.* multigrain-*
done
exit $fail
