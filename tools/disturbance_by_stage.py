#!/usr/bin/env python3
"""Where in the unloading the removals that moved something fall, per policy.

Reads `pilesafe eval noise --steps` reports (shards or merged) and counts, per policy, the
removals that moved something against the removals made, binned by how many objects the
scan detected before the removal: early in the unloading many, late few
(docs/evaluation/noise.md, "Where in the unloading the disturbances fall").

Usage: tools/disturbance_by_stage.py [--bin K] REPORT.json [REPORT.json ...]
"""
import argparse
import collections
import json
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bin", type=int, default=5, help="objects detected per bin (default 5)")
    parser.add_argument("reports", nargs="+")
    args = parser.parse_args()
    if args.bin < 1:
        sys.exit("--bin must be at least 1")
    moved = collections.defaultdict(collections.Counter)
    made = collections.defaultdict(collections.Counter)
    for path in args.reports:
        with open(path) as f:
            runs = json.load(f)["runs"]
        for run in runs:
            for step in run["totals"].get("steps", []):
                if "removed" not in step:
                    continue  # a pick that found nothing
                b = step["detected"] // args.bin
                made[run["policy"]][b] += 1
                moved[run["policy"]][b] += len(step["moved"]) > 0
    if not made:
        sys.exit("no removal with its steps: run pilesafe eval noise with --steps")
    bins = sorted({b for counts in made.values() for b in counts})
    header = " ".join(f"{f'{b * args.bin}-{b * args.bin + args.bin - 1}':>10}" for b in bins)
    print(f"{'detected':12} {header} {'all':>10}")
    for policy in sorted(made):
        cells = " ".join(f"{f'{moved[policy][b]}/{made[policy][b]}':>10}" for b in bins)
        total = f"{sum(moved[policy].values())}/{sum(made[policy].values())}"
        print(f"{policy:12} {cells} {total:>10}")
    print("(removals that moved something / removals, by objects detected before the removal)")


if __name__ == "__main__":
    main()
