#!/usr/bin/env python3
"""Ranking rules against Bullet on the scans of `pilesafe eval noise --oracle` reports.

Reports of `pilesafe unload --oracle` (one closed loop) are read too.
Every scan of such a report carries, per candidate, its p_safe, expected cost, true
height and the number of objects Bullet moved when it alone was removed. This prints,
for each rule, in how many scans its choice would have moved something, and how well
p_safe is calibrated (docs/decisions/0003-sampled-ranking-order.md).

Usage: tools/ranking_regret.py REPORT.json [REPORT.json ...]
"""
import collections
import json
import sys

P_SAFE_MIN = 0.9


def safe(c):
    return c["p_safe"] >= P_SAFE_MIN


def decision_order(c):
    """The decision stage's order: the safe ones first, then expected cost, p_safe, height."""
    return (not safe(c), c["expected_cost"], -c["p_safe"], -c["z"])


def topmost(cs):
    return max(cs, key=lambda c: c["z"])


def highest_within(delta):
    """The topmost candidate among those within `delta` of the least expected cost."""
    def rule(cs):
        least = min(c["expected_cost"] for c in cs)
        return topmost([c for c in cs if c["expected_cost"] <= least + delta])
    return rule


RULES = {
    "expected cost, then p_safe, then height": lambda cs: min(
        cs, key=lambda c: (c["expected_cost"], -c["p_safe"], -c["z"])),
    "safe ones highest first, then expected cost": lambda cs: min(
        cs, key=lambda c: (not safe(c), -c["z"] if safe(c) else c["expected_cost"], -c["p_safe"])),
    "p_safe, then expected cost": lambda cs: min(cs, key=lambda c: (-c["p_safe"], c["expected_cost"], -c["z"])),
    "safe first, then expected cost (the decision)": lambda cs: min(cs, key=decision_order),
    "the same, the topmost when none is safe": lambda cs: (
        min(cs, key=decision_order) if any(map(safe, cs)) else topmost(cs)),
    "the topmost object": topmost,
    **{f"the highest within {delta} of the least expected cost": highest_within(delta)
       for delta in (0.02, 0.05, 0.1, 0.2)},
    "the best candidate in hindsight": lambda cs: min(cs, key=lambda c: c["moved"]),
}


def main(paths):
    scans = []
    for path in paths:
        with open(path) as f:
            report = json.load(f)
            # pilesafe eval noise --oracle: runs of steps; pilesafe unload --oracle: one run.
            runs = [run["totals"] for run in report["runs"]] if "runs" in report else [report]
            for run in runs:
                for step in run.get("steps", []):
                    candidates = step.get("annotation", {}).get("candidates")
                    if candidates:
                        scans.append((step["status"], candidates))
    if not scans:
        sys.exit("no scan with candidates tried by Bullet: run pilesafe eval noise or unload with --oracle")
    no_safe = sum(1 for status, _ in scans if status == "NO_SAFE_OBJECT")
    print(f"{len(scans)} scans, {no_safe} of them NO_SAFE_OBJECT")
    print(f"{'rule':52} {'moved something':>16} {'objects moved':>14} {'in NO_SAFE_OBJECT':>18}")
    for name, rule in RULES.items():
        moved = objects = in_no_safe = 0
        for status, candidates in scans:
            choice = rule(candidates)
            moved += choice["moved"] > 0
            objects += choice["moved"]
            in_no_safe += status == "NO_SAFE_OBJECT" and choice["moved"] > 0
        print(f"{name:52} {moved:16} {objects:14} {in_no_safe:18}")
    bins = collections.defaultdict(lambda: [0, 0])
    for _, candidates in scans:
        for c in candidates:
            b = bins[min(int(c["p_safe"] * 10), 9)]
            b[0] += 1
            b[1] += c["moved"] == 0
    print("p_safe calibration: candidates per bin, and the share Bullet found safe")
    for k in sorted(bins):
        n, truly = bins[k]
        print(f"  p_safe {k / 10:.1f}-{(k + 1) / 10:.1f}: {n:5} candidates, {truly / n:6.1%} safe")
    called = sum(1 for _, cs in scans for c in cs if safe(c))
    called_right = sum(1 for _, cs in scans for c in cs if safe(c) and c["moved"] == 0)
    truly = sum(1 for _, cs in scans for c in cs if c["moved"] == 0)
    print(f"called safe (p_safe >= {P_SAFE_MIN}): {called_right} of {called} truly safe; "
          f"{called_right} of the {truly} truly safe candidates called safe")


if __name__ == "__main__":
    main(sys.argv[1:])
