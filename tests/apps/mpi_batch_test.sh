#!/usr/bin/env bash
# handsim batch under MPI (-np 1 and -np 2) gives a summary byte-identical to the threaded one:
#   mpi_batch_test.sh HANDSIM MPIEXEC SPEC
set -euo pipefail
handsim=$1 mpiexec=$2 spec=$3
dir=$(mktemp -d /tmp/handsim-mpi-test-XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$handsim" batch "$spec" --threads 2 --no-progress --out "$dir/threads"
for np in 1 2; do
  "$mpiexec" --allow-run-as-root --oversubscribe -np "$np" \
    "$handsim" batch "$spec" --no-progress --out "$dir/mpi$np"
  cmp "$dir/threads/summary.csv" "$dir/mpi$np/summary.csv"
done
rows=$(($(wc -l < "$dir/threads/summary.csv") - 1))
echo "2 passed, 0 failed: mpirun -np 1 and -np 2 summaries identical to the threaded one ($rows runs)"
