#!/usr/bin/env bash
# Slurm job for an nrg batch over MPI ranks. Submit from the folder that holds the manifest:
#
#   sbatch --nodes=4 --ntasks-per-node=8 scripts/slurm/nrg-batch.sbatch jobs.jsonl /shared/runs/out
#
# File system layout it assumes (see README, "Batch runs"):
#   - nrg is installed at the same path on every node (or NRG points to it), built with MPI;
#   - the manifest, every input it names, and OUT are on a file system all nodes mount at the
#     same path (NFS, Lustre, BeeGFS): ranks read the manifest and inputs themselves, and each job
#     writes OUT/ID (via OUT/_batch/work/ID and a rename) on the node that ran it;
#   - rank 0 writes OUT/_batch/done/ID.json per finished job and OUT/summary.json at the end.
# Re-submitting the same command after a time-out or a node failure runs only the jobs without a
# stamp (or whose inputs or options changed).
#SBATCH --job-name=nrg-batch
#SBATCH --time=24:00:00
#SBATCH --output=nrg-batch-%j.log
set -euo pipefail
MANIFEST=${1:?usage: sbatch nrg-batch.sbatch MANIFEST OUT}
OUT=${2:?usage: sbatch nrg-batch.sbatch MANIFEST OUT}
NRG=${NRG:-nrg}
# One rank per Slurm task, one job at a time per rank; each job's threads are the task's cores.
# OpenMPI's mpirun reads the allocation from Slurm (no host file needed).
THREADS=${SLURM_CPUS_PER_TASK:-1}
mpirun --bind-to none "$NRG" batch "$MANIFEST" --out "$OUT" --jobs 1 --threads-per-job "$THREADS"
