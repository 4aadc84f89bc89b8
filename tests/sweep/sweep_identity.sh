#!/usr/bin/env bash
# One sweep run four ways — one process, three Slurm-array shards merged, mpirun -n 1/2/3 — must
# write the same bytes; a merge with a missing or a duplicated shard must be refused by name.
# Usage: sweep_identity.sh DOCKPLAN_EXECUTABLE SOURCE_DIR
set -euo pipefail
exe=$1
sweep=$2/tests/sweep/tiny_sweep.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_CACHE_HOME=$work/cache  # a cache of this test's own
# OpenMPI refuses root without these; the suite runs in a namespace with loopback only.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_oob_tcp_if_include=lo OMPI_MCA_rmaps_base_oversubscribe=1

same() {  # same OUT_A OUT_B: every output file identical (shards/ only exists in sharded runs)
  if ! diff -r --exclude=shards "$1" "$2" >"$work/diff.txt"; then
    echo "FAIL: $2 differs from $1:"; head -20 "$work/diff.txt"; exit 1
  fi
  echo "ok: $2 has the same bytes as $1"
}

"$exe" sweep "$sweep" --out "$work/single" --quiet
test -s "$work/single/sweep.json" && test -s "$work/single/sweep.csv" && test -s "$work/single/sweep.svg"
test -s "$work/single/best/reference_5dof.urdf"
grep -q '"format": "dockplan.sweep/1"' "$work/single/sweep.json"
[ "$(wc -l <"$work/single/sweep.csv")" -eq 5 ] || { echo "FAIL: sweep.csv should have a header and 4 rows"; exit 1; }

for k in 1 2 3; do  # as a Slurm array --array=1-3 would run them (from the cache the single run filled)
  SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 \
    "$exe" sweep "$sweep" --out "$work/sharded" --shard slurm --quiet >/dev/null
done
"$exe" sweep-merge "$work/sharded" >/dev/null
same "$work/single" "$work/sharded"

for n in 1 2 3; do  # recomputed in the ranks, not from the cache
  mpirun -n "$n" "$exe" sweep "$sweep" --mpi --no-cache --out "$work/mpi$n" --quiet >"$work/mpi$n.log"
  grep -q "^mpi: $n rank" "$work/mpi$n.log" || { echo "FAIL: mpirun -n $n:"; cat "$work/mpi$n.log"; exit 1; }
  same "$work/single" "$work/mpi$n"
done

refused() {  # refused PATTERN: sweep-merge of $work/sharded fails with PATTERN in its error
  if "$exe" sweep-merge "$work/sharded" >/dev/null 2>"$work/err.txt"; then echo "FAIL: merge accepted: $1"; exit 1; fi
  grep -q "$1" "$work/err.txt" || { echo "FAIL: expected '$1' in:"; cat "$work/err.txt"; exit 1; }
  echo "ok: merge refused: $(cat "$work/err.txt")"
}
mv "$work/sharded/shards/shard-0002-of-0003.json" "$work/shard2.json"
refused "candidate c0001 is in no shard"
cp "$work/shard2.json" "$work/sharded/shards/shard-0002-of-0003.json"
cp "$work/shard2.json" "$work/sharded/shards/shard-0002-of-0003-again.json"
refused "candidate c0001 is also in"
