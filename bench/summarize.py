#!/usr/bin/python3
"""bench/summarize.py RAW.json --out SUMMARY.json

The small summary of one bench/run results file that the repository keeps and BENCHMARK.md
is generated from (bench/report.py reads either): every run, section and peer query, without
only the fields of a section that the report reads (KEPT), floats to 7 significant digits (the
tables it prints are then the raw file's, digit for digit).
The raw file stays in bench/work/results/.
"""
import argparse
import json
import math

# The per-section fields bench/report.py reads.
KEPT = {"id", "sensor", "length_m", "in_map", "localized", "reason", "error", "t_err_m",
        "r_err_deg", "inlier_rmse_m", "first_correct_hypothesis", "total_ms", "stages_ms",
        "peak_rss_mb", "truth_support"}


def rounded(x):
    if isinstance(x, float):
        return float(f"{x:.7g}") if math.isfinite(x) else x
    if isinstance(x, dict):
        return {k: rounded(v) for k, v in x.items()}
    if isinstance(x, list):
        return [rounded(v) for v in x]
    return x


def summarize(res):
    out = dict(res)
    out["runs"] = []
    for run in res["runs"]:
        r = dict(run)
        r["sections"] = [{k: v for k, v in s.items() if k in KEPT} for s in run["sections"]]
        out["runs"].append(r)
    return rounded(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("raw")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.raw) as fh:
        res = json.load(fh)
    with open(a.out, "w") as fh:
        json.dump(summarize(res), fh, separators=(",", ":"), sort_keys=True)
        fh.write("\n")


if __name__ == "__main__":
    main()
