#!/usr/bin/env python3
"""Markdown tables of a `pilesafe eval detect -o REPORT.json` report.

Usage: tools/detect_report.py REPORT.json [--comparison-only]

Prints one table per sensor (kind, distance and method per row) and the comparison of the
methods' success rates per sensor and kind over all distances.
"""
import json
import math
import sys

SENSORS = {"kinect": "Kinect", "sr4000": "SwissRanger SR-4000", "fotonic": "Fotonic B70",
           "sick_lms200": "SICK LMS-200 (actuated)"}


def number(x, digits=2):
    return "nan" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    report = json.load(open(sys.argv[1]))
    if "--comparison-only" not in sys.argv:
        for sensor, title in SENSORS.items():
            rows = [r for r in report["rows"] if r["sensor"] == sensor]
            if not rows:
                continue
            print(f"### {title}\n")
            print("| kind | distance m | method | visible | success | recall | precision | median cm | median ° | ms/frame |")
            print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
            for r in sorted(rows, key=lambda r: (r["kind"], r["distance_m"], r["method"])):
                cm = None if r["median_translation_m"] is None else 100 * r["median_translation_m"]
                print(f"| {r['kind']} | {r['distance_m']:.1f} | {r['method']} | {r['visible']} | "
                      f"{number(r['success_rate'])} | {number(r['recall'])} | {number(r['precision'])} | "
                      f"{number(cm)} | {number(r['median_rotation_deg'])} | {number(r['median_ms'], 0)} |")
            print()
    comparison = report.get("comparison", [])
    if comparison:
        print("| sensor | kind | visible | success pilesafe | success fpfh-ndt | pilesafe / fpfh-ndt |")
        print("| --- | --- | --- | --- | --- | --- |")
        for c in comparison:
            ours, theirs = c["success_rate_pilesafe"], c["success_rate_fpfh_ndt"]
            ratio = "∞" if theirs == 0 else f"{ours / theirs:.1f}"
            print(f"| {SENSORS[c['sensor']]} | {c['kind']} | {c['visible']} | {ours:.2f} | {theirs:.2f} | {ratio} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
