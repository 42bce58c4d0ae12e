#!/bin/bash
# One shard of a stitch sweep as a SLURM job-array task.
#
#   sbatch --array=1-16 scripts/slurm_sweep.sh sweeps/pi3_0.toml out/pi3_0
#
# Task K of N runs `stitch sweep CONFIG --shard K/N` into OUT/shard-K (each shard
# writes only its own directory, so tasks never collide). A task that is killed
# (time limit, pre-emption) resumes from its checkpoints when resubmitted with the
# same arguments. When all tasks are done, combine them (scripts/slurm_submit.sh
# queues this automatically):
#
#   stitch merge OUT/shard-* --out OUT/merged && stitch phase-diagram OUT/merged
#
# STITCH names the binary (default: target/release/stitch, built beforehand with
# `cargo build --release` on a login node).
#SBATCH --job-name=stitch-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
CONFIG=${1:?usage: slurm_sweep.sh CONFIG.toml OUT_DIR}
OUT=${2:?usage: slurm_sweep.sh CONFIG.toml OUT_DIR}
K=${SLURM_ARRAY_TASK_ID:?not a SLURM array task (set SLURM_ARRAY_TASK_ID)}
if [[ -n "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
    N=$SLURM_ARRAY_TASK_COUNT
else
    N=$(( ${SLURM_ARRAY_TASK_MAX:?} - ${SLURM_ARRAY_TASK_MIN:-1} + 1 ))
fi
STITCH=${STITCH:-target/release/stitch}
exec "$STITCH" sweep "$CONFIG" --out "$OUT/shard-$K" --shard "$K/$N" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
