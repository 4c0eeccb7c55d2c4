#!/usr/bin/env bash
# handsim batch under MPI gives a summary byte-identical to the threaded one:
#   mpi_batch_test.sh HANDSIM MPIEXEC SPEC
set -euo pipefail
handsim=$1 mpiexec=$2 spec=$3
dir=$(mktemp -d /tmp/handsim-mpi-test-XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$handsim" batch "$spec" --threads 2 --no-progress --out "$dir/threads"
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 \
  "$handsim" batch "$spec" --no-progress --out "$dir/mpi"
rows=$(($(wc -l < "$dir/mpi/summary.csv") - 1))
cmp "$dir/threads/summary.csv" "$dir/mpi/summary.csv"
echo "1 passed, 0 failed: mpirun -np 2 summary identical to the threaded one ($rows runs)"
