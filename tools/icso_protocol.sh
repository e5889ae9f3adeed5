#!/usr/bin/env bash
# The ICSO protocol of docs/evaluation/icso.md, from nothing: training pairs, classifiers, the shipped
# default model, and the decision evaluation on held-apart test piles.
#
#   tools/icso_protocol.sh [WORK_DIR]        (default: build/icso; about 80 minutes on 2 cores)
#
# Steps (each skipped when its output exists, so an interrupted run can be resumed):
#   1. pilesafe dataset: 200 piles of 20 objects per kind (seeds 1-200), 10 detections of 5
#      objects from each pile's visible layer: about 38,000 labelled pairs per kind.
#   2. pilesafe train: random forest, boosted trees and SVM per kind, 5-fold cross-validated
#      by pile, with the learning curve; reports in WORK_DIR/train_KIND_CLASSIFIER.json.
#   3. The default model: a random forest (100 trees, depth 8) on the pairs of all four kinds, written to
#      WORK_DIR/models/support_random_forest.json. The shipped model (deploy/models/) is never
#      overwritten: compare the two, then copy it there by hand to ship it.
#   4. pilesafe eval decide: 100 test piles per kind (seeds from 1000001, apart from the
#      training seeds), each kind's three classifiers against random and highest-centroid,
#      with Bullet's verdict; reports in WORK_DIR/eval_decide_KIND.json, plots in WORK_DIR/plots.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${1:-$here/build/icso}"
pilesafe="${PILESAFE:-$here/build/release/tools/pilesafe/pilesafe}"  # or another build
[[ -x "$pilesafe" ]] || { echo "build first: cmake/setup.sh build" >&2; exit 2; }
mkdir -p "$work/models"
kinds=(box cylinder barrel mix)

[[ -f "$work/pairs/dataset.json" ]] || "$pilesafe" dataset --piles 200 --objects 20 --detect 5 --subsets 10 --seed 1 -o "$work/pairs"

for kind in "${kinds[@]}"; do
  for classifier in random_forest boosted_trees svm; do
    model="$work/models/${kind}_${classifier}.json"
    [[ -f "$model" ]] || "$pilesafe" train --json --learning-curve --classifier "$classifier" \
      -o "$model" "$work/pairs/$kind.csv" > "$work/train_${kind}_${classifier}.json"
  done
done

default="$work/models/support_random_forest.json"
all_pairs=()
for kind in "${kinds[@]}"; do all_pairs+=("$work/pairs/$kind.csv"); done
[[ -f "$work/train_default.json" ]] || "$pilesafe" train --json --classifier random_forest --trees 100 --max-depth 8 --folds 0 \
  -o "$default" "${all_pairs[@]}" > "$work/train_default.json"

for kind in "${kinds[@]}"; do
  [[ -f "$work/eval_decide_$kind.json" ]] || "$pilesafe" eval decide --json --kinds "$kind" --piles 100 \
    --models "$work/models/${kind}_random_forest.json" "$work/models/${kind}_boosted_trees.json" \
             "$work/models/${kind}_svm.json" --plots "$work/plots/$kind" > "$work/eval_decide_$kind.json"
done
echo "done: $work" >&2
