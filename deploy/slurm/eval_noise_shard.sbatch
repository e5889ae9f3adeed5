#!/usr/bin/env bash
# One shard of `pilesafe eval noise` as a task of a Slurm array job (deploy/slurm/eval_noise.sh
# submits it): task I of N runs the work units I, I+N, ... and writes OUT_DIR/shard_I.json.
#   sbatch --array=0-(N-1) eval_noise_shard.sbatch PILESAFE N OUT_DIR [eval noise options...]
#SBATCH --job-name=pilesafe-noise
#SBATCH --cpus-per-task=1
set -euo pipefail
pilesafe="$1" shards="$2" out="$3"
shift 3
exec "$pilesafe" eval noise "$@" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" -o "$out/shard_${SLURM_ARRAY_TASK_ID}.json"
