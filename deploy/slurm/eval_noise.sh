#!/usr/bin/env bash
# `pilesafe eval noise` on a Slurm cluster (docs/reproduce.md, "On a cluster"): an array job of
# N shards, one task each, then a job that merges their reports into OUT_DIR/noise.json once
# every shard has succeeded. The seeds are the command's own: the same options give the same
# piles whatever N is, and the merged report equals an unsharded run's.
#   deploy/slurm/eval_noise.sh PILESAFE N OUT_DIR [eval noise options...]
# Prints the merge job's id; `squeue` shows the jobs; each task logs to OUT_DIR/shard_I.log.
set -euo pipefail
(($# >= 3)) || { sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
pilesafe="$(realpath "$1")" shards="$2" out="$(realpath -m "$3")"
shift 3
[[ -x "$pilesafe" ]] || { echo "eval_noise.sh: $pilesafe is not an executable" >&2; exit 2; }
((shards >= 1)) || { echo "eval_noise.sh: N must be at least 1" >&2; exit 2; }
mkdir -p "$out"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
array=$(sbatch --parsable --array="0-$((shards - 1))" --output="$out/shard_%a.log" \
  "$here/eval_noise_shard.sbatch" "$pilesafe" "$shards" "$out" "$@")
reports=()
for ((i = 0; i < shards; ++i)); do reports+=("$out/shard_$i.json"); done
sbatch --parsable --dependency="afterok:${array}" --job-name=pilesafe-noise-merge --output="$out/merge.log" \
  --wrap "$(printf '%q ' "$pilesafe" eval noise --merge "${reports[@]}" -o "$out/noise.json")"
