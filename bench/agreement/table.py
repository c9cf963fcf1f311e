#!/usr/bin/env python3
"""Prints the physics-against-grid table of `hush run` output directories.

For each run directory given: per policy, the full and no-communication rows
(and the world's own link when it is another): grid and physics success with
their 95% intervals, the difference, whether it is within 0.03, and the
warnings the run named. Used by bench/agreement/run.sh; reads report.json only.
"""
import json
import sys


def interval(side):
    low, high = side["ci95"]
    return f"{side['rate']:.3f} [{low:.3f}, {high:.3f}]"


def rows(run):
    with open(f"{run}/report.json") as file:
        report = json.load(file)
    warnings = report.get("warnings", [])
    kinds = sorted({kind for w in warnings for kind in warning_kinds(w)})
    for policy in report["physics"]:
        for point in policy["points"]:
            if point["comm"] not in ("full", "none") and not point["world_link"]:
                continue
            grid, physics = point["success"]["grid"], point["success"]["physics"]
            gap = physics["rate"] - grid["rate"]
            verdict = "yes" if abs(gap) <= 0.03 else "no"
            yield (report["world"]["name"], policy["policy"], point["link"], interval(grid),
                   interval(physics), f"{gap:+.3f}", verdict, ", ".join(kinds) or "-")


def warning_kinds(text):
    """The causes a warning names, in a word each."""
    found = []
    for word, kind in (("swapping", "swaps"), ("succeeds less than the grid", "physics below grid"),
                       ("no disturbances", "noise-free physics"), ("fail fast", "fail fast"),
                       ("local optima", "CCP local optima")):
        if word in text:
            found.append(kind)
    return found


def main():
    header = ("world", "policy", "link", "grid", "physics", "physics - grid", "within 0.03",
              "warnings of the run")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for run in sys.argv[1:]:
        for row in rows(run):
            print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
