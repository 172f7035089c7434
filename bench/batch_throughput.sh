#!/usr/bin/env bash
# Throughput of nrg batch on a synthetic manifest (issue 14): the same jobs with 1 process, with
# 2 local jobs, and with mpirun -np 2, as jobs per minute and as ratios to the 1-process run (same
# script, same machine, one after another).
#
#   bench/batch_throughput.sh [NRG] [JOBS]     NRG defaults to build/release/bin/nrg, JOBS to 100
#
# The manifest is `nrg eval synthetic --manifest` for test (a) on the sphere and the torus: 25
# deltas x 2 genera x tri/quad, one pattern per job (100 jobs of 2-10 s); JOBS < 100 takes the
# first JOBS lines. The 100-job run takes about 20 minutes on 2 cores.
set -euo pipefail
NRG=$(realpath "${1:-build/release/bin/nrg}")
JOBS=${2:-100}
WORK=$(mktemp -d /tmp/nrg-batch-bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT

"$NRG" --quiet eval synthetic --genus 0 1 --tests a --deltas $(seq 0 0.02 0.48) \
  --patterns 1 --manifest "$WORK/all.jsonl" >/dev/null
head -n "$JOBS" "$WORK/all.jsonl" >"$WORK/m.jsonl"
n=$(wc -l <"$WORK/m.jsonl")

run() {  # label, command...
  local label=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >"$WORK/$label.log" 2>&1 || true
  t1=$(date +%s.%N)
  local ok
  ok=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['counts']['ok'])" "$WORK/$label/summary.json")
  echo "$label $(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') $ok"
}

{
  run one "$NRG" --quiet batch "$WORK/m.jsonl" --out "$WORK/one" --jobs 1
  run local2 "$NRG" --quiet batch "$WORK/m.jsonl" --out "$WORK/local2" --jobs 2
  if command -v mpirun >/dev/null 2>&1; then
    run mpi2 env OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun -np 2 --oversubscribe --bind-to none --allow-run-as-root \
      "$NRG" --quiet batch "$WORK/m.jsonl" --out "$WORK/mpi2" --jobs 1
  fi
} >"$WORK/times.txt"

echo "nrg batch throughput: $n jobs, $(nproc) cores"
awk -v n="$n" 'NR == 1 { base = $2 }
  { printf "%-8s %8.1f s  %6.2f jobs/min  %5.2fx  (%d ok)\n", $1, $2, 60 * n / $2, base / $2, $3 }' "$WORK/times.txt"
