#!/usr/bin/env python3
"""Do two bench/run results hold the same Localizer answers? For a refactoring: run bench/run
twice on the same packages and seeds (e.g. once with --localize-binary of the code before),
then compare the raw results files:

  bench/localize/compare_answers.py bench/work/results/before.json bench/work/results/after.json

Per section of every run present in both: localized, reason, the pose (T_map_scan to 1e-6) and
every hypothesis' score, fitness and inlier RMSE (to 1e-9). Timings are not compared. Prints
each difference and a count; exit 0 when there is none. Standard library only.
"""
import argparse
import json
import sys


def sections(path):
    with open(path) as f:
        res = json.load(f)
    out = {}
    for run in res["runs"]:
        for s in run.get("sections", []):
            out[(run["scenario"], run["variant"], s["id"])] = s
    return out


def close(a, b, tol):
    if a is None or b is None:
        return a is b
    return abs(a - b) <= tol


def differences(a, b):
    d = []
    for k in ("localized", "reason", "error"):
        if a.get(k) != b.get(k):
            d.append(f"{k}: {a.get(k)!r} -> {b.get(k)!r}")
    pa, pb = a.get("T_map_scan_estimate"), b.get("T_map_scan_estimate")
    if (pa is None) != (pb is None) or (pa and any(not close(x, y, 1e-6) for x, y in zip(pa, pb))):
        d.append("pose differs")
    ha, hb = a.get("hypotheses", []), b.get("hypotheses", [])
    if len(ha) != len(hb):
        d.append(f"{len(ha)} -> {len(hb)} hypotheses")
    for i, (x, y) in enumerate(zip(ha, hb)):
        for k in ("score", "fitness", "inlier_rmse_m"):
            if not close(x.get(k), y.get(k), 1e-9):
                d.append(f"hypothesis {i} {k}: {x.get(k)} -> {y.get(k)}")
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    a = ap.parse_args()
    before, after = sections(a.before), sections(a.after)
    common = sorted(set(before) & set(after))
    only = sorted(set(before) ^ set(after))
    changed = 0
    for key in common:
        d = differences(before[key], after[key])
        if d:
            changed += 1
            print(" / ".join(key) + ": " + "; ".join(d))
    for key in only:
        print(" / ".join(key) + ": only in " + ("before" if key in before else "after"))
    print(f"{len(common)} sections in both, {changed} with different answers, "
          f"{len(only)} in one only")
    return 1 if changed or only else 0


if __name__ == "__main__":
    sys.exit(main())
