#!/bin/bash
# Submit a whole sweep to SLURM: an N-task job array, then the merge and the phase
# diagram once every task has succeeded.
#
#   scripts/slurm_submit.sh sweeps/pi3_0.toml out/pi3_0 16
set -euo pipefail
CONFIG=${1:?usage: slurm_submit.sh CONFIG.toml OUT_DIR N_TASKS}
OUT=${2:?usage: slurm_submit.sh CONFIG.toml OUT_DIR N_TASKS}
N=${3:?usage: slurm_submit.sh CONFIG.toml OUT_DIR N_TASKS}
STITCH=${STITCH:-target/release/stitch}
cargo build --release
mkdir -p "$OUT"
ARRAY=$(sbatch --parsable --array=1-"$N" --export=ALL,STITCH="$STITCH" \
    scripts/slurm_sweep.sh "$CONFIG" "$OUT")
sbatch --dependency=afterok:"$ARRAY" --job-name=stitch-merge --output="$OUT/merge-%j.out" \
    --wrap "$STITCH merge $OUT/shard-* --out $OUT/merged && $STITCH phase-diagram $OUT/merged"
echo "submitted array $ARRAY ($N tasks) and its merge; results in $OUT/merged"
