#!/usr/bin/env bash
# The closed loop of docs/evaluation/services.md (The closed loop): settle piles, unload each to the end
# with every policy (pilesafe unload), and print each run's totals.
#
#   tools/unload_protocol.sh [OBJECTS] [FIRST_SEED] [PILES] [KIND...]
#       (defaults: 50 objects, seed 21, 3 piles, every kind; about 1.5 min a run on 2 cores)
#   UNLOAD_ARGS="--wall-friction" tools/unload_protocol.sh ...   (options for every run)
#   POLICIES="pilesafe" tools/unload_protocol.sh ...              (default: pilesafe topmost)
#
# Piles go to build/unload/KIND_OBJECTS_SEED.json (kept, so a rerun reuses them), each
# run's steps to build/unload/KIND_OBJECTS_SEED.POLICY[UNLOAD_ARGS].txt.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
pilesafe="${PILESAFE:-$here/build/release/tools/pilesafe/pilesafe}"  # or another build
[[ -x "$pilesafe" ]] || { echo "build first: cmake/setup.sh build" >&2; exit 2; }
objects="${1:-50}" first="${2:-21}" piles="${3:-3}"
shift $(( $# < 3 ? $# : 3 ))
kinds=("$@")
(( ${#kinds[@]} )) || kinds=(box cylinder barrel mix)
read -r -a extra <<< "${UNLOAD_ARGS:-}"
tag="$(tr -d ' -' <<< "${UNLOAD_ARGS:-}")"
work="$here/build/unload"
mkdir -p "$work"
for kind in "${kinds[@]}"; do
  for (( seed = first; seed < first + piles; ++seed )); do
    pile="$work/${kind}_${objects}_${seed}.json"
    [[ -f "$pile" ]] || "$pilesafe" generate --kind "$kind" --objects "$objects" --seed "$seed" -o "$pile" > /dev/null
    for policy in ${POLICIES:-pilesafe topmost}; do
      steps="$work/${kind}_${objects}_${seed}.$policy${tag:+.$tag}.txt"
      "$pilesafe" unload "$pile" --policy "$policy" "${extra[@]}" > "$steps"
      # Removals that moved something although the policy expected nothing to move.
      unexpected=$(grep -c "expected cost 0 .*physics: moved" "$steps" || true)
      echo "$kind $objects seed $seed ${UNLOAD_ARGS:-}: $(tail -n 1 "$steps" | cut -d';' -f1-2); $unexpected unexpected"
    done
  done
done
